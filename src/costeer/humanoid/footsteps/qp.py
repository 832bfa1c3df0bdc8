"""A small dense QP and two ways to solve it: daqp (warm-started) and Drake (the baseline).

``minimize 0.5 x'Hx + f'x  subject to  lower <= A x <= upper``. The footstep planner builds
its problems as these values; :func:`solve_daqp` solves one in a few microseconds and can
start from a previous solution's active set, :func:`solve_drake` builds the same problem as a
general ``MathematicalProgram`` and calls Drake's chosen solver, as a plain formulation would.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["QP", "QPResult", "solve_daqp", "solve_drake"]


@dataclass(frozen=True)
class QP:
    """A dense convex QP (the arrays are not copied: do not change them after building)."""

    H: np.ndarray
    f: np.ndarray
    A: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


@dataclass(frozen=True)
class QPResult:
    x: np.ndarray | None
    """The minimiser, or None when the problem is infeasible or the solver failed."""
    cost: float
    multipliers: np.ndarray | None = None
    """Constraint multipliers (daqp), reused as the next warm start."""


def solve_daqp(qp: QP, warm: QPResult | None = None) -> QPResult:
    """Solve with daqp; ``warm`` (a previous result of the same shape) seeds the active set."""
    import daqp

    sense = np.zeros(len(qp.upper), dtype=np.int32)
    kwargs = {}
    if warm is not None and warm.x is not None and warm.multipliers is not None \
            and len(warm.x) == len(qp.f) and len(warm.multipliers) == len(qp.upper):
        kwargs = {"primal_start": warm.x, "dual_start": warm.multipliers}
    x, fval, flag, info = daqp.solve(qp.H, qp.f, qp.A, qp.upper, qp.lower, sense, **kwargs)
    if flag < 1:
        return QPResult(None, float("inf"))
    return QPResult(np.asarray(x), float(fval), np.asarray(info["lam"]))


def solve_drake(qp: QP) -> QPResult:
    """Build the QP as a Drake ``MathematicalProgram`` and solve it with ``Solve``."""
    from pydrake.solvers import MathematicalProgram, Solve

    prog = MathematicalProgram()
    x = prog.NewContinuousVariables(len(qp.f), "x")
    prog.AddQuadraticCost(qp.H, qp.f, x, is_convex=True)
    prog.AddLinearConstraint(qp.A, qp.lower, qp.upper, x)
    result = Solve(prog)
    if not result.is_success():
        return QPResult(None, float("inf"))
    return QPResult(np.asarray(result.GetSolution(x)), float(result.get_optimal_cost()))
