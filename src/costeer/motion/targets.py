"""Where an SCT state wants its actuated frame to end up, as a pose in the world.

``reach_full_pose`` goes to the target frame (its world pose when the SCT was generated);
``reach_position`` to the target's position, keeping the rotation the frame had when the
state was entered (its input mapping translates only). ``local_axis_motion`` moves the
actuated frame by ``threshold`` along an axis of the target frame, keeping its orientation;
``rotate_about`` turns it by ``threshold`` about an axis through the target's origin. Other
states (fingers) move no frame.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from costeer.geometry import Pose, rotation_exp
from costeer.motion.frames import LinkFrame

__all__ = ["state_target"]


def _target_frame_pose(state: Any, model: Any, q: np.ndarray) -> Pose | None:
    ref = state.target.frame
    if ref is None:
        return None
    if ref.pose_world is not None:
        return ref.pose_world
    if ref.link is not None:
        return model.fk(q, LinkFrame(ref.link, ref.offset))
    return None


def state_target(state: Any, model: Any, q: np.ndarray) -> tuple[LinkFrame, Pose] | None:
    """(actuated frame, its goal pose in the world) of a motion state; None otherwise."""
    if state.motion_ref is None or state.motion_ref.link is None or state.target.kind != "frame":
        return None
    frame = LinkFrame(state.motion_ref.link, state.motion_ref.offset)
    T_target = _target_frame_pose(state, model, q)
    if T_target is None:
        return None
    op, tr = state.operation, state.transition
    if op == "reach_full_pose":
        return frame, T_target
    current = model.fk(q, frame)
    if op == "reach_position":  # a translation mapping holds the rotation of the entry pose
        return frame, Pose(current.rotation, T_target.translation_m)
    if op == "local_axis_motion" and tr.threshold is not None:
        axis = T_target.axis(tr.axis or state.mapping.axis or "z")
        return frame, Pose(current.rotation, current.translation_m + tr.threshold * axis)
    if op == "rotate_about" and tr.threshold is not None:
        axis = T_target.axis(tr.axis or state.mapping.axis or "z")
        R = rotation_exp(tr.threshold * axis)
        p = T_target.translation_m + R @ (current.translation_m - T_target.translation_m)
        return frame, Pose(R @ current.rotation, p)
    return None
