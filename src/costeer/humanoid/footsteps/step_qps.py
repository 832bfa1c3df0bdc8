"""The two small QPs of one fixed footstep assignment: headings first, then positions."""

from __future__ import annotations

import numpy as np

from costeer.humanoid.footsteps.problem import W_GOAL, W_STEP, W_YAW_REF, FootstepProblem, wrap
from costeer.humanoid.footsteps.qp import QP
from costeer.humanoid.footsteps.types import Foot, FootPose, side_sign

__all__ = ["position_qp", "yaw_qp"]


def yaw_qp(problem: FootstepProblem, feet: list[Foot], stance0: FootPose,
           final: dict[int, FootPose]) -> QP:
    """Headings of the steps: relative yaw limits; the goal's heading for the final steps."""
    n = len(feet)
    y0 = stance0.yaw_rad
    goal = {i: y0 + wrap(g.yaw_rad - y0) for i, g in final.items()}
    target = y0 + wrap(0.5 * (problem.goal.left.yaw_rad + problem.goal.right.yaw_rad) - y0)
    H = np.zeros((n, n))
    f = np.zeros(n)
    for i in range(n):
        ref = y0 + (target - y0) * (i + 1) / n
        w, t = (W_GOAL, goal[i]) if i in final else (W_YAW_REF, ref)
        H[i, i] += 2 * w
        f[i] -= 2 * w * t
    A = np.eye(n) - np.eye(n, k=-1)
    lo = np.empty(n)
    hi = np.empty(n)
    for i in range(n):
        lo[i], hi[i] = problem.reach.yaw_range(feet[i])
    lo[0] += y0
    hi[0] += y0
    return QP(H, f, A, lo, hi)


def position_qp(problem: FootstepProblem, feet: list[Foot], stance0: FootPose,
                final: dict[int, FootPose], yaws: np.ndarray, patches: list) -> QP:
    """Positions of the steps with headings fixed: reachability and the soles on their patches
    are linear; goal distance and the pull to the relaxed stance are quadratic."""
    n = len(feet)
    reach = problem.reach
    corners = np.asarray(problem.sole_corners_m, dtype=float)
    H = np.zeros((2 * n, 2 * n))
    f = np.zeros(2 * n)
    p0 = stance0.xy
    for i, g in final.items():
        H[2 * i:2 * i + 2, 2 * i:2 * i + 2] += 2 * W_GOAL * np.eye(2)
        f[2 * i:2 * i + 2] -= 2 * W_GOAL * g.xy
    reach_planes = {foot: reach.halfplanes(foot) for foot in ("left", "right")}
    patch_planes = [p.halfplanes() for p in patches]
    n_rows = sum(len(reach_planes[ft][1]) + len(pp[1])
                 for ft, pp in zip(feet, patch_planes, strict=True))
    A = np.zeros((n_rows, 2 * n))
    upper = np.empty(n_rows)
    w2 = 2 * W_STEP
    row = 0
    for i in range(n):
        j = 2 * i
        c, s = np.cos(yaws[i]), np.sin(yaws[i])
        R_prev = np.array([[c, -s], [s, c]])
        offset = side_sign(feet[i]) * reach.nominal_width_m * np.array([-s, c])
        # step regularisation: || p_i - p_{i-1} - offset ||^2 (block tridiagonal)
        H[j, j] += w2
        H[j + 1, j + 1] += w2
        if i == 0:
            f[j:j + 2] -= w2 * (offset + p0)
        else:
            H[j - 2, j - 2] += w2
            H[j - 1, j - 1] += w2
            H[j, j - 2] -= w2
            H[j + 1, j - 1] -= w2
            H[j - 2, j] -= w2
            H[j - 1, j + 1] -= w2
            f[j:j + 2] -= w2 * offset
            f[j - 2:j] += w2 * offset
        # reachability in the stance foot's frame
        A_r, b_r = reach_planes[feet[i]]
        M = A_r @ R_prev.T
        k = len(b_r)
        A[row:row + k, j:j + 2] = M
        if i == 0:
            upper[row:row + k] = b_r + M @ p0
        else:
            A[row:row + k, j - 2:j] = -M
            upper[row:row + k] = b_r
        row += k
        # the whole sole on its patch, shrunk by the margin
        A_k, b_k = patch_planes[i]
        c1, s1 = np.cos(yaws[i + 1]), np.sin(yaws[i + 1])
        rotated = corners @ np.array([[c1, s1], [-s1, c1]])
        k = len(b_k)
        A[row:row + k, j:j + 2] = A_k
        upper[row:row + k] = b_k - problem.margin_m - np.max(A_k @ rotated.T, axis=1)
        row += k
    lower = np.full(n_rows, -1e30)
    return QP(H, f, A, lower, upper)
