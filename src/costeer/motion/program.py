"""Shared pieces of the solvers: SNOPT options, verification of solutions, result values.

Every solution is checked against the constraints themselves (forward kinematics and
distances, not the solver's status): a configuration is accepted when each constraint's
violations are within :data:`~costeer.motion.constraints.CHECK_SLACK` and the joint limits
hold.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from typing import Any

import numpy as np

from costeer.motion.constraints.base import CHECK_SLACK, Constraint, _unit

__all__ = ["SolverOptions", "Violations", "check", "labels", "readonly"]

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
    major_feasibility_tol: float = 1e-6
    major_optimality_tol: float = 1e-1
    major_iterations: int = 300


DEFAULT_SOLVER = SolverOptions()


@lru_cache(maxsize=8)
def snopt(options: SolverOptions) -> tuple[Any, Any]:
    """(solver, Drake solver options) for these options; cached."""
    from pydrake.solvers import SnoptSolver
    from pydrake.solvers import SolverOptions as DrakeOptions

    solver = SnoptSolver()
    drake_options = DrakeOptions()
    sid = solver.solver_id()
    drake_options.SetOption(sid, "Major feasibility tolerance", options.major_feasibility_tol)
    drake_options.SetOption(sid, "Major optimality tolerance", options.major_optimality_tol)
    drake_options.SetOption(sid, "Major iterations limit", options.major_iterations)
    return solver, drake_options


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


def readonly(array: Any) -> np.ndarray:
    out = np.array(array, dtype=float, copy=True)
    out.setflags(write=False)
    return out


def limit_violation(model: Any, q: np.ndarray) -> float:
    return float(np.maximum(np.maximum(model.lower - q, q - model.upper), 0.0).max(initial=0.0))


def check(model: Any, constraints: Sequence[Constraint], q: np.ndarray,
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
