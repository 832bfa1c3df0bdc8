"""Symbolic planning through the real Fast Downward: the paper's Table II, no-plan reasons,
name mangling, exclusions and the timeout."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from costeer.cat import load_library
from costeer.errors import PlannerTimeout
from costeer.symbolic import GroundedAction, NameTable, plan, render
from costeer.symbolic.fast_downward import search, search_binary, translate
from costeer.world import load_world, parse_formula

TABLE_II = {
    1: ["_microwave.open(lab_microwave, edan_arm)",
        "_container.grasp(lab_table, red_mug, edan_arm)",
        "_microwave.place(lab_microwave, red_mug, edan_arm)"],
    2: ["_microwave.open(lab_microwave, edan_arm)",
        "_container.grasp(lab_microwave, red_mug, edan_arm)",
        "_table.place(lab_table, red_mug, edan_arm)"],
    3: ["_microwave.open(lab_microwave, edan_arm)"],
}


@pytest.fixture(scope="module")
def library(cats_dir):
    return load_library(cats_dir)


@pytest.mark.parametrize("demo", [1, 2, 3])
def test_demos_give_the_sequences_of_table_ii(demo, kitchen, library) -> None:
    world = load_world(kitchen / f"demo{demo}.yaml")
    result = plan(library, world)
    assert result.found
    assert [str(s) for s in result.steps] == TABLE_II[demo]
    assert result.timings.search_s > 0 and result.timings.total_s >= result.timings.search_s


def test_plans_for_other_goals_from_the_same_library(kitchen, library) -> None:
    world = load_world(kitchen / "demo1.yaml")
    goal = parse_formula("(and (on red_mug lab_microwave) (enclosed lab_microwave))")
    steps = [s.action for s in plan(library, world, goal).steps]
    assert steps == ["_microwave.open", "_container.grasp", "_microwave.place",
                     "_microwave.close"]
    held = plan(library, world, parse_formula("(grasped red_mug edan_arm)"))
    assert [s.action for s in held.steps] == ["_container.grasp"]
    done = plan(library, world, parse_formula("(on red_mug lab_table)"))
    assert done.found and done.steps == () and "already holds" in done.reason


def test_no_plan_names_the_goal_literal_no_action_can_add(kitchen, library) -> None:
    world = load_world(kitchen / "demo1.yaml")
    result = plan(library, world, parse_formula("(grasped lab_table edan_arm)"))
    assert not result.found
    assert "no action of the library can add (grasped lab_table edan_arm)" in result.reason


def test_no_plan_when_the_search_space_is_exhausted(kitchen, library) -> None:
    world = load_world(kitchen / "demo1.yaml")
    # Every action that could open the microwave is excluded: the search exhausts.
    result = plan(library, world,
                  exclude=[GroundedAction("_microwave.open", ("lab_microwave", "edan_arm"))])
    assert not result.found and "exhausted" in result.reason


def test_excluding_a_grounding_makes_the_planner_use_another(kitchen, library) -> None:
    from costeer.world import parse_world

    text = (kitchen / "demo1.yaml").read_text()
    text = text.replace("  red_mug:\n", "  blue_mug:\n    class: _mug\n"
                        "    pose: {xyz: [0.6, 0.0, 0.72], rpy: [0, 0, 0]}\n  red_mug:\n")
    text = text.replace("  - (on red_mug lab_table)",
                        "  - (on red_mug lab_table)\n  - (on blue_mug lab_table)")
    world = parse_world(text, "two_mugs.yaml")
    goal = parse_formula("(grasped red_mug edan_arm)")
    assert plan(library, world, goal).steps[0].args[0] == "lab_table"
    # Forbid grasping it from the table: then no plan (only the table holds it).
    r = plan(library, world, goal,
             exclude=[GroundedAction("_container.grasp", ("lab_table", "red_mug", "edan_arm"))])
    assert not r.found


@settings(max_examples=100, deadline=None)
@given(st.lists(st.text(alphabet="_.-aAbBzZ09?", min_size=1, max_size=8), min_size=1,
                max_size=20, unique=True))
def test_name_mangling_is_reversible(names: list[str]) -> None:
    table = NameTable()
    tokens = [table.encode("o", n) for n in names]
    assert len(set(tokens)) == len(names)
    for n, t in zip(names, tokens, strict=True):
        assert t == t.lower() and t[0].isalpha()
        assert table.decode(t) == n and table.decode(t.upper()) == n


def test_rendered_pddl_is_a_value_that_can_be_saved(kitchen, library, tmp_path) -> None:
    world = load_world(kitchen / "demo1.yaml")
    task = render(library, world, world.goal)
    assert "(:action a-microwave-open" in task.domain
    assert "o-red-mug - t-mug" in task.problem
    d, p = task.save(str(tmp_path))
    assert Path(d).read_text() == task.domain and Path(p).read_text() == task.problem


def _children_running(binary: Path) -> list[int]:
    pids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                cmd = Path(f"/proc/{entry}/cmdline").read_bytes()
            except OSError:
                continue
            if str(binary).encode() in cmd:
                pids.append(int(entry))
    return pids


def test_timeout_kills_the_search_and_leaves_no_child(kitchen, library) -> None:
    world = load_world(kitchen / "demo1.yaml")
    task = render(library, world, world.goal)
    sas, _ = translate(task.domain, task.problem)
    assert sas is not None
    with pytest.raises(PlannerTimeout, match="timed out"):
        search(sas, timeout_s=1e-4)
    assert _children_running(search_binary()) == []


_DOORS = """\
classes: {_object: null, _manipulator: _object, _door: _object, _lock: _object, _key: _object,
          _tool: _object}
