"""Recovery: when a state fails, find out where the task stands, replan, and go on.

A failed state (a timeout, a slipped mug, an unreachable target) leaves the symbolic state
uncertain: the block effects applied so far say what *should* hold. A :class:`Recovery`
estimates what *does* hold from the robot's perception (for the simulator: its ground truth;
on a robot: perception), and asks the planner for a new SCT from there to the same goal,
avoiding the grounded CATs that failed (as ``plan --check`` does): a motion that could not
be planned, a blocked target or an arm that stopped tracking excludes its grounding at once,
any other failure when the same grounding fails a second time. A motion that failed in a
world other than the one its plan was made on is not held against its grounding: the
facts differ (a door stayed shut), or perception has fitted an object anew since (a mug
seen once the door opened: a grasp copy chosen on its prior pose turns with the fit), so
the next plan judges it again on the world as it is now. The next plan therefore uses
another object-robot set, another instance or another order. The executor logs why, what it
believed, what it found and the new plan, then continues.

The executor only sees this interface; the application (``costeer run``) provides the
estimator and the planner, so execution stays free of planner and simulator imports.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from costeer.sct.model import SCT
from costeer.world.facts import Atom
from costeer.world.state import WorldState

__all__ = ["MOTION_FAULTS", "CallbackRecovery", "Recovery"]

MOTION_FAULTS = frozenset({"motion_not_planned", "target_blocked", "not_tracking"})
"""Faults that say the grounding's motion cannot be done from here: replanning excludes it."""


@runtime_checkable
class Recovery(Protocol):
    """Estimate the symbolic state after a failure, and replan from it."""

    def estimate(self, believed: WorldState) -> frozenset[Atom]:
        """The facts that hold now (``believed`` is what the block effects say)."""
        ...

    def replan(self, state: WorldState, exclude: Sequence[Any] = ()) -> SCT | None:
        """A new SCT from ``state`` to the goal that uses none of the grounded CATs in
        ``exclude`` (entries of an SCT's ``plan``), or None when there is no such plan."""
        ...

    # Optional (the executor asks for it when present):
    # ``world_changed() -> bool``: the world replanning would read differs from the one the
    # running plan was made on (perception has fitted an object since).


@dataclass(frozen=True)
class CallbackRecovery:
    """A :class:`Recovery` made of two functions (``replan_fn(state, exclude)``)."""

    estimate_fn: Callable[[WorldState], frozenset[Atom]]
    replan_fn: Callable[[WorldState, Sequence[Any]], SCT | None]
    changed_fn: Callable[[], bool] | None = None
    """Whether the world has changed since the running plan was made (see
    :meth:`world_changed`); None: it never does."""

    def estimate(self, believed: WorldState) -> frozenset[Atom]:
        return self.estimate_fn(believed)

    def replan(self, state: WorldState, exclude: Sequence[Any] = ()) -> SCT | None:
        return self.replan_fn(state, tuple(exclude))

    def world_changed(self) -> bool:
        """The world replanning reads differs from the one the running plan was made on."""
        return self.changed_fn is not None and self.changed_fn()
