"""Check the motion into one SCT state: reach the target, then find a collision-free way there.

The target becomes a pose constraint solved by IK seeded with the previous answer (then from
home with restarts); the motion into it is a 5-knot trajectory from the previous
configuration, sampled for collisions at a fixed joint-space resolution. When that smooth
motion touches the scene, a collision-free goal configuration is looked for (IK with a
minimum-distance constraint, if the first one collides) and a joint-space path is planned
to it (:mod:`costeer.motion.rrt`): RRT-Connect (when it finds none, again with the hand's
retreat along its approach axis in its start tree, :mod:`costeer.motion.retreat`: out of a
cavity), shortcuts, and a knot trajectory through the path. Contact with the target's own
object is allowed where the state is meant to touch it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from costeer.motion.constraints import Constraint, MinimumDistanceConstraint, PoseConstraint
from costeer.motion.ik import IkResult, solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.program import SolverOptions
from costeer.motion.rrt import PathOptions, path_trajectory, plan_path, shortcut
from costeer.motion.trajectory import TrajectoryOptions, TrajectoryResult, solve_trajectory

__all__ = ["MotionVerdict", "check_motion", "start_collision"]

_LOCAL_FIRST = SolverOptions(restarts=24, local_restarts=6)
_MORE = SolverOptions(restarts=64, local_restarts=16, random_seed=1)
"""A target the first restarts miss (a fraction of a degree beyond, in the cases seen) gets
more restarts before its tolerance is relaxed."""
_CLEAR_GOAL = SolverOptions(restarts=12, local_restarts=8, local_spread_rad=0.3)
_SAMPLE_RAD = 0.02  # joint-space spacing of the collision samples along a motion [rad]
_GOAL_CLEARANCE_M = 0.005
_BLOCKED = "every target configuration found touches the scene"
_SLACK_M = 2e-5
_SLACK_RAD = 2e-4  # the verification slack of every solution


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
    relaxed: tuple[float, float] | None = None
    """(position [m], angle [rad]) the answer lies beyond the aimed tolerance, when the
    target was relaxed (by at most the ``relax`` given); None when it was met."""
    path_q: np.ndarray | None = None
    """The configurations a Cartesian path was followed with (``N x`` the model's positions,
    the start first; :func:`costeer.motion.cartesian.check_cartesian`), None for other
    motions: execution gives them to the Cartesian controller as its posture targets along
    the path, so that the arm moves through the postures that were checked."""

    def relaxation_text(self) -> str:
        """``relaxed by 0.4 mm, 0.6 deg`` or empty."""
        if self.relaxed is None:
            return ""
        return (f"relaxed by {self.relaxed[0] * 1e3:.1f} mm, "
                f"{math.degrees(self.relaxed[1]):.1f} deg")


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


def start_collision(model: KinematicModel, q: np.ndarray, allowance_m: float = 0.0,
                    start: str = "its start configuration (home, or the measured one)") -> str:
    """Why the robot cannot start at ``q``: it penetrates the scene in ``model`` deeper than
    ``allowance_m`` [m]; empty when it can. The reason names the pair (the robot's
    geometry and the object's, ``world:<instance>/<shape>``) and the depth. The one rule of
    ``plan --check``'s first state and of execution's start (:mod:`costeer.motion.online`,
    ``OnlinePlanner.check_start``)."""
    distance, pair = closest(model, [q])
    if distance >= -allowance_m:
        return ""
    return f"the robot starts in collision: {pair} ({distance * 100:.1f} cm) at {start}"


def riding_with(model: KinematicModel, link: str) -> frozenset[str]:
    """The bodies whose pose the pose of ``link`` fixes: ``link`` and every body after it in
    the kinematic tree (the fingers, what is welded to the hand)."""
    from pydrake.multibody.tree import JointIndex

    plant = model.plant
    children: dict[str, list[str]] = {}
    for j in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(j))
        children.setdefault(joint.parent_body().name(), []).append(joint.child_body().name())
    out, todo = set(), [link]
    while todo:
        body = todo.pop()
        if body not in out:
            out.add(body)
            todo.extend(children.get(body, []))
    return frozenset(out)


def hand_bodies(model: KinematicModel, link: str) -> frozenset[str]:
    """The hand a path moving ``link`` places: :func:`riding_with` the first body at or
    above ``link`` (through welds) that has collision geometry (the Panda's ``panda_hand``
    itself; the Jaco's end-effector frame is a body without geometry welded after
    ``link_6``, which carries the hand's)."""
    from pydrake.multibody.tree import JointIndex

    plant = model.plant
    welded_to: dict[str, str] = {}
    for j in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(j))
        if joint.num_velocities() == 0 and joint.parent_body() != plant.world_body():
            welded_to[joint.child_body().name()] = joint.parent_body().name()
    body = link
    while not plant.GetCollisionGeometriesForBody(plant.GetBodyByName(body)) and \
            body in welded_to:
        body = welded_to[body]
    return riding_with(model, body)


def closest_riding(model: KinematicModel, qs: Iterable[np.ndarray], bodies: frozenset[str],
                   within_m: float = 0.01, held: bool = True) -> tuple[float, str]:
    """(smallest distance [m] within ``within_m``, the pair) between the scene and the
    geometry on ``bodies`` (and objects held by them, unless ``held`` is False) over
    configurations ``qs``."""
    best, pair = math.inf, ""
    for q in qs:
        for d, a, b in model.distances(model.clip(q), within_m):
            owners = {n.split(":", 1)[0] for n in (a, b)}
            if not held and (":held/" in a or ":held/" in b):
                continue
            if d < best and "world" in owners and owners & bodies:
                best, pair = d, f"{a.split('::')[-1]} / {b.split('::')[-1]}"
    return best, pair


def closest_self(model: KinematicModel, qs: Iterable[np.ndarray], within_m: float = 0.05
                 ) -> tuple[float, str]:
    """(smallest distance [m] within ``within_m``, the pair's names) between two of the
    robot's own links over configurations ``qs`` (not the scene's, not a held object's)."""
    best, pair = math.inf, ""
    for q in qs:
        for d, a, b in model.distances(model.clip(q), within_m):
            if d < best and all(":" in n and not n.startswith("world:") and ":held/" not in n
                                for n in (a, b)):
                best, pair = d, f"{a.split('::')[-1]} / {b.split('::')[-1]}"
    return best, pair


def _ik(model: KinematicModel, q_prev: np.ndarray, c: PoseConstraint,
        extra: Sequence[Constraint] = (), prefer_q: np.ndarray | None = None) -> IkResult:
    """IK of ``c``: seeded with ``prefer_q`` (a posture the state's next motion is followed
    from), then with ``q_prev``, the home posture and restarts."""
    if prefer_q is not None:
        ik = solve_ik(model, [c, *extra], nominal_q=prefer_q, seed_q=prefer_q,
                      options=SolverOptions(restarts=0))
        if ik.ok:
            return ik
    ik = solve_ik(model, [c, *extra], nominal_q=q_prev, seed_q=q_prev,
                  options=SolverOptions(restarts=0))
    if not ik.ok:  # the home posture is a natural second seed, then restarts around it
        ik = solve_ik(model, [c, *extra], nominal_q=model.nominal_q, seed_q=model.nominal_q,
                      options=_LOCAL_FIRST)
    if not ik.ok:  # then the posture library's nearest and more restarts
        ik = solve_ik(model, [c, *extra], nominal_q=q_prev, options=_MORE)
    return ik


def _reach(model: KinematicModel, q_prev: np.ndarray, c: PoseConstraint,
           extra: Sequence[Constraint], relax: tuple[float, float],
           prefer_q: np.ndarray | None = None
           ) -> tuple[IkResult, PoseConstraint, tuple[float, float] | None]:
    """IK of ``c``, else of ``c`` relaxed by at most ``relax``: (answer, constraint, excess)."""
    ik = _ik(model, q_prev, c, extra, prefer_q)
    if ik.ok or not any(r > 0 for r in relax):
        return ik, c, None
    wide = c.relaxed(*relax)
    relaxed = solve_ik(model, [wide, *extra], nominal_q=q_prev, seed_q=ik.q, options=_MORE)
    if not relaxed.ok:
        return ik, c, None
    v = c.violations(model, np.array(relaxed.q))
    return relaxed, wide, (v.get("position_m", 0.0), v.get("angle_rad", 0.0))


def miss_text(model: KinematicModel, c: PoseConstraint, ik: IkResult) -> str:
    """Why ``c`` is out of reach: the closest configuration found and how far it misses."""
    v = c.violations(model, np.array(ik.q))
    d_m, d_rad = c.errors(model, np.array(ik.q))
    q = ", ".join(f"{x:.2f}" for x, a in zip(ik.q, model.active, strict=True) if a)
    return (f"target out of reach: the closest configuration found (q = [{q}], after "
            f"{ik.attempts} attempts) puts {c.frame.link} {d_m * 100:.1f} cm and "
            f"{math.degrees(d_rad):.1f} deg from the target, "
            f"{v.get('position_m', 0) * 100:.1f} cm and "
            f"{math.degrees(v.get('angle_rad', 0)):.1f} deg beyond the tolerance")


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
            extra: Sequence[Constraint] = (), wide: PoseConstraint | None = None,
            retreat: bool = False) -> tuple[TrajectoryResult | None, str]:
    """A joint-space path around the scene to a clear goal: (trajectory, why not).

    ``wide``: the target relaxed within the state's own tolerance, tried for a clear goal
    when ``c`` has none (a carried mug's handle a few millimetres into an open door).
    ``retreat``: RRT-Connect with the hand's retreat along its approach axis in its start
    tree (:mod:`costeer.motion.retreat`) instead of without."""
    if model.in_collision(q_prev, clearance_m):
        return None, "the motion starts in collision"
    goal = _clear_goal(model, q_goal, c, clearance_m, extra)
    if goal is None and wide is not None:
        goal = _clear_goal(model, q_goal, wide, clearance_m, extra)
    if goal is None:
        return None, _BLOCKED
    options = PathOptions(clearance_m=clearance_m, random_seed=seed,
                          min_duration_s=float(trajectory.times_s[-1]))
    if retreat:  # out of a cavity first: the hand backs out along its approach axis
        from costeer.motion.retreat import retreat_branches  # (it builds on cartesian.py)

        branches = retreat_branches(model, q_prev, goal, options)
        path = plan_path(model, q_prev, goal, options, branches) if branches else None
    else:
        path = plan_path(model, q_prev, goal, options)
    if path is None:
        return None, f"no collision-free path within {options.max_samples} samples"
    path = shortcut(model, path, options)
    final = c.violations(model, goal)
    result = path_trajectory(model, path, options, {"target": final})
    return result, "" if result is not None else "no smooth knot trajectory along the path"


