"""Footstep planning as the DRC did it: a fixed number of steps N = 1..10, the fewest that reach.

For one N and one leading foot: (1) the patch of every step comes from a graph search over the
terrain (:mod:`.regions`); (2) the headings are a small QP (relative yaw limits, goal heading);
(3) with headings fixed, reachability (a polygon in the stance foot's frame) and "the whole
sole on its patch" are linear in the step positions, so the positions are a second QP (goal
error plus a pull towards the relaxed stance width) (:mod:`.step_qps`). Both QPs are solved
by daqp, warm-started from the last solution of the same shape (measured: no gain on these
tiny QPs, where building the arrays costs more than solving them). Cheap necessary
conditions skip step counts and assignments that cannot reach (:mod:`.prune`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from costeer.errors import InputError
from costeer.humanoid.footsteps.problem import W_GOAL, W_STEP, FootstepProblem, wrap
from costeer.humanoid.footsteps.prune import chain_possible, gaps, may_reach
from costeer.humanoid.footsteps.qp import QP, QPResult, solve_daqp, solve_drake
from costeer.humanoid.footsteps.regions import assignments, patch_path
from costeer.humanoid.footsteps.step_qps import position_qp, yaw_qp
from costeer.humanoid.footsteps.types import (
    Foot,
    FootPose,
    FootstepPlan,
    other_foot,
    side_sign,
)

__all__ = ["FootstepPlanner", "FootstepProblem"]

GIVE_UP_M = 0.1
"""A fixed assignment ending this far from the goal means too few steps: stop trying others."""


def _rot(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


@dataclass
class FootstepPlanner:
    """Plans footsteps; keeps the last QP solutions per problem shape as warm starts."""

    solver: str = "daqp"
    """``daqp`` (warm-started), ``drake`` (a MathematicalProgram per QP: a baseline) or
    ``nlp`` (the DRC's single nonlinear program per assignment, SNOPT: a baseline)."""
    warm_start: bool = True
    _warm: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        if self.solver not in ("daqp", "drake", "nlp"):
            raise InputError(f"unknown footstep solver {self.solver!r}; valid: daqp, drake, nlp")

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
            if prune and not may_reach(problem, stance0, last_foot, n):
                continue
            finals = {n - 1: problem.goal.foot(last_foot).xy}
            if n >= 2:
                finals[n - 2] = problem.goal.foot(other_foot(last_foot)).xy
            step_gaps = gaps(path, stance0.xy, finals)
            for assignment in assignments(path, n, stance0.xy, mid_goal, prev_index):
                if prune and not chain_possible(assignment, step_gaps, problem.reach.radius_m):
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
        if self.solver == "nlp":
            from costeer.humanoid.footsteps.nlp import solve_nlp

            solved = solve_nlp(problem, feet, stance0, final, patches)
            if solved is None:
                return None
            xy, yaws = solved
            steps = tuple(FootPose(feet[i], float(xy[i, 0]), float(xy[i, 1]), heights[i + 1],
                                   float(yaws[i + 1]), patches[i].name) for i in range(n))
            return _evaluate(problem, steps, yaws)
        key = (n, lead, assignment)
        result = self._qp(("yaw", *key), yaw_qp(problem, feet, stance0, final))
        if result.x is None:
            return None
        yaws = np.concatenate([[stance0.yaw_rad], result.x])
        result = self._qp(("xy", *key), position_qp(problem, feet, stance0, final, yaws, patches))
        if result.x is None:
            return None
        xy = result.x.reshape(n, 2)
        steps = tuple(FootPose(feet[i], float(xy[i, 0]), float(xy[i, 1]), heights[i + 1],
                               float(yaws[i + 1]), patches[i].name) for i in range(n))
        return _evaluate(problem, steps, yaws)

def _leads(problem: FootstepProblem) -> tuple[Foot, Foot]:
    """Both leading feet, the likelier first: the one on the side the goal lies or turns."""
    mid0 = 0.5 * (problem.start.left.xy + problem.start.right.xy)
    mid1 = 0.5 * (problem.goal.left.xy + problem.goal.right.xy)
    yaw0 = 0.5 * (problem.start.left.yaw_rad + problem.start.right.yaw_rad)
    yaw1 = 0.5 * (problem.goal.left.yaw_rad + problem.goal.right.yaw_rad)
    lateral = float(np.array([-np.sin(yaw0), np.cos(yaw0)]) @ (mid1 - mid0))
    score = lateral + 0.3 * wrap(yaw1 - yaw0)
    return ("left", "right") if score >= 0 else ("right", "left")


def _evaluate(problem: FootstepProblem, steps: tuple[FootPose, ...],
              yaws: np.ndarray) -> FootstepPlan:
    plan = FootstepPlan(steps, problem.start, problem.goal, False, 0.0, 0.0, 0.0)
    end = plan.final_stance()
    pos_err = max(float(np.linalg.norm(end.foot(f).xy - problem.goal.foot(f).xy))
                  for f in ("left", "right"))
    yaw_err = max(abs(wrap(end.foot(f).yaw_rad - problem.goal.foot(f).yaw_rad))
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


