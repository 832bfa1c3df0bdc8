"""Footstep planning as the DRC did it: a fixed number of steps N = 1..10, the fewest that reach.

For one N and one leading foot: (1) the patch of every step comes from a graph search over the
terrain (:mod:`.regions`); (2) the headings are a small QP (relative yaw limits, goal heading);
(3) with headings fixed, reachability (a polygon in the stance foot's frame) and "the whole
sole on its patch" are linear in the step positions, so the positions are a second QP (goal
error plus a pull towards the relaxed stance width). Both QPs are solved by daqp, warm-started
from the last solution of the same shape, which is what makes replanning a dragged goal cheap.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from costeer.errors import InputError
from costeer.humanoid.footsteps.qp import QP, QPResult, solve_daqp, solve_drake
from costeer.humanoid.footsteps.reachability import G1_REACHABILITY, Reachability
from costeer.humanoid.footsteps.regions import assignments, patch_path, project_onto
from costeer.humanoid.footsteps.types import (
    Foot,
    FootPose,
    FootstepPlan,
    Stance,
    other_foot,
    side_sign,
)
from costeer.humanoid.g1 import G1
from costeer.humanoid.terrain import Terrain

__all__ = ["FootstepPlanner", "FootstepProblem"]

W_GOAL = 1000.0
"""Weight of a final foot's squared distance to its goal [1/m^2]."""
W_STEP = 1.0
"""Weight of a step's squared deviation from the relaxed stance offset [1/m^2]."""
W_YAW_REF = 0.1
GIVE_UP_M = 0.1
"""A fixed assignment ending this far from the goal means too few steps: stop trying others."""


@dataclass(frozen=True)
class FootstepProblem:
    """What to plan: a terrain, where the feet are, where they should end."""

    terrain: Terrain
    start: Stance
    goal: Stance
    reach: Reachability = G1_REACHABILITY
    sole_corners_m: tuple[tuple[float, float], ...] = G1.sole_corners_m
    margin_m: float = 0.01
    """Distance the sole keeps from its patch's edges [m]."""
    position_tol_m: float = 0.01
    yaw_tol_rad: float = 0.02


