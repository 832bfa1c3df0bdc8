"""Single-shot inverse kinematics (DRC paper, section 4.1).

``argmin_q (q_nom - q)^T W (q_nom - q)`` subject to the joint limits and a set of kinematic
constraints, solved locally by SNOPT's SQP. The first attempt starts from ``seed_q`` (a warm
start: the previous solution) or the nominal posture; when it fails, random restarts within
the joint limits follow. The program is built first (:func:`build_ik`) and can be inspected.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.motion.constraints.base import Constraint
from costeer.motion.program import (
    DEFAULT_SOLVER,
    SolverOptions,
    Violations,
    check,
    freeze_violations,
    labels,
    readonly,
    snopt,
    total,
)

__all__ = ["IkProblem", "IkResult", "build_ik", "solve_ik"]

_COST_SCALE = 1e-3  # keeps the posture cost small next to constraint multipliers


@dataclass(frozen=True, eq=False)
class IkProblem:
    """A built single-shot IK program: the Drake program, its variables and what it holds."""

    prog: Any
    """The Drake ``MathematicalProgram`` (print it with ``str(problem.prog)``)."""
    q: Any
    """Its configuration decision variables, in ``model.position_names`` order."""
    constraints: tuple[Constraint, ...]
    nominal_q: np.ndarray
    weights: np.ndarray


@dataclass(frozen=True, eq=False)
class IkResult:
    """The answer of :func:`solve_ik`: verified against every constraint."""

    ok: bool
    """True when ``q`` satisfies every constraint and the joint limits (checked by FK)."""
    q: np.ndarray
    """The solution, or when not ok the least-violating configuration found (read-only)."""
    violations: Violations
    """Per constraint label: violation per unit at ``q`` (zeros when satisfied)."""
    attempts: int
    """Solver runs used: 1 plus the restarts."""
    solve_time_s: float
    status: str
    """``solved``, or why not (the SNOPT status of the best attempt)."""

    def configurations(self, window: tuple[float, float] | None = None) -> list[np.ndarray]:
        """The configurations a constraint with ``window`` applies to: just ``q``."""
        return [self.q]


def _restart(model: Any, rng: np.random.Generator, attempt: int, seed: np.ndarray,
             options: SolverOptions) -> np.ndarray:
    """A restart: near the first seed for the first ``local_restarts``, then uniform."""
    if attempt <= options.local_restarts:
        q = np.array(seed)
        q[model.active] += rng.normal(0.0, options.local_spread_rad, int(model.active.sum()))
        return model.clip(q)
    return model.random_q(rng)


def _weights(model: Any, weights: Sequence[float] | None) -> np.ndarray:
    w = np.ones(model.nq) if weights is None else np.asarray(weights, dtype=float)
    return np.where(model.active, w, 0.0)


def build_ik(model: Any, constraints: Sequence[Constraint], nominal_q: Any = None,
             weights: Sequence[float] | None = None) -> IkProblem:
    """The single-shot IK program for ``constraints`` around ``nominal_q`` (model default)."""
    from pydrake.solvers import MathematicalProgram

    nominal = model.clip(model.nominal_q if nominal_q is None else nominal_q)
    w = _weights(model, weights)
    prog = MathematicalProgram()
    q = prog.NewContinuousVariables(model.nq, "q")
    prog.AddBoundingBoxConstraint(model.lower, model.upper, q)
    for c in constraints:
        c.bind(model, prog, q)
    prog.AddQuadraticErrorCost(np.diag(_COST_SCALE * w), nominal, q)
    return IkProblem(prog, q, tuple(constraints), readonly(nominal), readonly(w))


def solve_ik(model: Any, constraints: Sequence[Constraint], *, nominal_q: Any = None,
             seed_q: Any = None, weights: Sequence[float] | None = None,
             options: SolverOptions = DEFAULT_SOLVER) -> IkResult:
    """Solve single-shot IK; warm start from ``seed_q``, random restarts on failure."""
    t0 = time.perf_counter()
    problem = build_ik(model, constraints, nominal_q, weights)
    solver, drake_options = snopt(options)
    names = labels(problem.constraints)
    rng = np.random.default_rng(options.random_seed)
    seed = problem.nominal_q if seed_q is None else model.clip(seed_q)
    first_seed = seed
    best: tuple[float, np.ndarray, dict, str] | None = None
    attempts = 0
    for attempt in range(options.restarts + 1):
        if attempt:
            seed = _restart(model, rng, attempt, first_seed, options)
        attempts += 1
        problem.prog.SetInitialGuess(problem.q, seed)
        result = solver.Solve(problem.prog, problem.prog.initial_guess(), drake_options)
        q = model.clip(result.GetSolution(problem.q))
        ok, violations = check(model, problem.constraints, q, names)
        if ok:
            return IkResult(True, readonly(q), freeze_violations(violations), attempts,
                            time.perf_counter() - t0, "solved")
        score = total(violations)
        if best is None or score < best[0]:
            best = (score, q, violations, str(result.get_solution_result()).split(".")[-1])
    assert best is not None
    return IkResult(False, readonly(best[1]), freeze_violations(best[2]), attempts,
                    time.perf_counter() - t0, best[3])
