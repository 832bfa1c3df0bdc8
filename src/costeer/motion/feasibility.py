"""Check a whole SCT before executing it, and backtrack when it is not feasible.

The CATs paper names this as future work (section V): "simulations with feasibility checks and
backtracking mechanisms as in the Action Templates approach". :func:`check_sct` walks the
states in order with one configuration per robot: each target becomes a pose constraint
solved by IK seeded with the previous answer, the motion into it is a 5-knot trajectory, and
the spline is sampled for collisions with the static scene (contact with the target's own
object is allowed where the state is meant to touch it). :func:`check_and_repair` replans
without a failing grounded CAT, so the planner picks another grounding (another instance of
the class, another object-robot set), until a plan checks out or none is left.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.constraints import MinimumDistanceConstraint, PoseConstraint
from costeer.motion.frames import LinkFrame
from costeer.motion.ik import solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.program import SolverOptions
from costeer.motion.scene import obstacles_from_world
from costeer.motion.targets import state_target
from costeer.motion.trajectory import TrajectoryOptions, TrajectoryResult, solve_trajectory

__all__ = ["FeasibilityReport", "RepairAttempt", "RepairReport", "StateCheck", "check_and_repair",
           "check_sct", "robot_models"]

_CONTACT_OPERATIONS = {"reach_position", "local_axis_motion", "rotate_about"}
_OPTIONS = TrajectoryOptions(knots=5)
_LOCAL_FIRST = SolverOptions(restarts=24, local_restarts=6)
_HELD_ANGLE_RAD = 0.05
_AVOID_KNOTS = 9


@dataclass(frozen=True)
class StateCheck:
    """The verdict on one SCT state."""

    index: int
    operation: str
    robot: str
    ok: bool
    solve_time_s: float
    residual: float
    """Largest violation of the state's target at the answer [m or rad]; 0 when it holds."""
    reason: str
    """``ok``, ``not a motion`` or why the state fails."""
    min_distance_m: float | None = None
    """Closest approach to the scene along the motion into the state (None: not checked)."""
    q: tuple[float, ...] | None = None
    """The configuration at the end of the state."""


@dataclass(frozen=True, eq=False)
class FeasibilityReport:
    """Per-state verdicts of an SCT, in order; checking stops at the first failure."""

    ok: bool
    states: tuple[StateCheck, ...]
    trajectories: Mapping[int, TrajectoryResult] = field(default_factory=dict)
    """The checked motion into each motion state, by state index (for the Automaton)."""
    time_s: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "trajectories", MappingProxyType(dict(self.trajectories)))

    @property
    def failure(self) -> StateCheck | None:
        return next((s for s in self.states if not s.ok), None)

    def to_dict(self) -> dict[str, Any]:
        return {"ok": self.ok, "time_s": self.time_s,
                "states": [{"index": s.index, "operation": s.operation, "robot": s.robot,
                            "ok": s.ok, "solve_time_ms": 1e3 * s.solve_time_s,
                            "residual": s.residual, "reason": s.reason,
                            "min_distance_m": s.min_distance_m} for s in self.states]}


@dataclass(frozen=True)
class RepairAttempt:
    """One plan tried by :func:`check_and_repair`."""

    plan: tuple[str, ...]
    """The grounded CATs, empty when the planner found none."""
    excluded: tuple[str, ...]
    """Grounded CATs the planner was told to avoid."""
    report: FeasibilityReport | None
    reason: str


@dataclass(frozen=True, eq=False)
class RepairReport:
    """The outcome of checking and repairing: the last attempt is the answer."""

    ok: bool
    attempts: tuple[RepairAttempt, ...]
    task: Any = None
    """The feasible ``costeer.pipeline.PlannedTask`` when ok."""

    def to_dict(self) -> dict[str, Any]:
        return {"ok": self.ok, "attempts": [
            {"plan": list(a.plan), "excluded": list(a.excluded), "reason": a.reason,
             "check": a.report.to_dict() if a.report else None} for a in self.attempts]}