def _rot(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def _wrap(a: float) -> float:
    return float((a + np.pi) % (2 * np.pi) - np.pi)


@dataclass
class FootstepPlanner:
    """Plans footsteps; keeps the last QP solutions per problem shape as warm starts."""

    solver: str = "daqp"
    """``daqp`` (warm-started) or ``drake`` (a MathematicalProgram per QP: the baseline)."""
    warm_start: bool = True
    _warm: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        if self.solver not in ("daqp", "drake"):
            raise InputError(f"unknown footstep solver {self.solver!r}; valid: daqp, drake")

    def plan(self, problem: FootstepProblem, n_min: int = 1, n_max: int = 10) -> FootstepPlan:
        """The plan with the fewest steps in ``n_min..n_max`` that reaches the goal (then the
        cheapest); when none reaches, the one that ends closest to it."""
        _check(problem)
        best: FootstepPlan | None = None
        tried: list[int] = []
        for n in range(n_min, n_max + 1):
            tried.append(n)
            plan = self.plan_fixed(problem, n)
            if plan is None:
                continue
            if plan.reached:
                return _with_searched(plan, tried)
            if best is None or plan.position_error_m < best.position_error_m:
                best = plan
        closest = self.plan_fixed(problem, n_max, prune=False)  # none reaches: the closest
        if closest is not None and (best is None or
                                    closest.position_error_m < best.position_error_m):
            best = closest
        if best is None:
            return FootstepPlan((), problem.start, problem.goal, False, float("inf"),
                                float("inf"), float("inf"), tuple(tried))
        return _with_searched(best, tried)

    def plan_fixed(self, problem: FootstepProblem, n: int,
                   prune: bool = True) -> FootstepPlan | None:
        """The best plan with exactly ``n`` steps (either foot leading), or None if none fits.

        ``prune`` skips step counts and assignments that provably cannot reach the goal;
        without it the plan that ends closest is returned even when far from the goal."""
        terrain = problem.terrain
        best: FootstepPlan | None = None
        for lead in _leads(problem):
            stance0 = problem.start.foot(other_foot(lead))
            start_patch = terrain.patch_at(stance0.xy)
            last_foot = lead if n % 2 == 1 else other_foot(lead)
            goal_patch = terrain.patch_at(problem.goal.foot(last_foot).xy)
            if start_patch is None or goal_patch is None:
                continue
            path = patch_path(terrain, start_patch, goal_patch, problem.reach)
            if path is None:
                continue
            mid_goal = 0.5 * (problem.goal.left.xy + problem.goal.right.xy)
            prev_patch = terrain.patch_at(problem.goal.foot(other_foot(last_foot)).xy)
            names = [p.name for p in path]
            prev_index = names.index(prev_patch.name) if prev_patch is not None and \
                prev_patch.name in names else None
            if prune and not _may_reach(problem, stance0, last_foot, n):
                continue
            finals = {n - 1: problem.goal.foot(last_foot).xy}
            if n >= 2:
                finals[n - 2] = problem.goal.foot(other_foot(last_foot)).xy
            gaps = _gaps(path, stance0.xy, finals)
            for assignment in assignments(path, n, stance0.xy, mid_goal, prev_index):
                if prune and not _chain_possible(assignment, gaps, problem.reach.radius_m):
                    continue
                plan = self._solve(problem, n, lead, [path[k] for k in assignment], assignment)
                if plan is None:
                    continue
                if best is None or (plan.reached, -plan.cost) > (best.reached, -best.cost):
                    best = plan
                if plan.reached or plan.position_error_m > GIVE_UP_M:
                    break  # reached, or too few steps: other patch choices will not help
            if best is not None and best.reached:
                break  # the other lead could only be cheaper at the same count: not searched
        return best

    # -- one fixed assignment ---------------------------------------------------------------

    def _qp(self, key: tuple, qp: QP) -> QPResult:
        if self.solver == "drake":
            return solve_drake(qp)
        warm = self._warm.get(key) if self.warm_start else None
        result = solve_daqp(qp, warm)
        if result.x is not None and self.warm_start:
            self._warm[key] = result
        return result

    def _solve(self, problem: FootstepProblem, n: int, lead: Foot, patches: list,
               assignment: tuple[int, ...]) -> FootstepPlan | None:
        reach = problem.reach
        feet: list[Foot] = [lead if i % 2 == 0 else other_foot(lead) for i in range(n)]
        stance0 = problem.start.foot(other_foot(lead))
        heights = [stance0.z_m] + [p.height_m for p in patches]
        for i in range(n):
            dz = heights[i + 1] - heights[i]
            if not reach.dz_m[0] - 1e-9 <= dz <= reach.dz_m[1] + 1e-9:
                return None
        final = {n - 1: problem.goal.foot(feet[n - 1])}
        if n >= 2:
            final[n - 2] = problem.goal.foot(feet[n - 2])
        key = (n, lead, assignment)
        yaws = self._yaws(problem, feet, stance0, final, key)
        if yaws is None:
            return None
        xy = self._positions(problem, feet, stance0, final, yaws, patches, key)
        if xy is None:
            return None
        steps = tuple(FootPose(feet[i], float(xy[i, 0]), float(xy[i, 1]), heights[i + 1],
                               float(yaws[i + 1]), patches[i].name) for i in range(n))
        return _evaluate(problem, steps, yaws)

    def _yaws(self, problem: FootstepProblem, feet: list[Foot], stance0: FootPose,
              final: dict[int, FootPose], key: tuple) -> np.ndarray | None:
        n = len(feet)
        y0 = stance0.yaw_rad
        goal = {i: y0 + _wrap(g.yaw_rad - y0) for i, g in final.items()}
        target = y0 + _wrap(0.5 * (problem.goal.left.yaw_rad + problem.goal.right.yaw_rad) - y0)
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
        result = self._qp(("yaw", *key), QP(H, f, A, lo, hi))
        return None if result.x is None else np.concatenate([[y0], result.x])

    def _positions(self, problem: FootstepProblem, feet: list[Foot], stance0: FootPose,
                   final: dict[int, FootPose], yaws: np.ndarray, patches: list,
                   key: tuple) -> np.ndarray | None:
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
        result = self._qp(("xy", *key), QP(H, f, A, lower, upper))
        return None if result.x is None else result.x.reshape(n, 2)


def _may_reach(problem: FootstepProblem, stance0: FootPose, last_foot: Foot, n: int) -> bool:
    """A necessary condition: no step moves farther than the reach's radius or turns more."""
    reach = problem.reach
    turn = max(abs(v) for v in reach.dyaw_rad)
    goal = problem.goal.foot(last_foot)
    far = float(np.linalg.norm(goal.xy - stance0.xy))
    return far <= n * reach.radius_m + 1e-9 and \
        abs(_wrap(goal.yaw_rad - stance0.yaw_rad)) <= n * turn + 1e-9


def _gaps(path: tuple, start_xy: np.ndarray,
          finals: dict[int, np.ndarray]) -> dict[int, list[float]]:
    """Distances from the stance foot (key -1) and each final foothold to each path patch."""
    out = {}
    for key, xy in ((-1, start_xy), *finals.items()):
        out[key] = [float(np.linalg.norm(project_onto(np.asarray(p.vertices_xy_m, float), xy)
                                         - xy)) for p in path]
    return out


def _chain_possible(assignment: tuple[int, ...], gaps: dict[int, list[float]],
                    radius: float) -> bool:
    """A necessary condition for an assignment: step i can get to its patch in i steps and
    from there to each final foothold in the steps left."""
    for i, k in enumerate(assignment):
        if gaps[-1][k] > (i + 1) * radius:
            return False
        for j, row in gaps.items():
            if j > i and row[k] > (j - i) * radius:
                return False
    return True


def _leads(problem: FootstepProblem) -> tuple[Foot, Foot]:
    """Both leading feet, the likelier first: the one on the side the goal lies or turns."""
    mid0 = 0.5 * (problem.start.left.xy + problem.start.right.xy)
    mid1 = 0.5 * (problem.goal.left.xy + problem.goal.right.xy)
    yaw0 = 0.5 * (problem.start.left.yaw_rad + problem.start.right.yaw_rad)
    yaw1 = 0.5 * (problem.goal.left.yaw_rad + problem.goal.right.yaw_rad)
    lateral = float(np.array([-np.sin(yaw0), np.cos(yaw0)]) @ (mid1 - mid0))
    score = lateral + 0.3 * _wrap(yaw1 - yaw0)
    return ("left", "right") if score >= 0 else ("right", "left")


def _evaluate(problem: FootstepProblem, steps: tuple[FootPose, ...],
              yaws: np.ndarray) -> FootstepPlan:
    plan = FootstepPlan(steps, problem.start, problem.goal, False, 0.0, 0.0, 0.0)
    end = plan.final_stance()
    pos_err = max(float(np.linalg.norm(end.foot(f).xy - problem.goal.foot(f).xy))
                  for f in ("left", "right"))
    yaw_err = max(abs(_wrap(end.foot(f).yaw_rad - problem.goal.foot(f).yaw_rad))
                  for f in ("left", "right"))
    cost = W_GOAL * pos_err ** 2
    prev = problem.start.foot(other_foot(steps[0].foot))
    for step in steps:
        offset = _rot(prev.yaw_rad) @ np.array([0.0, side_sign(step.foot) *
                                                problem.reach.nominal_width_m])
        cost += W_STEP * float(np.sum((step.xy - prev.xy - offset) ** 2))
        prev = step
    reached = pos_err <= problem.position_tol_m and yaw_err <= problem.yaw_tol_rad
    return FootstepPlan(steps, problem.start, problem.goal, reached, cost, pos_err, yaw_err)


def _with_searched(plan: FootstepPlan, tried: list[int]) -> FootstepPlan:
    return FootstepPlan(plan.steps, plan.start, plan.goal, plan.reached, plan.cost,
                        plan.position_error_m, plan.yaw_error_rad, tuple(tried))


def _check(problem: FootstepProblem) -> None:
    for stance, what in ((problem.start, "start"), (problem.goal, "goal")):
        for foot in ("left", "right"):
            pose = stance.foot(foot)
            if problem.terrain.patch_at(pose.xy) is None:
                raise InputError(f"the {what} {foot} foot at ({pose.x_m:.2f}, {pose.y_m:.2f}) "
                                 f"is off the terrain {problem.terrain.name!r}")


