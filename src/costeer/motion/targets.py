"""Where an SCT state wants its actuated frame to end up, as a pose in the world.

``reach_full_pose`` goes to the target frame (its world pose when the SCT was generated);
``reach_position`` to the target's position, keeping the rotation the frame had when the
state was entered (its input mapping translates only). ``local_axis_motion`` moves the
actuated frame by ``threshold`` along an axis of the target frame, keeping its orientation;
``rotate_about`` turns it by ``threshold`` about an axis through the target's origin. Other
states (fingers) move no frame. An actuated frame on a held object (a bottle's tip) rides on
the link that holds it, at the object's pose relative to that link.

:func:`planning_tolerances` is the one rule, for the check and for execution, of how close a
planned point-to-point motion aims and how far it may be relaxed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from costeer.geometry import Pose, rotation_exp
from costeer.motion.frames import LinkFrame

if TYPE_CHECKING:
    from costeer.motion.model import KinematicModel
    from costeer.sct.model import SCTState, TransitionSpec

__all__ = [
    "PlanningTolerance",
    "actuated_frame",
    "goal_pose",
    "is_planned",
    "may_touch",
    "planning_tolerances",
    "state_target",
    "target_frame_pose",
]

_CONTACT_OPERATIONS = {"reach_position", "local_axis_motion", "rotate_about"}


@dataclass(frozen=True)
class PlanningTolerance:
    """How close a planned motion aims at a state's target, and how far it may give way."""

    position_tol_m: float
    """Half-size of the position box the plan aims for [m]."""
    angle_tol_rad: float
    relax_position_m: float
    """How much the box may widen when the aim is out of reach [m]: up to the largest box
    inside the state's own position tolerance (a sphere), never beyond it."""
    relax_angle_rad: float
    """How much the angle may widen [rad]: up to the state's own angle tolerance."""


def planning_tolerances(transition: TransitionSpec) -> PlanningTolerance:
    """The plan aims at half the state's tolerances (a person or the tracking error may use
    the other half) and may relax up to the state's own tolerances, never beyond."""
    box_m = transition.tolerance_m / math.sqrt(3.0)  # the cube inside the tolerance sphere
    angle = transition.angle_tolerance_rad
    return PlanningTolerance(box_m / 2.0, angle / 2.0, box_m / 2.0, angle / 2.0)


def is_planned(state: SCTState) -> bool:
    """Whether execution plans a joint path into this state (a point-to-point motion)."""
    return (state.mapping.kind == "path_start_stop" and state.target.kind == "frame"
            and state.constraint.kind == "none" and state.motion_ref is not None)


def may_touch(state: SCTState) -> tuple[str, ...]:
    """The instances a Cartesian state may touch: its target's object (the instance that
    holds the frame, even when it is authored relative to another: a table's place beside
    the microwave touches the table), when the state is meant to touch it (a push, an axis
    motion, a force transition); the one rule for the check and for execution's check at
    the state's entry."""
    owner = state.target.frame.owner if state.target.frame else None
    touching = state.operation in _CONTACT_OPERATIONS or state.transition.force is not None
    return (owner,) if touching and owner else ()


def target_frame_pose(state: SCTState, model: KinematicModel, q: np.ndarray) -> Pose | None:
    """The world pose of the state's target frame (a link frame by FK at ``q``)."""
    ref = state.target.frame
    if ref is None:
        return None
    if ref.pose_world is not None:
        return ref.pose_world
    if ref.link is not None:
        return model.fk(q, LinkFrame(ref.link, ref.offset))
    return None


def actuated_frame(state: SCTState, held: Mapping[str, LinkFrame] | None = None
                   ) -> LinkFrame | None:
    """The state's actuated frame on a robot link: a link frame, or a frame of a held
    object (``held``: instance -> the holding link at ``T_link_object``); None otherwise."""
    ref = state.motion_ref
    if ref is None:
        return None
    if ref.link is not None:
        return LinkFrame(ref.link, ref.offset)
    holder = (held or {}).get(ref.anchor)
    if holder is None:
        return None
    return LinkFrame(holder.link, holder.offset @ ref.offset)


def state_target(state: SCTState, model: KinematicModel, q: np.ndarray,
                 held: Mapping[str, LinkFrame] | None = None) -> tuple[LinkFrame, Pose] | None:
    """(actuated frame, its goal pose in the world) of a motion state; None otherwise.

    ``held``: the objects the robot holds (instance -> holding link at ``T_link_object``),
    for states that move a frame of a held object (pouring moves the bottle's tip).
    """
    if state.target.kind != "frame":
        return None
    frame = actuated_frame(state, held)
    if frame is None:
        return None
    T_target = target_frame_pose(state, model, q)
    if T_target is None:
        return None
    goal = goal_pose(state, model.fk(q, frame), T_target)
    return None if goal is None else (frame, goal)


def goal_pose(state: SCTState, T_w_actuated: Pose, T_w_target: Pose) -> Pose | None:
    """Where the state takes the actuated frame, from its pose at entry ``T_w_actuated`` and
    the target frame's ``T_w_target`` (the check passes forward kinematics, execution the
    measured frames); None for states that move no frame."""
    op, tr = state.operation, state.transition
    current = T_w_actuated
    if op == "reach_full_pose":
        return T_w_target
    if op == "reach_position":  # a translation mapping holds the rotation of the entry pose
        return Pose(current.rotation, T_w_target.translation_m)
    if op == "local_axis_motion" and tr.threshold is not None:
        axis = T_w_target.axis(tr.axis or state.mapping.axis or "z")
        return Pose(current.rotation, current.translation_m + tr.threshold * axis)
    if op == "rotate_about" and tr.threshold is not None:
        axis = T_w_target.axis(tr.axis or state.mapping.axis or "z")
        R = rotation_exp(tr.threshold * axis)
        p = T_w_target.translation_m + R @ (current.translation_m - T_w_target.translation_m)
        return Pose(R @ current.rotation, p)
    return None
