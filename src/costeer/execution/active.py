"""The running form of one SCT state: its mapping, constraint, frames and transition inputs.

Built when the executor enters a state. It knows which robot frame to command (the link
the actuated frame is fixed to), the fixed transform from that link to the actuated frame,
how to find the target's pose at every tick (it moves with its anchor object; for a 1-D
motion it is frozen at entry, so that lifting a mug does not move the axis it is lifted
along), and how to build the active constraint from the target's pose.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from costeer.errors import ExecutionError, format_choices
from costeer.execution.command import Shaping
from costeer.execution.mappings import InputMapping, PathStartStop, make_mapping
from costeer.geometry import (
    Box,
    Cone,
    Constraint,
    Line,
    OrientationLimit,
    Plane,
    Pose,
    Sphere,
    Unconstrained,
)
from costeer.sct.model import ConstraintSpec, FrameRef, SCTState

__all__ = ["CONSTRAINT_KINDS", "ActiveState", "anchor_frame", "make_constraint"]

CONSTRAINT_KINDS = ("box", "cone", "line", "none", "orientation_limit", "plane", "sphere")
_FROZEN_TARGET_MAPPINGS = {"axis_1d", "coupled_rotation"}


@dataclass(frozen=True)
class PathShape:
    """Via-points for point-to-point motions: back out first, come in straight at the end.

    A hand that has just pressed a button or lifted a mug beside a microwave cannot swing
    straight to its next pose without sweeping its fingers through the panel; real
    point-to-point motions therefore retreat along the hand's approach axis, travel, and
    approach the target along its approach axis. Motions shorter than ``min_length_m`` stay
    a single geodesic.
    """

    retreat_m: float = 0.20
    approach_m: float = 0.12
    axis: str = "z"
    """The approach axis of the actuated frame (kitchen hands: +Z, see the conventions)."""
    min_length_m: float = 0.15

    def shape(self, mapping: PathStartStop, T_w_entry: Pose, T_w_target: Pose,
              workspace: Box | None = None) -> None:
        """Give ``mapping`` its via-points; the retreat point is kept inside ``workspace``."""
        length = float(np.linalg.norm(T_w_target.translation_m - T_w_entry.translation_m))
        if length < self.min_length_m:
            return
        if self.retreat_m > 0:
            back = -T_w_entry.axis(self.axis) * self.retreat_m
            retreat = Pose(T_w_entry.rotation, T_w_entry.translation_m + back)
            mapping.retreat = workspace.project(retreat) if workspace is not None else retreat
        mapping.approach_m = self.approach_m
        mapping.approach_axis = self.axis
        mapping.workspace = workspace


def make_constraint(spec: ConstraintSpec, T_w_target: Pose, T_w_actuated: Pose) -> Constraint:
    """The constraint of ``spec`` defined by the target frame's pose now."""
    p = spec.params
    kind = spec.kind
    if kind == "none":
        return Unconstrained()
    if kind == "cone":
        return Cone.from_frame(T_w_target, spec.axis, float(p.get("half_angle_rad", 0.35)))
    if kind == "line":
        return Line.from_frame(T_w_target, spec.axis)
    if kind == "plane":
        return Plane.from_frame(T_w_target, spec.axis)
    if kind == "box":
        return Box(T_w_target, np.array([p["hx_m"], p["hy_m"], p["hz_m"]], dtype=float))
    if kind == "sphere":
        return Sphere(T_w_target.translation_m, float(p["radius_m"]))
    if kind == "orientation_limit":
        axis_local = Pose.identity().axis(spec.axis)
        return OrientationLimit(axis_local, T_w_target.axis(spec.axis),
                                float(p["max_angle_rad"]))
    raise ExecutionError(f"unknown constraint {kind!r}; "
                         f"{format_choices(kind, CONSTRAINT_KINDS, 'constraints')}")


def anchor_frame(ref: FrameRef) -> str:
    """The robot-interface frame name whose pose carries ``ref`` (a link or an instance)."""
    if ref.link is not None:
        return f"{ref.anchor}/{ref.link}"
    return ref.anchor


def _pose_of(ref: FrameRef, frames: Mapping[str, Pose]) -> Pose:
    if ref.link is None and ref.anchor == "world":
        return ref.offset
    return frames[anchor_frame(ref)] @ ref.offset


