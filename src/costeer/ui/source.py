"""The operator station's command source: the person at the browser (or a local device).

The station writes the controlling client's latest input into :class:`BrowserSource`; the
executor polls it every tick like any other person's source. Two safety rules live here:

- a sample older than ``stale_after_s`` (0.3 s, wall clock) gives zero axes: the shim repeats held
  input every 100 ms, so a frozen tab or a dropped link means "hold still";
- one-shot buttons (hand-over, take back, stop) are latched until a tick has seen them, so a
  key tap shorter than a tick is never lost.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable

import numpy as np

from costeer.execution.command import Command
from costeer.execution.observation import Observation
from costeer.execution.sources.base import CommandSource

__all__ = ["LATCHED", "BrowserSource"]

LATCHED = frozenset({"autonomy", "manual", "stop"})
"""Buttons delivered at least once even when released before the next tick."""


class BrowserSource(CommandSource):
    """Latest input of whoever holds control, as executor commands."""

    name = "operator"
    is_person = True

    def __init__(self, stale_after_s: float = 0.3,
                 clock: Callable[[], float] = time.monotonic):
        self.stale_after_s = stale_after_s
        self._clock = clock
        self._axes = np.zeros(3)
        self._held: frozenset[str] = frozenset()
        self._latched: set[str] = set()
        self._stamp = -np.inf
        self._lock = threading.Lock()

    def update(self, axes: np.ndarray, buttons: Iterable[str]) -> None:
        """Record the controlling client's input (called from the UI threads)."""
        buttons = frozenset(buttons)
        with self._lock:
            self._axes = np.clip(np.asarray(axes, dtype=float).reshape(3), -1.0, 1.0)
            self._held = buttons
            self._latched |= buttons & LATCHED
            self._stamp = self._clock()

    def press(self, button: str) -> None:
        """A one-shot button from a panel (the autonomy switch, for instance)."""
        with self._lock:
            self._latched.add(button)

    def clear(self) -> None:
        """Control changed hands or was released: forget everything held."""
        with self._lock:
            self._axes = np.zeros(3)
            self._held = frozenset()
            self._latched.clear()
            self._stamp = -np.inf

    def current(self) -> tuple[np.ndarray, frozenset[str]]:
        """Axes (zero when stale) and buttons (held plus latched), without consuming."""
        with self._lock:
            fresh = self._clock() - self._stamp <= self.stale_after_s
            axes = self._axes.copy() if fresh else np.zeros(3)
            held = self._held if fresh else frozenset()
            return axes, held | frozenset(self._latched)

    def command(self, obs: Observation) -> Command:
        axes, buttons = self.current()
        with self._lock:
            self._latched.clear()
        return Command(axes, buttons, obs.time_s)
