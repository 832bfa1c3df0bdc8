"""Check the motion into one SCT state: reach the target, then find a collision-free way there.

The target becomes a pose constraint solved by IK seeded with the previous answer (then from
home with restarts); the motion into it is a 5-knot trajectory from the previous
configuration, sampled for collisions at a fixed joint-space resolution. When that smooth
motion touches the scene, a collision-free goal configuration is looked for (IK with a
minimum-distance constraint, if the first one collides) and a joint-space path is planned
to it (:mod:`costeer.motion.rrt`): RRT-Connect, shortcuts, and a knot trajectory through the
path. Contact with the target's own object is allowed where the state is meant to touch it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from costeer.motion.constraints import Constraint, MinimumDistanceConstraint, PoseConstraint
from costeer.motion.ik import IkResult, solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.program import SolverOptions
from costeer.motion.rrt import PathOptions, path_trajectory, plan_path, shortcut
from costeer.motion.trajectory import TrajectoryOptions, TrajectoryResult, solve_trajectory

__all__ = ["MotionVerdict", "check_motion"]

_LOCAL_FIRST = SolverOptions(restarts=24, local_restarts=6)
_CLEAR_GOAL = SolverOptions(restarts=12, local_restarts=8, local_spread_rad=0.3)
_SAMPLE_RAD = 0.02  # joint-space spacing of the collision samples along a motion [rad]
_GOAL_CLEARANCE_M = 0.005
_BLOCKED = "every target configuration found touches the scene"


@dataclass(frozen=True, eq=False)
class MotionVerdict:
    """What :func:`check_motion` found for one state."""

    ok: bool
    reason: str
    """``ok`` or why not."""
    residual: float
    """Largest violation of the target at the final configuration [m or rad]."""
    trajectory: TrajectoryResult | None
    min_distance_m: float | None
    """Closest approach to the scene along the motion (None: not checked or nothing near)."""
    method: str
    """How the motion was found: ``trajectory`` (the 5-knot optimum), ``path`` (RRT-Connect
    around an obstacle), or ``-`` (none)."""
    q: np.ndarray | None = None
    blocked: bool = False
    """The target itself is taken: every configuration found there touches the scene."""


def samples_along(trajectory: TrajectoryResult, minimum: int = 20) -> np.ndarray:
    """Configurations along the spline at most ~``_SAMPLE_RAD`` apart (at least ``minimum``)."""
    knots = trajectory.knots_q
    travel = float(np.abs(np.diff(knots, axis=0)).max(axis=1).sum()) if len(knots) > 1 else 0.0
    return trajectory.sample(max(minimum, math.ceil(2.0 * travel / _SAMPLE_RAD) + 1))[1]


def closest(model: KinematicModel, qs: Iterable[np.ndarray]) -> tuple[float, str]:
    """(smallest distance [m] within 5 cm, the pair's names) over configurations ``qs``."""
    best, pair = math.inf, ""
    for q in qs:
        d, a, b = model.min_distance(model.clip(q), 0.05)
        if a and d < best:
            best, pair = d, f"{a.split('::')[-1]} / {b.split('::')[-1]}"
    return best, pair


def _ik(model: KinematicModel, q_prev: np.ndarray, c: PoseConstraint,
        extra: Sequence[Constraint] = ()) -> IkResult:
    ik = solve_ik(model, [c, *extra], nominal_q=q_prev, seed_q=q_prev,
                  options=SolverOptions(restarts=0))
    if not ik.ok:  # the home posture is a natural second seed, then restarts around it
        ik = solve_ik(model, [c, *extra], nominal_q=model.nominal_q, seed_q=model.nominal_q,
                      options=_LOCAL_FIRST)
    return ik


def _smooth(model: KinematicModel, q_prev: np.ndarray, q_goal: np.ndarray, c: PoseConstraint,
            options: TrajectoryOptions, extra: Sequence[Constraint] = ()) -> TrajectoryResult:
    alphas = np.linspace(0.0, 1.0, options.knots)[:, None]
    seed = (1 - alphas) * q_prev + alphas * q_goal
    at_end = [k.with_window((1.0, 1.0)) for k in (c, *extra)]
    return solve_trajectory(model, at_end, q_prev, options=options, nominal_q=q_prev,
                            seed_knots=seed)


def _clear_goal(model: KinematicModel, q_goal: np.ndarray, c: PoseConstraint,
                clearance_m: float, extra: Sequence[Constraint] = ()) -> np.ndarray | None:
    """``q_goal`` if it is clear of the scene, else a clear IK answer near it (or None)."""
    if not model.in_collision(q_goal, clearance_m):
        return q_goal
    avoid = MinimumDistanceConstraint(min_m=clearance_m + _GOAL_CLEARANCE_M)
    ik = solve_ik(model, [c, avoid, *extra], nominal_q=q_goal, seed_q=q_goal,
                  options=_CLEAR_GOAL)
    return np.array(ik.q) if ik.ok else None


def _detour(model: KinematicModel, q_prev: np.ndarray, q_goal: np.ndarray, c: PoseConstraint,
            trajectory: TrajectoryResult, clearance_m: float, seed: int,
            extra: Sequence[Constraint] = ()) -> tuple[TrajectoryResult | None, str]:
    """A joint-space path around the scene to a clear goal: (trajectory, why not)."""
    if model.in_collision(q_prev, clearance_m):
        return None, "the motion starts in collision"
    goal = _clear_goal(model, q_goal, c, clearance_m, extra)
    if goal is None:
        return None, _BLOCKED
    options = PathOptions(clearance_m=clearance_m, random_seed=seed,
                          min_duration_s=float(trajectory.times_s[-1]))
    path = plan_path(model, q_prev, goal, options)
    if path is None:
        return None, f"no collision-free path within {options.max_samples} samples"
    path = shortcut(model, path, options)
    final = c.violations(model, goal)
    result = path_trajectory(model, path, options, {"target": final})
    return result, "" if result is not None else "no smooth knot trajectory along the path"


def check_motion(model: KinematicModel, q_prev: np.ndarray, c: PoseConstraint, *,
                 options: TrajectoryOptions, collisions: bool, min_distance_m: float = 0.0,
                 seed: int = 0, goal_constraints: Sequence[Constraint] = ()) -> MotionVerdict:
    """Reach ``c`` from ``q_prev`` (contact filters already applied by the caller).

    ``goal_constraints`` hold at the goal configuration only (a margin from the joint
    limits, so that the motions after this one have room).
    """
    ik = _ik(model, q_prev, c, goal_constraints)
    residual = max(ik.violations["target"].values())
    if not ik.ok:
        v = ik.violations["target"]
        return MotionVerdict(False, f"target out of reach: closest "
                             f"{v.get('position_m', 0) * 100:.1f} cm, "
                             f"{math.degrees(v.get('angle_rad', 0)):.1f} deg beyond tolerance",
                             residual, None, None, "-", np.array(ik.q))
    traj = _smooth(model, q_prev, np.array(ik.q), c, options, goal_constraints)
    if not traj.ok:
        return MotionVerdict(False, f"no smooth motion to the target ({traj.status})", residual,
                             traj, None, "-", traj.q_final)
    if not collisions:
        return MotionVerdict(True, "ok", residual, traj, None, "trajectory", traj.q_final)
    distance, pair = closest(model, samples_along(traj))
    method = "trajectory"
    if distance < min_distance_m:
        detour, why = _detour(model, q_prev, traj.q_final, c, traj, min_distance_m, seed,
                              goal_constraints)
        if detour is None:
            blocked = why == _BLOCKED
            reason = (f"the target is taken: {why} (closest on the way: {pair}, "
                      f"{distance * 100:.1f} cm)" if blocked else
                      f"collision on the way: {pair} ({distance * 100:.1f} cm); {why}")
            return MotionVerdict(False, reason, residual, traj, distance, "-", traj.q_final,
                                 blocked=blocked)
        traj, method = detour, "path"
        distance, pair = closest(model, samples_along(traj))
        residual = max(traj.violations["target"].values())
        if distance < min_distance_m:  # the sampled check is the judge, not the planner's
            return MotionVerdict(False, f"collision on the way: {pair} "
                                 f"({distance * 100:.1f} cm) on the planned path", residual,
                                 traj, distance, method, traj.q_final)
    return MotionVerdict(True, "ok", residual, traj, None if math.isinf(distance) else distance,
                         method, traj.q_final)
