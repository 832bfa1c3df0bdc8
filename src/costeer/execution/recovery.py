"""Recovery: when a state fails, find out where the task stands, replan, and go on.

A failed state (a timeout, a slipped mug, an unreachable target) leaves the symbolic state
uncertain: the block effects applied so far say what *should* hold. A :class:`Recovery`
estimates what *does* hold from the robot's perception (for the simulator: its ground truth;
on a robot: perception), and asks the planner for a new SCT from there to the same goal.
The executor logs why, what it believed, what it found and the new plan, then continues.

The executor only sees this interface; the application (``costeer run``) provides the
estimator and the planner, so execution stays free of planner and simulator imports.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from costeer.sct.model import SCT
from costeer.world.facts import Atom
from costeer.world.state import WorldState

__all__ = ["CallbackRecovery", "Recovery"]


@runtime_checkable
class Recovery(Protocol):
    """Estimate the symbolic state after a failure, and replan from it."""

    def estimate(self, believed: WorldState) -> frozenset[Atom]:
        """The facts that hold now (``believed`` is what the block effects say)."""
        ...

    def replan(self, state: WorldState) -> SCT | None:
        """A new SCT from ``state`` to the goal, or None when there is no plan."""
        ...


@dataclass(frozen=True)
class CallbackRecovery:
    """A :class:`Recovery` made of two functions."""

    estimate_fn: Callable[[WorldState], frozenset[Atom]]
    replan_fn: Callable[[WorldState], SCT | None]

    def estimate(self, believed: WorldState) -> frozenset[Atom]:
        return self.estimate_fn(believed)

    def replan(self, state: WorldState) -> SCT | None:
        return self.replan_fn(state)
