"""Verify a grasp at the grasp: the fingers' measured closure says whether they hold anything.

A block that ends by closing the fingers and asserts that the robot holds an object
(``(grasped red_mug edan_arm)``, :attr:`~costeer.execution.monitors.SafetyLimits.
held_predicate`) is only true when the object stopped the fingers: a finger closing on the
object stops short of its target (the grasp sets ask for more closure than the object
leaves, so the servos squeeze it), while a finger that reaches its target closed on nothing.
Before the block's effect is applied the executor reads the fingers: if any of them came
within :data:`GRASP_MISS_FRACTION` of its range (plus the fingers' done tolerance) of its
target, the grasp state fails with ``grasp_missed`` (recoverable); the fingers open again to
where the action opened them, and recovery replans the grasp from where the object really
is instead of the run carrying on with an empty hand. Without it the miss showed only as a
``slipped`` fault once the lift or the carry had taken the hand 3 cm from the object, and
the estimate, reading the mug beside the hand, could believe it held (Jaco demo 1, wide seed
9: one finger stopped on the mug's body at 0.21 rad, the other closed to 1.5 rad on nothing).

This needs no contact sensing, only the finger positions every hand reports; a hand with
independent fingers (the Jaco) also shows a grasp held by one finger only. A grasp whose
closing target is the object's own width (no squeeze) would read as a miss: the library's
grasp sets close past the object (``docs/world-format.md``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from costeer.execution.monitors import Fault
from costeer.execution.transitions import FINGER_TOLERANCE
from costeer.robot.interface import RobotInfo
from costeer.sct.model import SCTBlock, SCTState

__all__ = ["GRASP_MISS_FRACTION", "asserted_holds", "fingers_on_nothing", "grasp_fault",
           "opening_of"]

GRASP_MISS_FRACTION = 0.03
"""A closing finger that ends within this fraction of its joint range of its target, beyond
the :data:`~costeer.execution.transitions.FINGER_TOLERANCE` at which a finger state counts
as done, met nothing [1]: 0.047 rad for the Jaco's 1.51 rad, 3.2 mm for the Panda's 4 cm.
Measured: the Jaco's fingers stop 0.12-0.26 rad short of 1.5 on the mug handle's 1 cm bar
and reach 1.5 (within 0.002) on nothing; the Panda's stop 4.4-5.3 mm short of 0 on the bar
(wide demo 1 seed 0)."""


def asserted_holds(block: SCTBlock, robot: str, predicate: str) -> tuple[str, ...]:
    """The objects ``block``'s effect says ``robot`` now holds (``(predicate obj robot)``)."""
    return tuple(lit.atom.args[0] for lit in block.effect
                 if lit.positive and lit.atom.predicate == predicate
                 and len(lit.atom.args) == 2 and lit.atom.args[1] == robot)


def fingers_on_nothing(fingers: np.ndarray, target: np.ndarray, lower: np.ndarray,
                       upper: np.ndarray) -> tuple[int, ...]:
    """Indices of the fingers that ended at their target (within :data:`GRASP_MISS_FRACTION`
    of their range ``upper - lower``): nothing stopped them. A target beyond a limit counts
    as the limit (a finger closing on nothing stops there); a finger without a finite range
    is never judged (no margin to judge it by)."""
    lo, hi = np.asarray(lower, float), np.asarray(upper, float)
    finite = np.isfinite(lo) & np.isfinite(hi)
    span = np.where(finite, np.abs(hi - lo), 0.0)
    goal = np.where(finite, np.clip(np.asarray(target, float), np.minimum(lo, hi),
                                    np.maximum(lo, hi)), np.asarray(target, float))
    gap = np.abs(np.asarray(fingers, float) - goal)
    return tuple(int(i) for i in np.flatnonzero(finite & (gap <= FINGER_TOLERANCE
                                                          + GRASP_MISS_FRACTION * span)))


def grasp_fault(state: SCTState, block: SCTBlock, info: RobotInfo, fingers: np.ndarray,
                predicate: str, time_s: float) -> Fault | None:
    """``grasp_missed`` when ``state``, the last of ``block``, closed the fingers to assert a
    hold and a finger (measured: ``fingers``) reached its target; None otherwise (also when
    the state moves no fingers, or its target does not match the robot's fingers)."""
    if state.target.kind != "fingers" or state.target.fingers is None:
        return None
    held = asserted_holds(block, state.robot, predicate)
    target = np.asarray(state.target.fingers, dtype=float)
    if not held or target.shape != np.shape(fingers) or target.shape != info.finger_lower.shape:
        return None
    empty = fingers_on_nothing(fingers, target, info.finger_lower, info.finger_upper)
    if not empty:
        return None
    names = ", ".join(info.finger_joints[i] for i in empty)
    at = ", ".join(f"{float(v):.3f}" for v in fingers)
    return Fault("grasp_missed", f"{' '.join(held)} not held: {names} closed to the target "
                 f"on nothing (fingers at {at}, target "
                 f"{', '.join(f'{float(v):g}' for v in target)}) "
                 f"({state.grounded_action}, block {block.name})",
                 state.index, time_s, recoverable=True)


def opening_of(states: Sequence[SCTState], state: SCTState) -> np.ndarray | None:
    """The finger target of the last state before ``state`` in its grounded action that
    moves the fingers (the approach's opening): where a missed grasp's fingers go back to
    before recovery reads the scene; None when the action has none."""
    opened = [s.target.fingers for s in states[:state.index]
              if s.action_index == state.action_index and s.target.kind == "fingers"
              and s.target.fingers is not None]
    return np.asarray(opened[-1], dtype=float) if opened else None