@dataclass
class ActiveState:
    """Per-state runtime values; see the module docstring."""

    state: SCTState
    mapping: InputMapping
    command_frame: str
    """The robot frame that is commanded (a link: ``edan_arm/panda_hand``)."""
    T_link_actuated: Pose
    """Fixed transform from the commanded link to the actuated frame."""
    entered_s: float
    T_w_entry_set: Pose
    """Set-point of the actuated frame at entry."""
    T_w_entry_measured: Pose
    frozen_target: Pose | None
    finger_target: np.ndarray | None
    force_tare_w: np.ndarray
    """World-frame wrist force at entry [N], subtracted for the force condition."""

    @classmethod
    def enter(cls, state: SCTState, hand_frame: str, frames: Mapping[str, Pose],
              T_w_hand_set: Pose, force_w: np.ndarray, time_s: float,
              shaping: Shaping | None = None, path: PathShape | None = None,
              workspace: Box | None = None, T_hand_grip: Pose | None = None
              ) -> ActiveState:
        """Build the runtime of ``state`` from the frames read at entry.

        ``frames`` holds the poses of :meth:`frames_needed`; ``T_w_hand_set`` is the hand
        link's current set-point (kept continuous from state to state). ``path`` adds
        retreat and approach via-points to point-to-point motions. ``T_hand_grip``: a
        state that moves a frame of the hand actuates it as if the hand were there, in the
        hand's frame (the held object's planned grip, :mod:`costeer.execution.grip`).
        """
        ref = state.motion_ref
        if ref is None:
            command_frame, T_link_act = hand_frame, Pose.identity()
        elif ref.link is not None:
            command_frame, T_link_act = anchor_frame(ref), ref.offset
        else:  # a frame of a held object (a bottle's tip): rigid with the hand while held
            command_frame = hand_frame
            T_link_act = frames[hand_frame].inverse() @ _pose_of(ref, frames)
        if T_hand_grip is not None and command_frame == hand_frame and \
                (ref is None or ref.link is not None):
            T_link_act = T_hand_grip @ T_link_act
        if command_frame not in frames:
            raise ExecutionError(f"state {state.index}: frame {command_frame!r} was not read")
        T_w_link_set = T_w_hand_set if command_frame == hand_frame else frames[command_frame]
        spec = state.mapping
        base = shaping or Shaping()
        mapping = make_mapping(spec.kind, spec.axis, {
            "max_speed_m_s": spec.speed_mps, "max_rate_rad_s": spec.angular_speed_radps,
            **dict(getattr(spec, "params", {}) or {})}, base)
        target_frame = state.target.frame if state.target.kind == "frame" else None
        frozen = None
        if target_frame is not None and spec.kind in _FROZEN_TARGET_MAPPINGS:
            frozen = _pose_of(target_frame, frames)
        fingers = None
        if state.target.kind == "fingers" and state.target.fingers is not None:
            fingers = np.asarray(state.target.fingers, dtype=float)
        entry_set = T_w_link_set @ T_link_act
        if isinstance(mapping, PathStartStop) and path is not None and target_frame is not None:
            path.shape(mapping, entry_set, _pose_of(target_frame, frames), workspace)
        return cls(state, mapping, command_frame, T_link_act, time_s, entry_set,
                   frames[command_frame] @ T_link_act, frozen, fingers,
                   np.asarray(force_w, dtype=float).copy())

    @staticmethod
    def frames_needed(state: SCTState, hand_frame: str) -> tuple[str, ...]:
        """Robot-interface frames to read every tick for ``state``."""
        names = [hand_frame]
        for ref in (state.motion_ref, state.target.frame if state.target.kind == "frame"
                    else None):
            if ref is not None and not (ref.link is None and ref.anchor == "world"):
                names.append(anchor_frame(ref))
        return tuple(dict.fromkeys(names))

    def target_pose(self, frames: Mapping[str, Pose], fallback: Pose) -> Pose:
        """The target frame's pose now (frozen for 1-D motions; ``fallback`` for fingers)."""
        if self.frozen_target is not None:
            return self.frozen_target
        ref = self.state.target.frame if self.state.target.kind == "frame" else None
        return fallback if ref is None else _pose_of(ref, frames)

    def actuated(self, T_w_link: Pose) -> Pose:
        """The actuated frame's pose for a pose of the commanded link."""
        return T_w_link @ self.T_link_actuated

    def link_for(self, T_w_actuated: Pose) -> Pose:
        """The commanded link's pose that puts the actuated frame at ``T_w_actuated``."""
        return T_w_actuated @ self.T_link_actuated.inverse()

    def constraint(self, T_w_target: Pose, T_w_actuated: Pose) -> Constraint:
        """The active constraint now.

        For a 1-D motion (``axis_1d``) a line constraint runs through the actuated frame's
        position at entry, along the target's axis: the frame moves along the axis from
        where it is (a hand lifting a mug is not pulled onto the mug's own axis).
        """
        spec = self.state.constraint
        if spec.kind == "line" and self.mapping.kind == "axis_1d":
            return Line(self.T_w_entry_set.translation_m, T_w_target.axis(spec.axis))
        return make_constraint(spec, T_w_target, T_w_actuated)
