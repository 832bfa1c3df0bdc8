"""The operator station's command source: the person at the browser (or a local device).

The station writes the controlling client's latest input into :class:`BrowserSource`; the
executor polls it every tick like any other person's source. Two safety rules live here:

- a sample older than ``stale_after_s`` (0.3 s, wall clock) gives zero axes: the shim repeats held
  input every 100 ms, so a frozen tab or a dropped link means "hold still";
- one-shot buttons (hand-over, take back, stop) are latched until a tick has seen them, so a
  key tap shorter than a tick is never lost.

A third rule is about contact: in a state that ends on a force (pressing a button, setting a
mug down), the person's command is capped at the speed the Automaton uses near contact
(:data:`~costeer.execution.sources.guidance.FORCE_APPROACH_SPEED`). A key is all or nothing
(0.7 of full stick); held into a button at that speed, the set-point was still past the
contact when the 4 N transition fired, and the latch release spiked the wrist force past the
60 N limit (a fault, the run stopped). The cap makes that rarer, not impossible: see
docs/ui.md.

The executor polls this source every tick, also while the Automaton steers, so the latest
:class:`Observation` it was shown is kept (``observation``): the panel's guide line
(:mod:`costeer.ui.guide`) is computed from it.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable

import numpy as np

from costeer.execution.command import Command
from costeer.execution.observation import Observation
from costeer.execution.sources.base import CommandSource
from costeer.execution.sources.guidance import FORCE_APPROACH_SPEED, cap_speed
from costeer.geometry import Pose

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
        self._lock = threading.RLock()
        self.observation: Observation | None = None
        """The observation of the executor's latest tick (None before the first)."""
        self.T_w_entry_measured: Pose | None = None
        """Measured pose of the actuated frame when the current state was entered."""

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

    def take(self) -> tuple[np.ndarray, frozenset[str]]:
        """As :meth:`current`, consuming the latched buttons (a remote session sends them on)."""
        with self._lock:
            out = self.current()
            self._latched.clear()
            return out

    def state_entered(self, obs: Observation) -> None:
        self.T_w_entry_measured = obs.T_w_measured

    def command(self, obs: Observation) -> Command:
        self.observation = obs
        axes, buttons = self.current()
        with self._lock:
            self._latched.clear()
        if obs.state.transition.force is not None and obs.steering != "auto":
            axes = cap_speed(axes, float(obs.mapping.shaping.unshape(
                np.array([FORCE_APPROACH_SPEED]))[0]))
        return Command(axes, buttons, obs.time_s)
