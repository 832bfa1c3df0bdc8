"""A scripted source: replays a fixed list of timed commands (for tests and demos).

Each step holds from its ``start_s`` (on the executor clock) until the next one. After
``end_s`` the script falls silent (returns None), which is how tests exercise the
no-fresh-command watchdog. By default it stands in for a person's device (``is_person``).
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from costeer.execution.command import Command
from costeer.execution.observation import Observation
from costeer.execution.sources.base import CommandSource

__all__ = ["ScriptStep", "ScriptedSource"]


@dataclass(frozen=True)
class ScriptStep:
    """From ``start_s`` on, send ``axes`` with ``buttons`` pressed."""

    start_s: float
    axes: tuple[float, float, float] = (0.0, 0.0, 0.0)
    buttons: frozenset[str] = field(default_factory=frozenset)


class ScriptedSource(CommandSource):
    """Replays ``steps`` (sorted by start time); silent before the first and after ``end_s``."""

    name = "script"

    def __init__(self, steps: Sequence[ScriptStep], end_s: float = np.inf,
                 is_person: bool = True, name: str = "script"):
        self.steps = tuple(sorted(steps, key=lambda s: s.start_s))
        self._starts = [s.start_s for s in self.steps]
        self.end_s = float(end_s)
        self.is_person = is_person
        self.name = name

    def command(self, obs: Observation) -> Command | None:
        t = obs.time_s
        i = bisect_right(self._starts, t) - 1
        if i < 0 or t > self.end_s:
            return None
        step = self.steps[i]
        return Command(np.array(step.axes, dtype=float), step.buttons, t)