instances:
  arm: {class: _manipulator, robot: panda_wheelchair}
  door1: {class: _door}
  lock1: {class: _lock}
  key1: {class: _key}
  crowbar: {class: _tool}
{extra}
init:
  - (part lock1 door1)
  - (fits key1 lock1)
{extra_init}
goal: (open door1)
"""


def _doors(tmp_path, action: str, n_extra: int):
    from costeer.cat import CatLibrary, parse_cat
    from costeer.world import parse_world

    extra = "\n".join(f"  key{i}: {{class: _key}}\n  lock{i}: {{class: _lock}}"
                      for i in range(2, 2 + n_extra))
    extra_init = "\n".join(f"  - (fits key{i} lock{i})" for i in range(2, 2 + n_extra))
    world = parse_world(_DOORS.replace("{extra}", extra).replace("{extra_init}", extra_init))
    lib = CatLibrary.of([parse_cat(action, "_door.open")])
    return world, lib


def test_pruning_widens_until_the_linked_object_is_included(tmp_path) -> None:
    action = ("(?d - _door ?l - _lock ?k - _key ?r - _manipulator)\n@precondition\n"
              "(and (part ?l ?d) (fits ?k ?l))\n@block.b\n"
              'operation(r, "move_fingers", r)\neffect = (and (open ?d))\n')
    world, lib = _doors(tmp_path, action, 30)
    pruned = plan(lib, world)
    assert [str(s) for s in pruned.steps] == ["_door.open(door1, lock1, key1, arm)"]
    assert pruned.attempts == 2 and pruned.objects < len(world.instances)
    full = plan(lib, world, prune=False)
    assert full.steps == pruned.steps and full.objects == len(world.instances)


def test_pruning_falls_back_to_the_full_task(tmp_path) -> None:
    # The tool appears in no initial fact, so no pruned task contains it.
    action = ("(?d - _door ?t - _tool ?r - _manipulator)\n@precondition\n"
              "(and (not (open ?d)))\n@block.b\n"
              'operation(r, "move_fingers", r)\neffect = (and (open ?d))\n')
    world, lib = _doors(tmp_path, action, 5)
    result = plan(lib, world)
    assert [str(s) for s in result.steps] == ["_door.open(door1, crowbar, arm)"]
    assert result.objects == len(world.instances) and result.attempts >= 2


def test_disjunctive_goals_plan_with_an_axiom_capable_search(kitchen, library) -> None:
    world = load_world(kitchen / "demo1.yaml")
    either = plan(library, world,
                  parse_formula("(or (on red_mug lab_microwave) (grasped red_mug edan_arm))"))
    assert [str(s) for s in either.steps] == ["_container.grasp(lab_table, red_mug, edan_arm)"]
    implied = plan(library, world,
                   parse_formula("(imply (enclosed lab_microwave) (grasped red_mug edan_arm))"))
    assert len(implied.steps) == 1 and implied.found


def test_excluding_a_grounding_over_pruned_objects_does_not_break_the_task(kitchen,
                                                                          library) -> None:
    from costeer.world import parse_world

    text = (kitchen / "demo1.yaml").read_text().replace(
        "  red_mug:\n", "  far_mug:\n    class: _mug\n"
        "    pose: {xyz: [0.6, 0.0, 0.72], rpy: [0, 0, 0]}\n  red_mug:\n").replace(
        "  - (on red_mug lab_table)", "  - (on red_mug lab_table)\n  - (on far_mug lab_table)")
    world = parse_world(text, "two_mugs.yaml")
    goal = parse_formula("(not (enclosed lab_microwave))")
    # far_mug is pruned from the task of this goal; excluding a grasp of it is harmless.
    r = plan(library, world, goal,
             exclude=[GroundedAction("_container.grasp", ("lab_table", "far_mug", "edan_arm"))])
    assert [str(s) for s in r.steps] == ["_microwave.open(lab_microwave, edan_arm)"]
