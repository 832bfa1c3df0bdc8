"""Local input devices on the station's own computer: a SpaceMouse or a joystick.

A device plugged into the computer that runs ``costeer ui`` (rather than the operator's
browser) is read in a thread: ``pyspacemouse`` for 3Dconnexion devices, ``pygame`` for any
joystick or gamepad. It acts as a pseudo-client of the station: it takes control when it is
moved and nobody else holds control, steers like a browser, and releases control after
``idle_release_s`` without input -- so it never locks the browsers out. Its buttons: the
first hands over to the Automaton, the second takes control back. Neither library is a
dependency; ``--device`` says how to install the one it needs.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from costeer.errors import InputError
from costeer.ui.input import Gamepad, InputSample

if TYPE_CHECKING:
    from costeer.ui.app import OperatorStation

__all__ = ["LOCAL_CLIENT", "LocalDevice"]

LOCAL_CLIENT = -1
"""The client id of the local device (browsers have ids >= 0)."""


def _spacemouse_reader() -> Callable[[], tuple[tuple[float, ...], tuple[bool, ...]]]:
    try:
        import pyspacemouse  # type: ignore[import-not-found]
    except ImportError:
        raise InputError("--device spacemouse needs pyspacemouse: pip install pyspacemouse") \
            from None
    if not pyspacemouse.open():
        raise InputError("no SpaceMouse found (is it plugged in, and readable by this user?)")

    def read() -> tuple[tuple[float, ...], tuple[bool, ...]]:
        s = pyspacemouse.read()
        # As the Gamepad API reports a 3-D joystick: axes 0, 1, 2 = right, back, down.
        return (float(-s.y), float(-s.x), float(-s.z)), tuple(bool(b) for b in s.buttons)

    return read


def _joystick_reader() -> Callable[[], tuple[tuple[float, ...], tuple[bool, ...]]]:
    try:
        import pygame  # type: ignore[import-not-found]
    except ImportError:
        raise InputError("--device joystick needs pygame: pip install pygame") from None
    pygame.init()
    pygame.joystick.init()
    if pygame.joystick.get_count() == 0:
        raise InputError("no joystick found")
    stick = pygame.joystick.Joystick(0)
    stick.init()

    def read() -> tuple[tuple[float, ...], tuple[bool, ...]]:
        pygame.event.pump()
        axes = tuple(float(stick.get_axis(i)) for i in range(min(stick.get_numaxes(), 3)))
        buttons = tuple(bool(stick.get_button(i)) for i in range(stick.get_numbuttons()))
        return axes, buttons

    return read


class LocalDevice:
    """Polls a local device and feeds the station as client :data:`LOCAL_CLIENT`."""

    def __init__(self, station: OperatorStation,
                 read: Callable[[], tuple[tuple[float, ...], tuple[bool, ...]]],
                 rate_hz: float = 50.0, idle_release_s: float = 2.0, deadband: float = 0.08):
        self.station = station
        self.read = read
        self.period_s = 1.0 / rate_hz
        self.idle_release_s = idle_release_s
        self.deadband = deadband
        self._alive = True
        station.lock.trust(LOCAL_CLIENT)
        self._thread = threading.Thread(target=self._loop, name="costeer-device", daemon=True)
        self._thread.start()

    @classmethod
    def open(cls, kind: str, station: OperatorStation) -> LocalDevice:
        readers = {"spacemouse": _spacemouse_reader, "joystick": _joystick_reader}
        if kind not in readers:
            raise InputError(f"unknown device {kind!r}; valid devices: {', '.join(readers)}")
        return cls(station, readers[kind]())

    def sample(self, axes: tuple[float, ...], buttons: tuple[bool, ...]) -> InputSample:
        """The device state as a browser-style sample (a non-standard 3-D "gamepad")."""
        axes = tuple(a if abs(a) > self.deadband else 0.0 for a in axes)
        return InputSample(gamepads=(Gamepad(axes, buttons, standard=False),))

    def _loop(self) -> None:
        lock, last_input = self.station.lock, -1e9
        while self._alive:
            try:
                axes, buttons = self.read()
            except Exception as exc:  # a device unplugged: say so, stop reading
                self.station.session.note(f"local device stopped: {exc}")
                return
            active = any(abs(a) > self.deadband for a in axes) or any(buttons)
            now = time.monotonic()
            if active:
                last_input = now
                if lock.holder is None:
                    lock.take(LOCAL_CLIENT)
            if lock.holds(LOCAL_CLIENT):
                self.station.device_input(LOCAL_CLIENT, self.sample(axes, buttons))
                if now - last_input > self.idle_release_s:
                    self.station.release(LOCAL_CLIENT)
            time.sleep(self.period_s)

    def close(self) -> None:
        self._alive = False
        self._thread.join(timeout=1.0)
        self.station.release(LOCAL_CLIENT)

    def __enter__(self) -> LocalDevice:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
