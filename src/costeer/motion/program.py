"""Shared pieces of the solvers: SNOPT options, verification of solutions, result values.

Every solution is checked against the constraints themselves (forward kinematics and
distances, not the solver's status): a configuration is accepted when each constraint's
violations are within :data:`~costeer.motion.constraints.CHECK_SLACK` and the joint limits
hold.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from costeer.motion.constraints.base import CHECK_SLACK, Constraint, _unit

if TYPE_CHECKING:
    import numpy.typing as npt
    from pydrake.solvers import MathematicalProgram, MathematicalProgramResult, SnoptSolver
    from pydrake.solvers import SolverOptions as DrakeOptions

    from costeer.motion.model import KinematicModel

__all__ = ["SolverOptions", "Violations", "check", "labels", "readonly", "run_snopt"]

T = TypeVar("T")

_STALL = 1e-6  # [rad or m]: a solution this close to its guess means SNOPT took no step

Violations = Mapping[str, Mapping[str, float]]
"""Per constraint label: violation per unit key (``position_m``, ``angle_rad``...)."""


@dataclass(frozen=True)
class SolverOptions:
    """Options of the SQP solver (SNOPT) and of the restart strategy."""

    restarts: int = 10
    """Extra attempts from random configurations when the first one fails."""
    random_seed: int = 0
    """Seed of the restart sampler: equal inputs give equal answers."""
    local_restarts: int = 0
    """Of the restarts, how many first sample near the seed (keeps answers near it)."""
    local_spread_rad: float = 0.4
    """Standard deviation of those local samples [rad or m]."""
    seed_library_size: int = 4096
    """A fixed, seeded posture library of this many random configurations, their frame
    poses computed once per model (:mod:`costeer.motion.seeds`). Without a warm start, the
    first attempt starts from its posture nearest the pose targets when that is nearer than
    the nominal one; restarts after the local ones take the next nearest, before uniform
    samples. 0: nominal start and uniform samples only."""
    presolve_iterations: int = 12
    """Damped Newton steps on the pose targets from each attempt's start before SNOPT
    (:mod:`costeer.motion.newton`): SNOPT from a feasible point needs about one major
    iteration. 0: SNOPT from the raw start."""
    presolve_candidates: int = 3
    """Without a warm start, the first attempt's pre-solve tries this many starts (the
    nominal posture and the library's nearest, nearest first) until one converges."""
    major_feasibility_tol: float = 1e-6
    major_optimality_tol: float = 1e-1
    """Loose on purpose: a feasible point near the nominal posture is enough, and SNOPT stops
    minimizing the posture cost early (about half the time of a tight tolerance)."""
    polish_optimality_tol: float = 1e-4
    """Tolerance of the continuation of an attempt that stalled. SNOPT's test for "nonlinear
    infeasibilities minimized" uses the optimality tolerance too: at 1e-1 it can declare
    infeasibility at its starting point, when the first linearized subproblem is inconsistent
    (e.g. three free arm joints for a 6-D pose), without taking a step. Such an attempt is
    resumed with this tolerance before it counts as failed. 0 disables the continuation."""
    major_iterations: int = 300


DEFAULT_SOLVER = SolverOptions()


@lru_cache(maxsize=16)
def snopt(options: SolverOptions, polish: bool = False) -> tuple[SnoptSolver, DrakeOptions]:
    """(solver, Drake solver options) for these options (``polish``: the tight tolerance)."""
    from pydrake.solvers import SnoptSolver
    from pydrake.solvers import SolverOptions as DrakeOptions

    solver = SnoptSolver()
    drake_options = DrakeOptions()
    sid = solver.solver_id()
    tol = options.polish_optimality_tol if polish else options.major_optimality_tol
    drake_options.SetOption(sid, "Major feasibility tolerance", options.major_feasibility_tol)
    drake_options.SetOption(sid, "Major optimality tolerance", tol)
    drake_options.SetOption(sid, "Major iterations limit", options.major_iterations)
    return solver, drake_options


def run_snopt(prog: MathematicalProgram, variables: np.ndarray, guess: np.ndarray,
              options: SolverOptions, verify: Callable[[np.ndarray], tuple[bool, T]]
              ) -> tuple[MathematicalProgramResult, np.ndarray, bool, T]:
    """One attempt from ``guess``: (Drake result, raw solution, verified, verification).

    Solved with the loose tolerance first. When ``verify`` rejects the solution and SNOPT
    did not move from ``guess`` (it declared infeasibility before its first step), the
    attempt is solved again with :attr:`SolverOptions.polish_optimality_tol`. Attempts that
    did move and failed are real local failures: resuming them rarely helps and would double
    the cost of every restart.
    """
    solver, drake_options = snopt(options)
    prog.SetInitialGuess(variables, guess)
    result = solver.Solve(prog, prog.initial_guess(), drake_options)
    x = result.GetSolution(variables)
    ok, checked = verify(x)
    stalled = float(np.max(np.abs(np.asarray(x) - np.asarray(guess)), initial=0.0)) < _STALL
    if ok or not stalled or options.polish_optimality_tol <= 0.0:
        return result, x, ok, checked
    _solver, tight = snopt(options, polish=True)
    prog.SetInitialGuess(variables, x)
    result = solver.Solve(prog, prog.initial_guess(), tight)
    x = result.GetSolution(variables)
    ok, checked = verify(x)
    return result, x, ok, checked


def labels(constraints: Sequence[Constraint]) -> list[str]:
    """Unique labels: a repeated name gets ``#2``, ``#3``..."""
    out: list[str] = []
    for c in constraints:
        base, n, label = c.label, 1, c.label
        while label in out:
            n += 1
            label = f"{base}#{n}"
        out.append(label)
    return out


def readonly(array: npt.ArrayLike) -> np.ndarray:
    out = np.array(array, dtype=float, copy=True)
    out.setflags(write=False)
    return out


def limit_violation(model: KinematicModel, q: np.ndarray) -> float:
    return float(np.maximum(np.maximum(model.lower - q, q - model.upper), 0.0).max(initial=0.0))


def check(model: KinematicModel, constraints: Sequence[Constraint], q: np.ndarray,
          names: Sequence[str]) -> tuple[bool, dict[str, dict[str, float]]]:
    """(all satisfied, violations per constraint) of configuration ``q``."""
    ok = limit_violation(model, q) <= CHECK_SLACK[""]
    out: dict[str, dict[str, float]] = {}
    for name, c in zip(names, constraints, strict=True):
        v = c.violations(model, q)
        out[name] = v
        ok = ok and all(x <= CHECK_SLACK[_unit(k)] for k, x in v.items())
    return ok, out


def total(violations: Mapping[str, Mapping[str, float]]) -> float:
    return float(sum(sum(v.values()) for v in violations.values()))


def freeze_violations(v: Mapping[str, Mapping[str, float]]) -> Violations:
    return MappingProxyType({k: MappingProxyType(dict(x)) for k, x in v.items()})
