"""Transition checks: when the running SCT state is done.

Each check reads measured values only (the physics decides, not the set-point). The kinds
follow :class:`costeer.sct.model.TransitionSpec`; a force condition overrides the kind: the
state is left only once the tared force along the target axis reaches its value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry import Pose
from costeer.sct.model import TransitionSpec

__all__ = ["FINGER_STALL_S", "FINGER_TOLERANCE", "TransitionInputs", "check_transition"]

FINGER_TOLERANCE = 0.002
"""Finger positions within this of their targets count as done [m or rad]."""
FINGER_STALL_S = 0.3
"""Fingers that have not moved for this long are done (they hold an object) [s]."""


@dataclass(frozen=True, eq=False)
class TransitionInputs:
    """Measured values a transition check needs at one tick."""

    T_w_actuated: Pose
    """Measured pose of the actuated frame."""
    T_w_target: Pose
    """Target frame now (frozen at entry for 1-D motions)."""
    T_w_entry: Pose
    """Measured pose of the actuated frame at state entry."""
    fingers: np.ndarray
    finger_target: np.ndarray | None
    finger_still_s: float
    """How long the fingers have not moved [s]."""
    state_time_s: float
    force_n: float | None
    """Tared force along the force condition's axis [N]; None without a condition."""


def check_transition(spec: TransitionSpec, x: TransitionInputs) -> str | None:
    """The cause that ends the state (``"pose_reached"``, ``"force"`` ...), or None."""
    if spec.force is not None:
        return "force" if x.force_n is not None and x.force_n >= spec.force.value_n else None
    kind = spec.kind
    if kind in ("pose_reached", "position_reached"):
        d_m, d_rad = x.T_w_actuated.distance_to(x.T_w_target)
        if d_m > spec.tolerance_m:
            return None
        if kind == "pose_reached" and d_rad > spec.angle_tolerance_rad:
            return None
        return kind
    if kind == "displacement":
        a = x.T_w_target.axis(spec.axis or "z")
        moved = float((x.T_w_actuated.translation_m - x.T_w_entry.translation_m) @ a)
        return kind if moved >= float(spec.threshold or 0.0) else None
    if kind == "angle_reached":
        turned = x.T_w_entry.distance_to(x.T_w_actuated)[1]
        return kind if turned >= float(spec.threshold or 0.0) else None
    if kind == "fingers_done":
        if x.finger_target is not None and x.fingers.shape == x.finger_target.shape and \
                float(np.max(np.abs(x.fingers - x.finger_target))) <= FINGER_TOLERANCE:
            return kind
        if x.state_time_s >= FINGER_STALL_S and x.finger_still_s >= FINGER_STALL_S:
            return "fingers_stalled"
        return None
    raise ValueError(f"unknown transition kind {kind!r}")
