"""Turn the frames of one object-robot set in an SCT (a symmetric copy of a grasp).

``lab_mug/grasp/edan_arm/pre_grasp`` is ``T_mug_frame``; its copy turned by ``T_mug_turned``
(a rotation about the mug's symmetry axis) is ``T_mug_turned @ T_mug_frame``. Every frame of the
set in one grounded CAT turns together, so the approach, the grasp and the lift stay one
motion; the check and execution read the same turned frames. Pure: no kinematics here.
"""

from __future__ import annotations

from dataclasses import replace

from costeer.geometry import Pose
from costeer.sct.model import SCT, FrameRef, SCTState

__all__ = ["set_frame_prefix", "turn_set_frames"]


def set_frame_prefix(ref: FrameRef | None) -> str | None:
    """``instance/set/robot/`` of a frame that comes from an object-robot set (and moves with
    that instance), or None for other frames (link frames, the object's own frames)."""
    if ref is None or ref.link is not None:
        return None
    parts = ref.name.split("/")
    if len(parts) != 4 or parts[0] != ref.anchor:
        return None
    return "/".join(parts[:3]) + "/"


def _turned(ref: FrameRef | None, prefix: str, T_anchor_turned: Pose) -> FrameRef | None:
    if ref is None or set_frame_prefix(ref) != prefix:
        return ref
    offset = T_anchor_turned @ ref.offset
    pose = None
    if ref.pose_world is not None:
        T_world_anchor = ref.pose_world @ ref.offset.inverse()
        pose = T_world_anchor @ offset
    return replace(ref, offset=offset, pose_world=pose)


def _turn_state(state: SCTState, prefix: str, T_anchor_turned: Pose) -> SCTState:
    target = state.target
    if target.kind == "frame":
        target = replace(target, frame=_turned(target.frame, prefix, T_anchor_turned))
    return replace(state, motion_ref=_turned(state.motion_ref, prefix, T_anchor_turned),
                   target=target)


def turn_set_frames(sct: SCT, action_index: int, prefix: str, T_anchor_turned: Pose) -> SCT:
    """``sct`` with the frames under ``prefix`` (see :func:`set_frame_prefix`) of the states of
    grounded CAT ``action_index`` turned by ``T_anchor_turned`` in their anchor's frame."""
    states = tuple(_turn_state(s, prefix, T_anchor_turned) if s.action_index == action_index
                   else s for s in sct.states)
    return replace(sct, states=states)
