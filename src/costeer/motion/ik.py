"""Single-shot inverse kinematics (DRC paper, section 4.1).

``argmin_q (q_nom - q)^T W (q_nom - q)`` subject to the joint limits and a set of kinematic
constraints, solved locally by SNOPT's SQP. The first attempt starts from ``seed_q`` (a warm
start: the previous solution) or, without one, from the nearest of the nominal posture and
the posture library (:mod:`.seeds`); a damped Newton pre-solve (:mod:`.newton`) brings each
start onto the pose targets so that SNOPT starts feasible. When it fails, restarts follow:
near the seed, then the library's next nearest, then uniform within the joint limits (and
any held joints). An attempt that
stalls at its start is resumed with a tight optimality tolerance before it counts as failed
(:func:`~costeer.motion.program.run_snopt`). The program is built first (:func:`build_ik`)
and can be inspected.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from costeer.motion.constraints.base import Constraint
from costeer.motion.constraints.joints import JointLimits
from costeer.motion.newton import PoseTarget, pose_targets, refine
from costeer.motion.program import (
    DEFAULT_SOLVER,
    SolverOptions,
    Violations,
    check,
    freeze_violations,
    labels,
    readonly,
    run_snopt,
    total,
)
from costeer.motion.seeds import nearest, ranked_seeds, target_score

if TYPE_CHECKING:
    import numpy.typing as npt
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["IkProblem", "IkResult", "build_ik", "solve_ik"]

_COST_SCALE = 1e-3  # keeps the posture cost small next to constraint multipliers


@dataclass(frozen=True, eq=False)
class IkProblem:
    """A built single-shot IK program: the Drake program, its variables and what it holds."""

    prog: MathematicalProgram
    """The Drake ``MathematicalProgram`` (print it with ``str(problem.prog)``)."""
    q: np.ndarray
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


def _tightened(model: KinematicModel, bounds: tuple[np.ndarray, np.ndarray]) -> bool:
    lo, hi = bounds
    return bool(np.any(lo > model.lower) or np.any(hi < model.upper))


def _first(model: KinematicModel, constraints: Sequence[Constraint], nominal: np.ndarray,
           bounds: tuple[np.ndarray, np.ndarray], options: SolverOptions) -> list[np.ndarray]:
    """Candidate starts of the first attempt without a warm start, nearest the pose targets
    first (position + 0.2 m per radian): the nominal posture and the posture library's
    nearest ``presolve_candidates``."""
    count = max(1, options.presolve_candidates)
    if _tightened(model, bounds) or options.seed_library_size <= 0:
        return [nominal]
    library, s = nearest(model, constraints, options.seed_library_size, count)
    if not library:
        return [nominal]
    ahead = int(np.sum(s < target_score(model, constraints, nominal)))
    return [*library[:ahead], nominal, *library[ahead:]][:count]


def _presolve(model: KinematicModel, targets: Sequence[PoseTarget], starts: Sequence[np.ndarray],
              bounds: tuple[np.ndarray, np.ndarray], options: SolverOptions) -> np.ndarray:
    """The first start the Newton pre-solve brings onto the targets (else the first one,
    refined as far as it went)."""
    first = None
    for start in starts:
        q, converged = refine(model, targets, start, bounds, options.presolve_iterations)
        if converged:
            return q
        first = q if first is None else first
    assert first is not None
    return first


def _restarts(model: KinematicModel, constraints: Sequence[Constraint], seed: np.ndarray,
              bounds: tuple[np.ndarray, np.ndarray], options: SolverOptions
              ) -> Iterator[np.ndarray]:
    """The restart seeds, in order: near ``seed``, then the seed library, then uniform.

    Samples stay within ``bounds`` (the model's limits tightened by the program's
    :class:`JointLimits`): held joints keep their values instead of being drawn anywhere.
    With tightened bounds the library's frame poses do not apply and it is skipped.
    """
    lo, hi = bounds
    rng = np.random.default_rng(options.random_seed)
    local = min(options.local_restarts, options.restarts)
    for _ in range(local):
        q = np.array(seed)
        q[model.active] += rng.normal(0.0, options.local_spread_rad, int(model.active.sum()))
        yield np.clip(q, lo, hi)
    library = [] if _tightened(model, bounds) else ranked_seeds(
        model, constraints, options.seed_library_size, options.restarts - local + 1)
    library = [q for q in library if not np.array_equal(q, seed)][:options.restarts - local]
    yield from library
    for _ in range(options.restarts - local - len(library)):
        yield np.clip(model.random_q(rng), lo, hi)


def _bounds(model: KinematicModel, constraints: Sequence[Constraint]
            ) -> tuple[np.ndarray, np.ndarray]:
    """The model's joint limits intersected with every :class:`JointLimits` constraint."""
    lo, hi = np.array(model.lower), np.array(model.upper)
    for c in constraints:
        if isinstance(c, JointLimits):
            c_lo, c_hi = c.bounds(model)
            lo, hi = np.maximum(lo, c_lo), np.minimum(hi, c_hi)
    return lo, np.maximum(lo, hi)


def _weights(model: KinematicModel, weights: Sequence[float] | None) -> np.ndarray:
    w = np.ones(model.nq) if weights is None else np.asarray(weights, dtype=float)
    return np.where(model.active, w, 0.0)


def build_ik(model: KinematicModel, constraints: Sequence[Constraint],
             nominal_q: npt.ArrayLike | None = None,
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


def solve_ik(model: KinematicModel, constraints: Sequence[Constraint], *,
             nominal_q: npt.ArrayLike | None = None, seed_q: npt.ArrayLike | None = None,
             weights: Sequence[float] | None = None,
             options: SolverOptions = DEFAULT_SOLVER) -> IkResult:
    """Solve single-shot IK; warm start from ``seed_q``, restarts on failure."""
    t0 = time.perf_counter()
    problem = build_ik(model, constraints, nominal_q, weights)
    names = labels(problem.constraints)
    bounds = _bounds(model, problem.constraints)
    targets = pose_targets(problem.constraints) if options.presolve_iterations > 0 else []
    starts = ([model.clip(seed_q)] if seed_q is not None
              else _first(model, problem.constraints, problem.nominal_q, bounds, options))
    seed = starts[0]
    best: tuple[float, np.ndarray, dict, str] | None = None
    attempts = 0

    def verify(x: np.ndarray) -> tuple[bool, dict[str, dict[str, float]]]:
        return check(model, problem.constraints, model.clip(x), names)

    restarts = _restarts(model, problem.constraints, seed, bounds, options)
    for guess in itertools.chain([None], restarts):
        attempts += 1
        if guess is None:  # the first attempt: the warm start, or the nearest candidates
            guess = _presolve(model, targets, starts, bounds, options) if targets else seed
        elif targets:
            guess, _converged = refine(model, targets, guess, bounds,
                                       options.presolve_iterations)
        result, x, ok, violations = run_snopt(problem.prog, problem.q, guess, options, verify)
        q = model.clip(x)
        if ok:
            return IkResult(True, readonly(q), freeze_violations(violations), attempts,
                            time.perf_counter() - t0, "solved")
        score = total(violations)
        if best is None or score < best[0]:
            best = (score, q, violations, str(result.get_solution_result()).split(".")[-1])
    assert best is not None
    return IkResult(False, readonly(best[1]), freeze_violations(best[2]), attempts,
                    time.perf_counter() - t0, best[3])
