"""The keyboard in a terminal as a 3-D input device.

Keys (a terminal has no key-up events: a key press holds for ``hold_s``, and the terminal's
auto-repeat keeps a held key alive):

====================  ==============================================
``w`` / ``s``         +X / -X (ahead / back, in the user's frame)
``a`` / ``d``         +Y / -Y (left / right)
``r`` / ``f``         +Z / -Z (up / down)
space / ``b``         ``go`` / ``back`` along a path
``t`` / ``m``         hand over to the Automaton / take back manual control
``x``                 ``stop`` (hold still)
====================  ==============================================

The stream is read without blocking (``select``); a real terminal is switched to cbreak
mode while the source is open and restored by :meth:`close`.
"""

from __future__ import annotations

import os
import select
import sys
from typing import IO, Any

import numpy as np

from costeer.execution.command import Command
from costeer.execution.observation import Observation
from costeer.execution.sources.base import CommandSource

__all__ = ["KEYMAP", "KeyboardSource"]

KEYMAP: dict[str, tuple[tuple[float, float, float], str | None]] = {
    "w": ((1, 0, 0), None), "s": ((-1, 0, 0), None),
    "a": ((0, 1, 0), None), "d": ((0, -1, 0), None),
    "r": ((0, 0, 1), None), "f": ((0, 0, -1), None),
    " ": ((0, 0, 0), "go"), "b": ((0, 0, 0), "back"),
    "t": ((0, 0, 0), "autonomy"), "m": ((0, 0, 0), "manual"), "x": ((0, 0, 0), "stop"),
}


class KeyboardSource(CommandSource):
    """Reads key presses from a terminal (or any readable file descriptor)."""

    name = "keyboard"
    is_person = True

    def __init__(self, stream: IO[Any] | int | None = None, hold_s: float = 0.15,
                 speed: float = 0.7):
        self._fd = stream if isinstance(stream, int) else (stream or sys.stdin).fileno()
        self.hold_s = hold_s
        self.speed = speed
        self._held: dict[str, float] = {}
        self._saved: Any = None
        if os.isatty(self._fd):
            import termios
            import tty

            self._saved = termios.tcgetattr(self._fd)
            tty.setcbreak(self._fd)

    def _read_keys(self) -> str:
        out = []
        while select.select([self._fd], [], [], 0.0)[0]:
            data = os.read(self._fd, 64)
            if not data:
                break
            out.append(data.decode(errors="ignore"))
        return "".join(out)

    def command(self, obs: Observation) -> Command:
        now = obs.time_s
        for key in self._read_keys().lower():
            if key in KEYMAP:
                self._held[key] = now + self.hold_s
        self._held = {k: until for k, until in self._held.items() if until >= now}
        axes = np.zeros(3)
        buttons: set[str] = set()
        for key in self._held:
            vec, button = KEYMAP[key]
            axes += np.asarray(vec, dtype=float) * self.speed
            if button:
                buttons.add(button)
        return Command(axes, frozenset(buttons), now)

    def close(self) -> None:
        if self._saved is not None:
            import termios

            termios.tcsetattr(self._fd, termios.TCSADRAIN, self._saved)
            self._saved = None
