"""The goal pick list: the world's goal first, only goals the planner reaches, none true."""

from __future__ import annotations

from pathlib import Path

import pytest

from costeer.pipeline import load_inputs, plan_task
from costeer.ui.goals import candidate_goals, reachable_goals
from costeer.world import WorldState, evaluate, parse_formula


@pytest.mark.parametrize("name", ["demo1", "demo2", "demo3"])
def test_pick_list_is_reachable(kitchen: Path, cats_dir: Path, name: str) -> None:
    world, library, _ = load_inputs(kitchen / f"{name}.yaml", cats_dir)
    state = WorldState.initial(world)
    goals = reachable_goals(world, library, state)
    assert goals and goals[0].text == str(world.goal)
    for g in goals:
        assert not evaluate(parse_formula(g.text), state.facts)
        task = plan_task(world, library, g.text, state)
        assert task.found and len(task.result.steps) == g.steps
    assert len({g.text for g in goals}) == len(goals)


def test_candidates_skip_goals_that_hold(kitchen: Path, cats_dir: Path) -> None:
    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    candidates = candidate_goals(world, library, WorldState.initial(world))
    assert "(on red_mug lab_table)" not in candidates  # already true
    assert "(not (enclosed lab_microwave))" in candidates
