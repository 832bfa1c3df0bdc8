"""A damped Newton pre-solve of the pose targets, so that SNOPT starts from a feasible point.

SNOPT from a guess that already satisfies the constraints finishes in about one major
iteration (0.3 ms on the Panda); from a guess a few centimetres off, it spends several
milliseconds trading the posture cost against the constraints. A few damped least-squares
steps on the pose-like constraints (position boxes aimed at their centre, orientations at
their target rotation), clamped to the joint bounds, cost about 60 us each and bring a
nearby posture (the posture library's nearest, or a warm start) onto the target. The
pre-solve never decides the answer: its point is the initial guess of the same program, and
every answer is still verified against every constraint.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from costeer.motion.constraints.base import Constraint
from costeer.motion.constraints.pose import (
    OrientationConstraint,
    PoseConstraint,
    PositionConstraint,
)

if TYPE_CHECKING:
    from costeer.motion.model import KinematicModel

__all__ = ["PoseTarget", "pose_targets", "refine"]

_DAMPING = 1e-4
_MAX_STEP_RAD = 0.5
_AIM = 0.25
"""Stop when every error is within this fraction of its tolerance (SNOPT gets tighter
bounds than the check, and lands inside them from a point well within)."""


@dataclass(frozen=True)
class PoseTarget:
    """One pose-like constraint as the pre-solve sees it: rows of a 6-D error."""

    link: str
    reference: str
    offset_m: np.ndarray
    R_link_frame: np.ndarray
    p_target: np.ndarray | None
    """Target position in ``reference`` (None: orientation only)."""
    p_tol_m: float
    R_target: np.ndarray | None
    """Target rotation in ``reference`` (None: position only)."""
    angle_tol_rad: float


def _position(c: PoseConstraint | PositionConstraint) -> tuple[np.ndarray, float] | None:
    if isinstance(c, PoseConstraint):
        return np.asarray(c.target.translation_m, float), c.position_tol_m
    lo, hi = np.asarray(c.lower_m, float), np.asarray(c.upper_m, float)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        return None  # a one-sided bound has no centre to aim at
    centre = c.target.transform_point((lo + hi) / 2.0)
    return np.asarray(centre, float), float(np.min(hi - lo)) / 2.0


def pose_targets(constraints: Sequence[Constraint]) -> list[PoseTarget]:
    """The pose-like constraints without a time window (others are left to SNOPT)."""
    out = []
    for c in constraints:
        if c.window_ is not None or not isinstance(
                c, PoseConstraint | PositionConstraint | OrientationConstraint):
            continue
        p = None if isinstance(c, OrientationConstraint) else _position(c)
        R = None if isinstance(c, PositionConstraint) else np.asarray(c.target.rotation, float)
        if p is None and R is None:
            continue
        out.append(PoseTarget(c.frame.link, c.reference,
                              np.asarray(c.frame.offset.translation_m, float),
                              np.asarray(c.frame.offset.rotation, float),
                              None if p is None else p[0], 0.0 if p is None else p[1], R,
                              getattr(c, "angle_tol_rad", 0.0)))
    return out


def _rotvec(R: np.ndarray) -> np.ndarray:
    """The rotation vector of ``R`` (axis times angle) [rad]."""
    c = float(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    angle = float(np.arccos(c))
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-6:
        return 0.5 * v
    if angle > np.pi - 1e-3:  # near a half turn the skew part vanishes: use the diagonal
        axis = np.sqrt(np.maximum((np.diag(R) - c) / (1.0 - c), 0.0))
        signs = np.sign(v)
        axis = axis * np.where(signs == 0, 1.0, signs)
        return angle * axis / max(float(np.linalg.norm(axis)), 1e-12)
    return v * (angle / (2.0 * np.sin(angle)))


def _rows(model: KinematicModel, t: PoseTarget) -> tuple[np.ndarray, np.ndarray, bool]:
    """(error, Jacobian rows wrt q, within the aim) of one target at the model's context."""
    from pydrake.multibody.tree import JacobianWrtVariable

    plant, ctx = model.plant, model.context
    F, A = model.frame(t.link), model.frame(t.reference)
    X = plant.CalcRelativeTransform(ctx, A, F)
    R_af = X.rotation().matrix() @ t.R_link_frame
    p_af = X.translation() + X.rotation().matrix() @ t.offset_m
    J = plant.CalcJacobianSpatialVelocity(ctx, JacobianWrtVariable.kQDot, F, t.offset_m, A, A)
    errors, rows, inside = [], [], True
    if t.R_target is not None:
        e = _rotvec(t.R_target @ R_af.T)
        errors.append(e)
        rows.append(J[:3])
        inside = inside and float(np.linalg.norm(e)) <= _AIM * t.angle_tol_rad
    if t.p_target is not None:
        e = t.p_target - p_af
        errors.append(e)
        rows.append(J[3:])
        inside = inside and float(np.max(np.abs(e))) <= _AIM * t.p_tol_m
    return np.concatenate(errors), np.vstack(rows), inside


def _step(J: np.ndarray, e: np.ndarray) -> np.ndarray:
    return J.T @ np.linalg.solve(J @ J.T + _DAMPING * np.eye(len(e)), e)


def refine(model: KinematicModel, targets: Sequence[PoseTarget], q: np.ndarray,
           bounds: tuple[np.ndarray, np.ndarray], iterations: int) -> tuple[np.ndarray, bool]:
    """Damped least-squares steps from ``q`` towards ``targets``: (configuration, converged).

    Only joints free within ``bounds`` move (held joints keep their values); each step is
    clamped to the bounds and to 0.5 rad per joint.
    """
    lo, hi = bounds
    q = np.clip(np.array(q, dtype=float), lo, hi)
    free = np.flatnonzero(hi > lo)
    if not targets or free.size == 0 or iterations <= 0:
        return q, False
    for _ in range(iterations):
        model.set_q(q)
        parts = [_rows(model, t) for t in targets]
        if all(inside for _e, _J, inside in parts):
            return q, True
        e = np.concatenate([p[0] for p in parts])
        J_all = np.vstack([p[1] for p in parts])
        moving = free
        dq = _step(J_all[:, moving], e)
        for _pass in range(2):  # joints at a bound that the step pushes out stop moving
            blocked = (((q[moving] <= lo[moving]) & (dq < 0))
                       | ((q[moving] >= hi[moving]) & (dq > 0)))
            if not blocked.any() or blocked.all():
                break
            moving = moving[~blocked]
            dq = _step(J_all[:, moving], e)
        biggest = float(np.max(np.abs(dq)))
        if biggest > _MAX_STEP_RAD:
            dq *= _MAX_STEP_RAD / biggest
        q[moving] = np.clip(q[moving] + dq, lo[moving], hi[moving])
    model.set_q(q)
    return q, all(inside for _e, _J, inside in (_rows(model, t) for t in targets))
