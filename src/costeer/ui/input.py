"""Browser input (keyboard, Gamepad API, jog buttons) as the executor's normalised command.

The browser shim (``shim.js``) reports what is held: key codes (``KeyboardEvent.code``, so the
layout does not matter) and the gamepads' axes and buttons. :func:`input_to_command` maps that
to three axes in [-1, 1] in the user's frame (+X ahead, +Y left, +Z up) and the command
buttons of :mod:`costeer.execution.command`. The keys match the terminal keyboard source
(``costeer.execution.sources.keyboard``) so a person learns one layout:

=======================  ============================================
W / S, Up / Down         +X / -X (ahead / back)
A / D, Left / Right      +Y / -Y (left / right)
R / F, PageUp / PageDown +Z / -Z (up / down)
Space / B                ``go`` / ``back`` along a path
T / M                    hand over to the Automaton / take back control
X, Escape                Stop
=======================  ============================================

Gamepads: a ``standard``-mapping pad steers X/Y with the left stick and Z with the right
stick's vertical; any other device (a 3-D joystick such as a SpaceMouse seen through the
Gamepad API) gives X, Y, Z on its first three axes. Buttons of a standard pad: A go, B back,
Y hand over, X take back, Start stop; of other devices: the first hands over, the second
takes back.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["KEYS", "KEY_SPEED", "Gamepad", "InputSample", "input_to_command", "parse_input",
           "tapped_buttons"]

KEY_SPEED = 0.7
"""Stick deflection a held key gives (as the terminal keyboard source)."""

KEYS: Mapping[str, tuple[tuple[float, float, float], str | None]] = {
    "KeyW": ((1, 0, 0), None), "ArrowUp": ((1, 0, 0), None),
    "KeyS": ((-1, 0, 0), None), "ArrowDown": ((-1, 0, 0), None),
    "KeyA": ((0, 1, 0), None), "ArrowLeft": ((0, 1, 0), None),
    "KeyD": ((0, -1, 0), None), "ArrowRight": ((0, -1, 0), None),
    "KeyR": ((0, 0, 1), None), "PageUp": ((0, 0, 1), None),
    "KeyF": ((0, 0, -1), None), "PageDown": ((0, 0, -1), None),
    "Space": ((0, 0, 0), "go"), "KeyB": ((0, 0, 0), "back"),
    "KeyT": ((0, 0, 0), "autonomy"), "KeyM": ((0, 0, 0), "manual"),
    "KeyX": ((0, 0, 0), "stop"), "Escape": ((0, 0, 0), "stop"),
}
"""``KeyboardEvent.code`` -> (axes direction, command button)."""

_PAD_BUTTONS = {0: "go", 1: "back", 3: "autonomy", 2: "manual", 9: "stop"}
"""Standard-mapping gamepad button index -> command button."""
_3D_BUTTONS = {0: "autonomy", 1: "manual"}
"""Other devices (a 3-D joystick's two buttons): hand over, take back."""


@dataclass(frozen=True)
class Gamepad:
    """One gamepad as the Gamepad API reports it."""

    axes: tuple[float, ...]
    buttons: tuple[bool, ...]
    standard: bool
    """``Gamepad.mapping == "standard"``."""


@dataclass(frozen=True)
class InputSample:
    """What one browser holds at one moment."""

    keys: frozenset[str] = frozenset()
    """Held ``KeyboardEvent.code`` values (known keys only)."""
    gamepads: tuple[Gamepad, ...] = ()
    jog: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """The on-screen jog buttons held, as a direction."""
    token: str | None = None
    """The access token the page was opened with (``?token=``), if any."""
    seq: int = 0
    """The shim's message counter (newer samples have larger numbers)."""
    taps: Mapping[str, int] = field(default_factory=dict)
    """Presses counted per key since the page loaded (a short tap is never lost)."""
    extra: Mapping[str, Any] = field(default_factory=dict)


def _floats(values: Any, n: int | None = None) -> tuple[float, ...]:
    out = []
    for v in values if isinstance(values, list | tuple) else []:
        try:
            f = float(v)
        except (TypeError, ValueError, OverflowError):  # junk, or an int of 400 digits
            f = 0.0
        out.append(f if np.isfinite(f) else 0.0)
    if n is not None:
        out = (out + [0.0] * n)[:n]
    return tuple(out)


def parse_input(payload: Mapping[str, Any]) -> InputSample:
    """Validate the shim's JSON object; unknown keys and junk values are dropped, not fatal."""
    keys = payload.get("keys", [])
    keys = frozenset(k for k in keys if isinstance(k, str) and k in KEYS) \
        if isinstance(keys, list) else frozenset()
    pads = []
    for pad in payload.get("pads", []) if isinstance(payload.get("pads"), list) else []:
        if isinstance(pad, dict):
            buttons = pad.get("buttons", [])
            pads.append(Gamepad(_floats(pad.get("axes", []))[:8],
                                tuple(bool(b) for b in buttons[:17])
                                if isinstance(buttons, list) else (),
                                pad.get("mapping") == "standard"))
    token = payload.get("token")
    seq = payload.get("seq", 0)
    taps = payload.get("taps", {})
    taps = {k: v for k, v in taps.items() if k in KEYS and isinstance(v, int)} \
        if isinstance(taps, dict) else {}
    return InputSample(keys, tuple(pads)[:4], _floats(payload.get("jog", []), 3),  # type: ignore[arg-type]
                       token if isinstance(token, str) and token else None,
                       seq if isinstance(seq, int) else 0, taps)


def _pad_axes(pad: Gamepad) -> np.ndarray:
    a = list(pad.axes) + [0.0] * 4
    if pad.standard:
        # Sticks report +Y downwards and +X to the right; the user's frame is +X ahead, +Y left.
        return np.array([-a[1], -a[0], -a[3]])
    return np.array([-a[1], -a[0], -a[2]])


def _pad_buttons(pad: Gamepad) -> Iterable[str]:
    table = _PAD_BUTTONS if pad.standard else _3D_BUTTONS
    return (name for i, name in table.items() if i < len(pad.buttons) and pad.buttons[i])


def input_to_command(sample: InputSample) -> tuple[np.ndarray, frozenset[str]]:
    """Axes in [-1, 1] (user's frame) and command buttons for one input sample.

    Keys and jog buttons add up (opposite keys cancel) and are clipped per axis; gamepad axes
    add on top, so any device steers; nothing held gives zero axes (hold still).
    """
    axes = np.zeros(3)
    buttons: set[str] = set()
    for key in sample.keys:
        direction, button = KEYS[key]
        axes += KEY_SPEED * np.asarray(direction, dtype=float)
        if button:
            buttons.add(button)
    axes += KEY_SPEED * np.asarray(sample.jog, dtype=float)
    for pad in sample.gamepads:
        axes += _pad_axes(pad)
        buttons.update(_pad_buttons(pad))
    return np.clip(axes, -1.0, 1.0), frozenset(buttons)


def tapped_buttons(before: Mapping[str, int], after: Mapping[str, int]) -> frozenset[str]:
    """Command buttons of the keys pressed between two samples (by their tap counters)."""
    out = set()
    for key, count in after.items():
        button = KEYS[key][1] if key in KEYS else None
        if button and count > before.get(key, 0):
            out.add(button)
    return frozenset(out)


def keys_help() -> Sequence[tuple[str, str]]:
    """Rows for the on-screen key help."""
    return (("W/S or Up/Down", "ahead / back"), ("A/D or Left/Right", "left / right"),
            ("R/F or PgUp/PgDn", "up / down"), ("Space / B", "go / back along a path"),
            ("T / M", "hand over to autonomy / take back"), ("X or Esc", "Stop"))
