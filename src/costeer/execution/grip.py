"""Put a held object where the plan puts it, whatever the hand's measured grip on it.

The states after a grasp target the hand (a place's ``pre_place`` and ``place`` are poses of
the hand in the kitchen library's sets), which puts the object where the plan and ``plan
--check`` put it only if the object sits in the hand as planned: where the grasp state's
target puts the hand relative to the object. It does not quite: a line to the grasp ends
when the hand is within the state's tolerance (a person stops short, and so does the
Automaton's set-point), and the fingers closing shift the object a little. Demo 2's wide
seed 8: the hand stopped 5.5 mm short on the grasp line, the mug sat 7 mm further out in the
hand than the check had it, and its handle then went 3 mm into the microwave's base on the
place line the check had accepted 0.3 cm clear with the planned grip.

A real system places the object, not the hand: it measures the object in the hand and moves
the hand so that the object goes where the plan has it. :class:`Grips` records the planned
grip of each object when its hold begins (:func:`planned_grip`: from the grasp state's
target, the same for the check, whose hand reaches the target), and
:meth:`Grips.correction` gives the hand-fixed frame that stands where the hand would with the
planned grip (``T_hand_virtual = T_hand_object_measured @ T_hand_object_planned^-1``). A
state that moves the hand while it holds an object, towards a target the object does not
carry, actuates that frame instead of the hand
(:meth:`~costeer.execution.active.ActiveState.enter`): its target, line, transition and
entry check are about where the object goes, as the check planned them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from costeer.geometry import Pose, angle_between_rotations
from costeer.sct.model import SCTState

__all__ = ["MAX_CORRECTION_M", "MAX_CORRECTION_RAD", "Grips", "corrects", "planned_grip"]

MAX_CORRECTION_M = 0.02
"""Largest correction applied [m]: a grasp stops within its 1 cm tolerance and the fingers
shift the object by millimetres (7 mm in demo 2's seed 8); more means the planned grip is
not this hold's (a recovery's plan, a grasp the executor did not see), and none is applied."""
MAX_CORRECTION_RAD = np.radians(10.0)
"""Largest correction's angle applied [rad] (seed 8: 1.1 degrees)."""


def corrects(state: SCTState, held: Sequence[str]) -> bool:
    """Whether ``state`` moves a frame of the hand (its link frame or the hand itself)
    while an object is ``held``, towards a target that no held object carries (a place; not
    a lift along the held mug's own axis, nor a pour, whose frame is the bottle's)."""
    target = state.target.frame if state.target.kind == "frame" else None
    ref = state.motion_ref
    return (bool(held) and target is not None and target.anchor not in held
            and (ref is None or ref.link is not None))


def planned_grip(states: Sequence[SCTState], before: int, instance: str) -> Pose | None:
    """``T_hand_object`` that the plan expects for ``instance`` grasped before state
    ``before`` (an index into ``states``): from the last state before it that moves a frame
    of the hand (its link frame or the hand itself) to a frame that ``instance`` carries,
    the grasp (None: no such state, e.g. a run that starts with the object in the hand).
    Asked at the first state the object is held in, whose grasp is the last such state."""
    for state in reversed(states[:before]):
        target = state.target.frame if state.target.kind == "frame" else None
        if target is None or target.link is not None or target.anchor != instance:
            continue
        ref = state.motion_ref
        if ref is not None and ref.link is None:
            return None  # a frame of an object moves: not a grasp by the hand
        T_link_actuated = Pose.identity() if ref is None else ref.offset
        # at the target: T_w_obj @ offset = T_w_hand @ T_link_actuated
        return T_link_actuated @ target.offset.inverse()
    return None


@dataclass
class Grips:
    """The planned grip of each held object (``T_hand_object``), from its hold's start."""

    planned: dict[str, Pose] = field(default_factory=dict)

    def update(self, held: Sequence[str], states: Sequence[SCTState], index: int) -> None:
        """Forget released objects; record the planned grip of newly held ones (the SCT's
        ``states`` up to ``index``, the state being entered)."""
        for name in list(self.planned):
            if name not in held:
                del self.planned[name]
        for name in held:
            if name not in self.planned:
                grip = planned_grip(states, index, name)
                if grip is not None:
                    self.planned[name] = grip

    def correction(self, held: Sequence[str], T_w_hand: Pose,
                   frames: Mapping[str, Pose]) -> Pose:
        """``T_hand_virtual``: where the hand would be, in the hand's frame, if the one held
        object sat in it as planned (identity without exactly one held object with a
        planned grip and a measured pose in ``frames``)."""
        known = [n for n in held if n in self.planned and n in frames]
        if len(known) != 1 or len(held) != 1:
            return Pose.identity()
        name = known[0]
        T = T_w_hand.inverse() @ frames[name] @ self.planned[name].inverse()
        if float(np.linalg.norm(T.translation_m)) > MAX_CORRECTION_M or \
                angle_between_rotations(T.rotation, np.eye(3)) > MAX_CORRECTION_RAD:
            return Pose.identity()
        return T

    def clear(self) -> None:
        """Forget every planned grip: a recovery's new plan starts from the objects as measured."""
        self.planned.clear()