def robot_models(world: Any, collisions: bool = True) -> dict[str, KinematicModel]:
    """A Drake model per robot instance, placed at its pose, with the scene's obstacles."""
    obstacles = obstacles_from_world(world) if collisions else []
    return {r.name: KinematicModel.for_robot(r.robot, T_world_robot=r.pose or Pose.identity(),
                                             obstacles=obstacles)
            for r in world.robots}


def _closest(model: KinematicModel, qs: Iterable[np.ndarray]) -> tuple[float, str]:
    best, pair = math.inf, ""
    for q in qs:
        d, a, b = model.min_distance(q, 0.05)
        if a and d < best:
            best, pair = d, f"{a.split('::')[-1]} / {b.split('::')[-1]}"
    return best, pair


def _fail(state: Any, t0: float, residual: float, reason: str, distance: float | None = None,
          q: Any = None) -> StateCheck:
    return StateCheck(state.index, state.operation, state.robot, False, time.perf_counter() - t0,
                      residual, reason, distance, None if q is None else tuple(q))


def _reach(model: KinematicModel, q_prev: np.ndarray, c: PoseConstraint, extra: list[Any],
           options: TrajectoryOptions) -> tuple[Any, TrajectoryResult | None]:
    """IK seeded by the previous answer, then the smooth motion into it."""
    ik = solve_ik(model, [c, *extra], nominal_q=q_prev, seed_q=q_prev,
                  options=SolverOptions(restarts=0))
    if not ik.ok:  # the home posture is a natural second seed, then restarts around it
        ik = solve_ik(model, [c, *extra], nominal_q=model.nominal_q, seed_q=model.nominal_q,
                      options=_LOCAL_FIRST)
    if not ik.ok:
        return ik, None
    final = replace(c, window=(1.0, 1.0))
    alphas = np.linspace(0.0, 1.0, options.knots)[:, None]
    seed = (1 - alphas) * q_prev + alphas * ik.q
    return ik, solve_trajectory(model, [final, *extra], q_prev, options=options,
                                nominal_q=q_prev, seed_knots=seed)


def _check_motion(model: KinematicModel, state: Any, q_prev: np.ndarray, target: Pose,
                  frame: LinkFrame, options: TrajectoryOptions, samples: int,
                  min_distance_m: float, collisions: bool) -> tuple[StateCheck, Any]:
    t0 = time.perf_counter()
    tol = state.transition
    angle = tol.angle_tolerance_rad if tol.kind == "pose_reached" else _HELD_ANGLE_RAD
    c = PoseConstraint(frame, target, position_tol_m=tol.tolerance_m / math.sqrt(3),
                       angle_tol_rad=angle, name="target")
    anchor = state.target.frame.anchor if state.target.frame else None
    touching = state.operation in _CONTACT_OPERATIONS or state.transition.force is not None
    allowed = [anchor] if touching and anchor else []
    with model.allow_contact(allowed):
        ik, traj = _reach(model, q_prev, c, [], options)
        residual = max(ik.violations["target"].values())
        if traj is None:
            v = ik.violations["target"]
            return _fail(state, t0, residual,
                         f"target out of reach: closest {v.get('position_m', 0) * 100:.1f} cm, "
                         f"{math.degrees(v.get('angle_rad', 0)):.1f} deg beyond tolerance",
                         q=ik.q), None
        if not traj.ok:
            return _fail(state, t0, residual, f"no smooth motion to the target ({traj.status})"
                         ), traj
        if not collisions:
            return StateCheck(state.index, state.operation, state.robot, True,
                              time.perf_counter() - t0, residual, "ok", None,
                              tuple(traj.q_final)), traj
        distance, pair = _closest(model, traj.sample(samples)[1])
        if distance < min_distance_m:  # plan again, keeping clear of the scene
            avoid = MinimumDistanceConstraint(min_m=min_distance_m + 0.01)
            _ik, traj2 = _reach(model, q_prev, c, [avoid], replace(options, knots=_AVOID_KNOTS))
            if traj2 is not None and traj2.ok:
                d2, pair2 = _closest(model, traj2.sample(samples)[1])
                if d2 >= min_distance_m:
                    traj, distance, pair = traj2, d2, pair2
        if distance < min_distance_m:
            return _fail(state, t0, residual,
                         f"collision on the way: {pair} ({distance * 100:.1f} cm)", distance,
                         traj.q_final), traj
    distance_m = None if math.isinf(distance) else distance
    return StateCheck(state.index, state.operation, state.robot, True, time.perf_counter() - t0,
                      residual, "ok", distance_m, tuple(traj.q_final)), traj


