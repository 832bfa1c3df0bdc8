"""Walking a goal a few steps at a time, replanning from the measured feet after each chunk.

The DRC operators mostly sent two-step plans (71 steps in 27 plans at the Trials): after each
short plan the robot stood, the state was re-read and the next steps were planned from where
the feet really were. :func:`walk_replanning` does that: plan to the goal from the current
stance, walk the first ``steps_per_plan`` steps, repeat until a plan that short reaches the
goal. ``goal_source`` may move the goal between chunks (an operator dragging it, a joystick
steering it); the plan always starts from the feet as they stand.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from costeer.humanoid.footsteps import FootstepPlan, FootstepPlanner, FootstepProblem, Stance
from costeer.humanoid.walking.walker import Walker, WalkResult

__all__ = ["ReplanResult", "first_steps", "walk_replanning"]


@dataclass(frozen=True)
class ReplanResult:
    """The chunks walked (each a plan and its walk) and how it ended."""

    chunks: tuple[tuple[FootstepPlan, WalkResult], ...]
    reached: bool
    """True when the last chunk's plan reached the goal and the robot walked it."""
    fell: bool
    reason: str

    @property
    def steps(self) -> int:
        return sum(plan.n_steps for plan, _ in self.chunks)


def first_steps(plan: FootstepPlan, k: int) -> FootstepPlan:
    """The first ``k`` steps of a plan, as a plan of their own (it ends where they end)."""
    head = FootstepPlan(plan.steps[:k], plan.start, plan.goal, True, plan.cost,
                        0.0, 0.0, plan.searched_n)
    return FootstepPlan(head.steps, plan.start, head.final_stance(), True, plan.cost, 0.0, 0.0,
                        plan.searched_n)


def walk_replanning(walker: Walker, goal: Stance, *, steps_per_plan: int = 2,
                    max_steps: int = 10, max_plans: int = 40,
                    planner: FootstepPlanner | None = None,
                    goal_source: Callable[[int], Stance] | None = None) -> ReplanResult:
    """Walk to ``goal`` in plans of at most ``steps_per_plan`` steps (see the module)."""
    planner = planner or FootstepPlanner()
    chunks: list[tuple[FootstepPlan, WalkResult]] = []
    for i in range(max_plans):
        target = goal_source(i) if goal_source is not None else goal
        plan = planner.plan(FootstepProblem(walker.terrain, walker.stance(), target),
                            n_max=max_steps)
        if plan.n_steps == 0:
            return ReplanResult(tuple(chunks), plan.reached, False, "")
        if not plan.reached and plan.n_steps <= steps_per_plan:
            return ReplanResult(tuple(chunks), False, False, "the goal cannot be reached")
        last = plan.reached and plan.n_steps <= steps_per_plan
        chunk = plan if last else first_steps(plan, steps_per_plan)
        result = walker.walk(chunk)
        chunks.append((chunk, result))
        if result.fell:
            return ReplanResult(tuple(chunks), False, True, result.reason)
        if last and goal_source is None:
            return ReplanResult(tuple(chunks), True, False, "")
    return ReplanResult(tuple(chunks), False, False, f"not there after {max_plans} plans")
