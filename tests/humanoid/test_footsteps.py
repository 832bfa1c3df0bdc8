"""Footstep planner properties on the shipped terrains, with goals reachable by construction."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.errors import InputError
from costeer.humanoid import G1, terrain
from costeer.humanoid.footsteps import (
    G1_REACHABILITY,
    FootPose,
    FootstepPlanner,
    FootstepProblem,
    Stance,
    random_steps,
    sole_patch,
)

START = Stance.at(0.0, 0.0, 0.0, G1.stance_width_m)


def _goal_after(steps) -> Stance:
    feet = {"left": START.left, "right": START.right}
    for step in steps:
        feet[step.foot] = step
    return Stance(feet["left"], feet["right"])


def _check_plan(problem: FootstepProblem, plan) -> None:
    stance = {"left": problem.start.left, "right": problem.start.right}
    previous_foot = None
    for step in plan.steps:
        assert step.foot != previous_foot, "feet alternate"
        previous_foot = step.foot
        other = stance["right" if step.foot == "left" else "left"]
        assert G1_REACHABILITY.allows(other, step, tol=1e-5), (other, step)
        patch = sole_patch(problem.terrain, step, G1.sole_corners_m, problem.margin_m - 1e-4)
        assert patch is not None, f"sole of {step} is not on one patch"
        assert patch.name == step.patch and step.z_m == pytest.approx(patch.height_m)
        stance[step.foot] = step
    end = plan.final_stance()
    for foot in ("left", "right"):
        assert np.linalg.norm(end.foot(foot).xy - problem.goal.foot(foot).xy) <= 0.01


@pytest.mark.parametrize("name", ["flat", "step", "blocks"])
def test_fixed_n_reaches_reachable_goals(name: str) -> None:
    ground = terrain(name)
    rng = np.random.default_rng(7)
    planner = FootstepPlanner()
    for n in (1, 2, 3, 5, 8):
        for _ in range(6):
            steps = random_steps(rng, ground, START, n, G1_REACHABILITY, G1.sole_corners_m)
            assert steps is not None
            problem = FootstepProblem(ground, START, _goal_after(steps))
            plan = planner.plan_fixed(problem, n)
            assert plan is not None and plan.reached, (name, n, steps)
            assert plan.n_steps == n
            _check_plan(problem, plan)


def test_the_search_prefers_fewer_steps() -> None:
    ground = terrain("flat")
    planner = FootstepPlanner()
    one_step = FootPose("left", 0.2, 0.12, 0.0, 0.0)
    problem = FootstepProblem(ground, START, Stance(one_step, START.right))
    plan = planner.plan(problem)
    assert plan.reached and plan.n_steps == 1 and plan.searched_n == (1,)
    far = Stance.at(1.5, 0.0, 0.0, G1.stance_width_m)
    plan = planner.plan(FootstepProblem(ground, START, far))
    assert plan.reached
    assert planner.plan_fixed(FootstepProblem(ground, START, far), plan.n_steps - 1) is None or \
        not planner.plan_fixed(FootstepProblem(ground, START, far), plan.n_steps - 1).reached
    _check_plan(FootstepProblem(ground, START, far), plan)


def test_walks_up_the_step_and_over_the_blocks() -> None:
    planner = FootstepPlanner()
    for name, x in (("step", 1.6), ("blocks", 1.75)):
        ground = terrain(name)
        goal = Stance.at(x, 0.0, 0.0, G1.stance_width_m, z_m=ground.height_at(np.array([x, 0])))
        problem = FootstepProblem(ground, START, goal)
        plan = planner.plan(problem, n_max=20)
        assert plan.reached, name
        _check_plan(problem, plan)
        assert {s.patch for s in plan.steps} >= {ground.patch_at(np.array([x, 0])).name}


def test_an_unreachable_goal_returns_the_closest_plan() -> None:
    ground = terrain("flat")
    goal = Stance.at(4.0, 0.0, 0.0, G1.stance_width_m)
    plan = FootstepPlanner().plan(FootstepProblem(ground, START, goal), n_max=4)
    assert not plan.reached and plan.n_steps > 0
    assert plan.position_error_m > 1.0
    assert plan.searched_n == (1, 2, 3, 4)


def test_a_goal_off_the_terrain_is_an_input_error() -> None:
    goal = Stance.at(30.0, 0.0, 0.0, G1.stance_width_m)
    with pytest.raises(InputError, match="off the terrain"):
        FootstepPlanner().plan(FootstepProblem(terrain("flat"), START, goal))
    with pytest.raises(InputError, match="valid terrains: blocks, flat, step, table"):
        terrain("stairs")
    under_the_table = Stance.at(2.3, 0.0, 0.0, G1.stance_width_m)
    with pytest.raises(InputError, match="off the terrain 'table'"):
        FootstepPlanner().plan(FootstepProblem(terrain("table"), START, under_the_table))


def test_the_drake_baselines_find_the_same_goal() -> None:
    pytest.importorskip("pydrake")
    ground = terrain("step")
    rng = np.random.default_rng(3)
    steps = random_steps(rng, ground, START, 4, G1_REACHABILITY, G1.sole_corners_m)
    problem = FootstepProblem(ground, START, _goal_after(steps))
    ours = FootstepPlanner().plan_fixed(problem, 4)
    theirs = FootstepPlanner(solver="drake", warm_start=False).plan_fixed(problem, 4)
    assert ours.reached and theirs.reached
    for a, b in zip(ours.steps, theirs.steps, strict=True):
        assert np.allclose(a.xy, b.xy, atol=1e-3)
    # the DRC's nonlinear formulation reaches the same goal, its plan feasible too
    nlp = FootstepPlanner(solver="nlp", warm_start=False).plan_fixed(problem, 4)
    assert nlp.reached
    _check_plan(problem, nlp)


def test_warm_start_gives_the_same_answer() -> None:
    ground = terrain("flat")
    planner = FootstepPlanner()
    goal = Stance.at(0.8, 0.1, 0.2, G1.stance_width_m)
    first = planner.plan(FootstepProblem(ground, START, goal))
    second = planner.plan(FootstepProblem(ground, START, goal))
    cold = FootstepPlanner(warm_start=False).plan(FootstepProblem(ground, START, goal))
    assert np.allclose([s.xy for s in first.steps], [s.xy for s in second.steps], atol=1e-6)
    assert first.n_steps == cold.n_steps


def test_footstep_planning_imports_no_simulator() -> None:
    import subprocess
    import sys

    code = ("import sys, costeer.humanoid.footsteps\n"
            "print(','.join(m for m in ('mujoco', 'pydrake') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
