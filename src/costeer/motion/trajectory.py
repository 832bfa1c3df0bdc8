"""Trajectory optimization over knot points joined by a cubic spline (DRC paper, section 4.1).

``argmin sum_j (q_nom - q_j)^T W (q_nom - q_j) + v_j^T Wv v_j + a_j^T Wa a_j`` over knots
``q_1..q_k`` at uniform times, where the knot velocities ``v`` and accelerations ``a`` are
those of the clamped cubic spline through the knots (linear in them, :mod:`.spline`), so the
whole cost is one quadratic form. Each constraint holds at the knots inside its time
``window`` (fractions of the duration; None: every knot). The first knot is the start
configuration. The knots are seeded by interpolating from the start to a single-shot IK
solution of the final-time constraints (a warm start); restarts re-seed that goal.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from costeer.motion.constraints.base import Constraint, in_window
from costeer.motion.ik import solve_ik
from costeer.motion.program import (
    SolverOptions,
    Violations,
    check,
    freeze_violations,
    labels,
    readonly,
    run_snopt,
    total,
)
from costeer.motion.spline import knot_derivative_maps, spline

if TYPE_CHECKING:
    import numpy.typing as npt
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["TrajectoryOptions", "TrajectoryProblem", "TrajectoryResult", "build_trajectory",
           "solve_trajectory"]

_COST_SCALE = 1e-3


@dataclass(frozen=True)
class TrajectoryOptions:
    """Shape and costs of a trajectory problem."""

    knots: int = 5
    duration_s: float = 2.0
    nominal_weight: float = 1.0
    """Weight of the distance of every knot to the nominal posture."""
    velocity_weight: float = 1.0
    """Weight of the squared knot velocities [per (rad/s)^2]."""
    acceleration_weight: float = 0.05
    """Weight of the squared knot accelerations [per (rad/s^2)^2]."""
    fix_start: bool = True
    """Hold the first knot at the start configuration (False: the end-pose planner's case)."""
    constant_joints: tuple[str, ...] = ()
    """Joints that keep one value over the whole trajectory (e.g. a base placement)."""
    solver: SolverOptions = field(default_factory=SolverOptions)


@dataclass(frozen=True, eq=False)
class TrajectoryProblem:
    """A built trajectory program: Drake program, knot variables (``knots x nq``), settings."""

    prog: MathematicalProgram
    q: np.ndarray
    constraints: tuple[Constraint, ...]
    times_s: np.ndarray
    q_start: np.ndarray
    options: TrajectoryOptions


@dataclass(frozen=True, eq=False)
class TrajectoryResult:
    """A verified knot trajectory and the spline through it."""

    ok: bool
    times_s: np.ndarray
    knots_q: np.ndarray
    """``knots x nq`` (read-only); when not ok, the least-violating trajectory found."""
    violations: Violations
    """Per constraint label: the worst violation over the knots in its window."""
    attempts: int
    solve_time_s: float
    status: str

    @property
    def q_final(self) -> np.ndarray:
        return self.knots_q[-1]

    def configurations(self, window: tuple[float, float] | None = None) -> list[np.ndarray]:
        """The knots inside a time window (fractions of the duration)."""
        s = self.times_s / self.times_s[-1]
        return [q for q, sj in zip(self.knots_q, s, strict=True) if in_window(window, sj)]

    def positions(self, t_s: npt.ArrayLike) -> np.ndarray:
        """Spline positions at times ``t_s`` [s] (scalar or array)."""
        return spline(self.times_s, self.knots_q)(np.clip(t_s, 0.0, self.times_s[-1]))

    def velocities(self, t_s: npt.ArrayLike) -> np.ndarray:
        return spline(self.times_s, self.knots_q)(np.clip(t_s, 0.0, self.times_s[-1]), 1)

    def sample(self, count: int) -> tuple[np.ndarray, np.ndarray]:
        """``count`` evenly spaced (times [s], configurations) along the spline."""
        t = np.linspace(0.0, float(self.times_s[-1]), count)
        return t, self.positions(t)


def _smoothness_cost(model: KinematicModel, prog: MathematicalProgram, q: np.ndarray,
                     options: TrajectoryOptions, nominal: np.ndarray, weights: np.ndarray
                     ) -> None:
    k, nq = options.knots, model.nq
    Mv, Ma = knot_derivative_maps(k, float(options.duration_s))
    H = np.zeros((k * nq, k * nq))
    b = np.zeros(k * nq)
    smooth = options.velocity_weight * Mv.T @ Mv + options.acceleration_weight * Ma.T @ Ma
    for i in np.flatnonzero(model.active):
        Hi = options.nominal_weight * weights[i] * np.eye(k) + smooth
        idx = np.arange(k) * nq + i
        H[np.ix_(idx, idx)] = Hi
        b[idx] = -2.0 * options.nominal_weight * weights[i] * nominal[i]
    prog.AddQuadraticCost(2.0 * _COST_SCALE * H, _COST_SCALE * b, q.reshape(-1))


def build_trajectory(model: KinematicModel, constraints: Sequence[Constraint],
                     q_start: npt.ArrayLike, options: TrajectoryOptions = TrajectoryOptions(),
                     nominal_q: npt.ArrayLike | None = None,
                     weights: Sequence[float] | None = None) -> TrajectoryProblem:
    """The knot-point program from ``q_start`` (fixed first knot) under ``constraints``."""
    from pydrake.solvers import MathematicalProgram

    if options.knots < 2:
        from costeer.errors import MotionError

        raise MotionError(f"a trajectory needs at least 2 knots, got {options.knots}")
    start = model.clip(q_start)
    nominal = start if nominal_q is None else model.clip(nominal_q)
    w = np.ones(model.nq) if weights is None else np.asarray(weights, float)
    prog = MathematicalProgram()
    q = prog.NewContinuousVariables(options.knots, model.nq, "q")
    times = np.linspace(0.0, options.duration_s, options.knots)
    first = 0
    if options.fix_start:
        prog.AddBoundingBoxConstraint(start, start, q[0])
        first = 1
    for j in range(first, options.knots):
        prog.AddBoundingBoxConstraint(model.lower, model.upper, q[j])
        for i in map(model.index, options.constant_joints):
            if j > 0:
                prog.AddLinearEqualityConstraint(np.array([[1.0, -1.0]]), [0.0],
                                                 [q[j, i], q[0, i]])
        s = times[j] / times[-1]
        for c in constraints:
            if in_window(c.window_, s):
                c.bind(model, prog, q[j])
    _smoothness_cost(model, prog, q, options, nominal, w)
    return TrajectoryProblem(prog, q, tuple(constraints), readonly(times), readonly(start),
                             options)


def _clip_knots(model: KinematicModel, x: np.ndarray) -> np.ndarray:
    return np.array([model.clip(q) for q in x])


def _final_constraints(constraints: Sequence[Constraint]) -> list[Constraint]:
    return [c for c in constraints if in_window(c.window_, 1.0)]


def _verify(model: KinematicModel, problem: TrajectoryProblem, knots: np.ndarray, names: list[str]
            ) -> tuple[bool, dict[str, dict[str, float]]]:
    worst: dict[str, dict[str, float]] = {n: {} for n in names}
    ok = True
    s = problem.times_s / problem.times_s[-1]
    for j, q in enumerate(knots):
        active = [(n, c) for n, c in zip(names, problem.constraints, strict=True)
                  if in_window(c.window_, s[j])]
        good, v = check(model, [c for _n, c in active], q, [n for n, _c in active])
        ok = ok and good
        for n, per_unit in v.items():
            for key, x in per_unit.items():
                worst[n][key] = max(worst[n].get(key, 0.0), x)
    return ok, worst


def solve_trajectory(model: KinematicModel, constraints: Sequence[Constraint],
                     q_start: npt.ArrayLike, *, options: TrajectoryOptions = TrajectoryOptions(),
                     nominal_q: npt.ArrayLike | None = None,
                     seed_knots: npt.ArrayLike | None = None,
                     weights: Sequence[float] | None = None) -> TrajectoryResult:
    """Solve for a smooth trajectory from ``q_start``; warm start from ``seed_knots``."""
    t0 = time.perf_counter()
    problem = build_trajectory(model, constraints, q_start, options, nominal_q, weights)
    names = labels(problem.constraints)
    final = _final_constraints(constraints)
    rng = np.random.default_rng(options.solver.random_seed)
    alphas = (problem.times_s / problem.times_s[-1])[:, None]
    best: tuple[float, np.ndarray, dict, str] | None = None
    goal_nominal = problem.q_start if nominal_q is None else nominal_q
    attempts = 0

    def verify(x: np.ndarray) -> tuple[bool, dict[str, dict[str, float]]]:
        return _verify(model, problem, _clip_knots(model, x), names)

    for attempt in range(options.solver.restarts + 1):
        if attempt == 0 and seed_knots is not None:
            seed = np.asarray(seed_knots, float).reshape(options.knots, model.nq)
        else:
            goal_options = options.solver if attempt == 0 else SolverOptions(
                restarts=0, random_seed=options.solver.random_seed + attempt)
            goal = solve_ik(model, final, nominal_q=goal_nominal,
                            seed_q=problem.q_start if attempt == 0 else model.random_q(rng),
                            options=goal_options)
            attempts += goal.attempts
            seed = (1 - alphas) * problem.q_start + alphas * goal.q
        attempts += 1
        result, x, ok, worst = run_snopt(problem.prog, problem.q, seed, options.solver, verify)
        knots = _clip_knots(model, x)
        if ok:
            return TrajectoryResult(True, problem.times_s, readonly(knots),
                                    freeze_violations(worst), attempts,
                                    time.perf_counter() - t0, "solved")
        score = total(worst)
        if best is None or score < best[0]:
            best = (score, knots, worst, str(result.get_solution_result()).split(".")[-1])
    assert best is not None
    return TrajectoryResult(False, problem.times_s, readonly(best[1]), freeze_violations(best[2]),
                            attempts, time.perf_counter() - t0, best[3])
