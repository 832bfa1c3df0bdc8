"""A person at the keyboard, for the browser tests: reads the guide line, holds the keys.

The station's status panel shows what the running state asks for (:mod:`costeer.ui.guide`):
``Next (#3 reach_position, t 12.3 s): hold W 3.1 cm, D 0.4 cm`` or ``hold Space to follow the
path``. :class:`KeyDriver` reads that line from the page (nothing from the server) and presses
the keys a person would: Space held through a path state; the named translation keys in
pulses whose length is the distance over the key speed (long far away, short taps near the
goal), then a look at the line again once it shows the hand after the pulse (its robot clock
``t`` has passed the key release plus a settling time).
It never touches the keyboard while the line says the Automaton steers.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from dataclasses import dataclass

from playwright.sync_api import Page
from tests.ui.conftest import HANG_S

__all__ = ["KeyDriver", "Reading", "read_guide"]

KEY_SPEED_M_S = 0.08
"""About how fast a held key moves the hand (0.7 of full stick at 0.12 m/s) [m/s]."""
GAIN = 0.85
"""Fraction of the shown distance a pulse aims for (undershoot rather than overshoot)."""
PULSE_S = (0.04, 1.0)
"""Shortest and longest key pulse [s]."""
PUSH_PULSE_S = 0.12
"""Longest pulse while pushing for a force (a button): taps, as a careful person presses
(the station caps the speed in such states, see ``costeer.ui.source``)."""
MIN_KEY_M = 0.002
"""Components shorter than this are left alone (the goals' tolerances are >= 5 mm) [m]."""

SETTLE_S = 0.25
"""After a pulse, look again at a line this much (robot time) past the key release [s]."""

LOOK_AGAIN_S = 60.0
"""How long to wait for that line before steering from whatever the page shows [s]."""

_LINE = re.compile(r"Next \(#(\d+) (\w+), t (\d+(?:\.\d+)?) s\): (.*)")
_KEY = re.compile(r"\b([WSADRF]) (\d+(?:\.\d+)?) cm")


@dataclass(frozen=True)
class Reading:
    """The guide line as read from the page."""

    text: str
    state: int
    operation: str
    time_s: float
    """The robot clock of the tick the line describes [s]."""
    read_at: float
    """``time.monotonic()`` when it was read."""
    keys: tuple[tuple[str, float], ...]
    """(key, metres to go) as shown."""
    space: bool
    """"hold Space": a path state."""
    automaton: bool
    pushing: bool
    """A force transition ("until 4 N")."""


def read_guide(page: Page) -> Reading | None:
    """The guide line now, or None when nothing runs (the line is empty)."""
    for text in page.locator("p", has_text="Next (#").all_inner_texts():
        m = _LINE.search(text)
        if m:
            rest = m.group(4)
            keys = tuple((k, float(d) / 100.0) for k, d in _KEY.findall(rest))
            return Reading(text, int(m.group(1)), m.group(2), float(m.group(3)),
                           time.monotonic(), keys, "hold Space" in rest,
                           "Automaton steers" in rest, " N (now " in rest)
    return None


class KeyDriver:
    """Steers the running SCT from the guide line with the page's keyboard."""

    def __init__(self, page: Page):
        self.page = page
        self.pulses = 0
        """Translation-key pulses sent (a test may check the person did steer)."""
        self.space_states: set[int] = set()
        """States driven by holding Space."""

    def drive(self, until: Callable[[Reading], bool], what: str, timeout_s: float = HANG_S) -> None:
        """Steer until ``until(reading)`` holds or the run ends (the line disappears)."""
        deadline = time.monotonic() + timeout_s
        last: Reading | None = None
        while time.monotonic() < deadline:
            r = read_guide(self.page)
            if r is None or until(r):
                return
            last = r
            if r.automaton:
                time.sleep(0.1)
            elif r.space:
                self._hold_space(r.state, deadline)
            elif any(d >= MIN_KEY_M for _, d in r.keys):
                self._pulse(r)
            else:
                time.sleep(0.1)  # fingers moving, or at the goal: the transition fires
        raise AssertionError(f"timed out after {timeout_s:.0f} s steering to {what}; "
                             f"the guide said: {last.text if last else '(nothing)'}")

    def _hold_space(self, state: int, deadline: float) -> None:
        self.space_states.add(state)
        self.page.keyboard.down("Space")
        try:
            while time.monotonic() < deadline:
                r = read_guide(self.page)
                if r is None or r.state != state or not r.space:
                    return
                time.sleep(0.1)
        finally:
            self.page.keyboard.up("Space")

    def _pulse(self, r: Reading) -> None:
        """Hold each named key for its share of the distance, then wait for a new line."""
        keys = [(k, d) for k, d in r.keys if d >= MIN_KEY_M]
        lo, hi = PULSE_S
        hi = PUSH_PULSE_S if r.pushing else hi
        ends = {k: min(hi, max(lo, GAIN * d / KEY_SPEED_M_S)) for k, d in keys}
        self.pulses += 1
        t0 = time.monotonic()
        for key in ends:
            self.page.keyboard.down(f"Key{key}")
        try:
            for key, end in sorted(ends.items(), key=lambda kv: kv[1]):
                time.sleep(max(0.0, t0 + end - time.monotonic()))
                self.page.keyboard.up(f"Key{key}")
        finally:
            for key in ends:
                self.page.keyboard.up(f"Key{key}")
        # Look again at a line drawn after the hand has settled: its robot clock must have
        # passed the release (the line's clock plus the wall time since it was read).
        wanted_s = r.time_s + (time.monotonic() - r.read_at) + SETTLE_S
        # Behind real time (a loaded machine) that takes longer than the pulse did; a stale line
        # would make the next pulse overshoot, so the give-up only bounds a hang.
        give_up = time.monotonic() + LOOK_AGAIN_S
        while time.monotonic() < give_up:
            now = read_guide(self.page)
            if now is None or now.state != r.state or now.time_s >= wanted_s:
                return
            time.sleep(0.03)