def check_motion(model: KinematicModel, q_prev: np.ndarray, c: PoseConstraint, *,
                 options: TrajectoryOptions, collisions: bool, min_distance_m: float = 0.0,
                 seed: int = 0, goal_constraints: Sequence[Constraint] = (),
                 relax: tuple[float, float] = (0.0, 0.0),
                 prefer_q: np.ndarray | None = None, retreat: bool = False) -> MotionVerdict:
    """Reach ``c`` from ``q_prev`` (contact filters already applied by the caller).

    ``goal_constraints`` hold at the goal configuration only (a margin from the joint
    limits, so that the motions after this one have room). ``relax``: by how much
    (position [m], angle [rad]) ``c`` may widen when it is out of reach (reported in
    :attr:`MotionVerdict.relaxed`). ``prefer_q``: the goal's first seed (the posture the
    next state's line is followed from, :func:`costeer.motion.shortfall.goal_posture`).
    ``retreat``: the way around the scene, when the smooth motion touches it, is searched
    with the hand's retreat out of where it is first (:func:`_detour`).
    """
    ik, c_goal, relaxed = _reach(model, q_prev, c, goal_constraints, relax, prefer_q)
    residual = max(ik.violations["target"].values())
    if not ik.ok:
        return MotionVerdict(False, miss_text(model, c, ik), residual, None, None, "-",
                             np.array(ik.q))
    wide = c.relaxed(*relax) if any(r > 0 for r in relax) else None
    verdict = _move(model, q_prev, ik, c_goal, options, collisions, min_distance_m, seed,
                    goal_constraints, residual, wide, retreat)
    if verdict.ok and verdict.q is not None:  # report any answer beyond the aimed tolerance
        v = c.violations(model, np.array(verdict.q))
        beyond = (v.get("position_m", 0.0), v.get("angle_rad", 0.0))
        if beyond[0] > _SLACK_M or beyond[1] > _SLACK_RAD:
            relaxed = beyond
    return replace(verdict, relaxed=relaxed) if relaxed is not None else verdict


def _move(model: KinematicModel, q_prev: np.ndarray, ik: IkResult, c: PoseConstraint,
          options: TrajectoryOptions, collisions: bool, min_distance_m: float, seed: int,
          goal_constraints: Sequence[Constraint], residual: float,
          wide: PoseConstraint | None = None, retreat: bool = False) -> MotionVerdict:
    """The motion from ``q_prev`` into the goal ``ik.q``: smooth, else around the scene."""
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
                              goal_constraints, wide, retreat)
        if detour is None:
            blocked = why == _BLOCKED
            if blocked:  # name what the target itself touches, not only the way there
                at_goal, goal_pair = closest(model, [traj.q_final])
                there = (f"{goal_pair}, {at_goal * 100:.1f} cm" if goal_pair
                         else "nothing within 5 cm")
                reason = (f"the target is taken: {why} (at the target: {there}; closest on "
                          f"the way: {pair}, {distance * 100:.1f} cm)")
            else:
                reason = f"collision on the way: {pair} ({distance * 100:.1f} cm); {why}"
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