def check_sct(sct: Any, world: Any, *, models: Mapping[str, KinematicModel] | None = None,
              q_start: Mapping[str, Any] | None = None, collisions: bool = True,
              min_distance_m: float = 0.0, samples: int = 20,
              options: TrajectoryOptions = _OPTIONS) -> FeasibilityReport:
    """Check every state of ``sct`` in sequence (each IK seeded by the previous answer)."""
    t0 = time.perf_counter()
    models = dict(models) if models is not None else robot_models(world, collisions)
    q = {r: np.array(m.nominal_q) for r, m in models.items()}
    for r, value in (q_start or {}).items():
        q[r] = models[r].clip(value)
    checks: list[StateCheck] = []
    trajectories: dict[int, TrajectoryResult] = {}
    for state in sct.states:
        model = models.get(state.robot)
        if model is None:
            checks.append(StateCheck(state.index, state.operation, state.robot, False, 0.0, 0.0,
                                     f"no robot model for {state.robot!r}"))
            break
        target = state_target(state, model, q[state.robot])
        if target is None:
            checks.append(StateCheck(state.index, state.operation, state.robot, True, 0.0, 0.0,
                                     "not a motion"))
            continue
        frame, pose = target
        check, traj = _check_motion(model, state, q[state.robot], pose, frame, options,
                                    samples, min_distance_m, collisions)
        checks.append(check)
        if traj is not None and check.ok:
            trajectories[state.index] = traj
            q[state.robot] = np.array(traj.q_final)
        if not check.ok:
            break
    ok = len(checks) == len(sct.states) and all(c.ok for c in checks)
    return FeasibilityReport(ok, tuple(checks), trajectories, time.perf_counter() - t0)


def check_and_repair(world: Any, library: Any, goal: Any = None, *, max_attempts: int = 4,
                     timeout_s: float = 30.0, state: Any = None, **check: Any) -> RepairReport:
    """Plan, check, and replan without each failing grounded CAT until a plan checks out."""
    from costeer.pipeline import plan_task

    models = check.pop("models", None) or robot_models(world, check.get("collisions", True))
    excluded: list[Any] = []
    attempts: list[RepairAttempt] = []
    while len(attempts) < max_attempts:
        task = plan_task(world, library, goal, state=state, timeout_s=timeout_s,
                         exclude=excluded)
        names = tuple(str(e) for e in excluded)
        if not task.found or task.sct is None:
            attempts.append(RepairAttempt((), names, None,
                                          f"no plan avoiding {', '.join(names) or 'nothing'}: "
                                          f"{task.result.reason}"))
            return RepairReport(False, tuple(attempts))
        report = check_sct(task.sct, world, models=models, **check)
        plan = tuple(str(s) for s in task.result.steps)
        if report.ok:
            attempts.append(RepairAttempt(plan, names, report, "feasible"))
            return RepairReport(True, tuple(attempts), task)
        failure = report.failure
        assert failure is not None
        bad = task.sct.plan[task.sct.states[failure.index].action_index]
        attempts.append(RepairAttempt(plan, names, report,
                                      f"state {failure.index} ({failure.operation}) of {bad}: "
                                      f"{failure.reason}"))
        excluded.append(bad)
    return RepairReport(False, tuple(attempts))
