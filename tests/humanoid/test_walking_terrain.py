"""Longer walks in MuJoCo: up the 10 cm step, and two-step plans replanned from the feet."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.humanoid import G1, terrain
from costeer.humanoid.footsteps import FootstepPlanner, FootstepProblem, Stance


def _walk(name: str, x: float):
    from costeer.humanoid.walking import Walker

    ground = terrain(name)
    walker = Walker(ground)
    goal = Stance.at(x, 0.0, 0.0, G1.stance_width_m, z_m=ground.height_at(np.array([x, 0.0])))
    plan = FootstepPlanner().plan(FootstepProblem(ground, walker.stance(), goal))
    assert plan.reached
    return plan, walker.walk(plan)


@pytest.mark.slow
def test_the_robot_walks_up_the_step() -> None:
    plan, result = _walk("step", 1.3)
    assert {s.patch for s in plan.steps} == {"floor", "step"}
    assert not result.fell, result.reason
    assert result.final_error_m < 0.03


@pytest.mark.slow
def test_two_step_plans_replanned_from_the_measured_feet_reach_the_goal() -> None:
    from costeer.humanoid.walking import Walker, walk_replanning

    ground = terrain("flat")
    walker = Walker(ground)
    goal = Stance.at(0.6, 0.0, 0.0, G1.stance_width_m)
    result = walk_replanning(walker, goal, steps_per_plan=2)
    assert result.reached and not result.fell
    assert len(result.chunks) >= 2 and all(p.n_steps <= 2 for p, _ in result.chunks)
    end = walker.stance()
    assert np.linalg.norm(end.left.xy - goal.left.xy) < 0.02
    assert np.linalg.norm(end.right.xy - goal.right.xy) < 0.02


