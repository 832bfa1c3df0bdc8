"""The DRC's own formulation, as a baseline: one nonlinear program over all steps' x, y, yaw.

The DRC planner optimised positions and headings of all steps at once (section 4.3): the
reachability polygon turns with the stance foot's heading and the sole's corners turn with
the step's own, so the constraints contain sin and cos. Built here as a Drake
``MathematicalProgram`` with symbolic expressions and solved by SNOPT from a straight-line
guess, for the same fixed assignment of steps to patches and the same cost as the two QPs.
"""

from __future__ import annotations

import numpy as np

from costeer.humanoid.footsteps.problem import W_GOAL, W_STEP, W_YAW_REF, FootstepProblem, wrap
from costeer.humanoid.footsteps.types import Foot, FootPose, side_sign

__all__ = ["solve_nlp"]


def solve_nlp(problem: FootstepProblem, feet: list[Foot], stance0: FootPose,
              final: dict[int, FootPose], patches: list) -> tuple[np.ndarray, np.ndarray] | None:
    """``(xy (n, 2), yaws (n + 1,))`` with the stance foot's heading first, or None."""
    import pydrake.symbolic as sym
    from pydrake.solvers import MathematicalProgram, Solve

    n = len(feet)
    reach = problem.reach
    prog = MathematicalProgram()
    X = prog.NewContinuousVariables(n, 3, "step")
    y0 = stance0.yaw_rad
    target = y0 + wrap(0.5 * (problem.goal.left.yaw_rad + problem.goal.right.yaw_rad) - y0)
    corners = np.asarray(problem.sole_corners_m, dtype=float)
    guess = np.zeros((n, 3))
    for i in range(n):
        prev = (stance0.xy, y0) if i == 0 else (X[i - 1, :2], X[i - 1, 2])
        p, th = X[i, :2], X[i, 2]
        lo, hi = reach.yaw_range(feet[i])
        prog.AddLinearConstraint(th - prev[1], lo, hi)
        c, s = sym.cos(prev[1]), sym.sin(prev[1])
        d = [p[0] - prev[0][0], p[1] - prev[0][1]]  # plain lists: no numpy object arithmetic
        local = [c * d[0] + s * d[1], -s * d[0] + c * d[1]]
        A_r, b_r = reach.halfplanes(feet[i])
        for a, b in zip(A_r, b_r, strict=True):
            prog.AddConstraint(a[0] * local[0] + a[1] * local[1] <= b)
        A_k, b_k = patches[i].halfplanes()
        ci, si = sym.cos(th), sym.sin(th)
        for cx, cy in corners:
            corner = [p[0] + ci * cx - si * cy, p[1] + si * cx + ci * cy]
            for a, b in zip(A_k, b_k, strict=True):
                prog.AddConstraint(a[0] * corner[0] + a[1] * corner[1] <= b - problem.margin_m)
        w = side_sign(feet[i]) * reach.nominal_width_m
        e = [d[0] + w * s, d[1] - w * c]
        prog.AddCost(W_STEP * (e[0] * e[0] + e[1] * e[1]))
        if i in final:
            g = final[i]
            prog.AddCost(W_GOAL * ((p[0] - g.x_m) ** 2 + (p[1] - g.y_m) ** 2
                                   + (th - (y0 + wrap(g.yaw_rad - y0))) ** 2))
        else:
            prog.AddCost(W_YAW_REF * (th - (y0 + (target - y0) * (i + 1) / n)) ** 2)
        # a straight-line guess from the stance foot to the goal's midpoint
        s_i = (i + 1) / n
        mid = 0.5 * (problem.goal.left.xy + problem.goal.right.xy)
        start_mid = stance0.xy - side_sign(feet[i]) * 0.5 * reach.nominal_width_m * \
            np.array([-np.sin(y0), np.cos(y0)])
        base = (1 - s_i) * start_mid + s_i * mid
        heading = y0 + (target - y0) * s_i
        guess[i, :2] = base + side_sign(feet[i]) * 0.5 * reach.nominal_width_m * \
            np.array([-np.sin(heading), np.cos(heading)])
        guess[i, 2] = heading
    prog.SetInitialGuess(X, guess)
    result = Solve(prog)
    if not result.is_success():
        return None
    sol = result.GetSolution(X)
    return sol[:, :2], np.concatenate([[y0], sol[:, 2]])
