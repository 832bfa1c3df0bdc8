"""Goals without a plan answer "no plan" (exit 3) with a reason in a scene of many objects,
and goals that need those objects still get their plan (the proof is sound)."""

from __future__ import annotations

from pathlib import Path

import pytest

from costeer.cat import load_library
from costeer.cli import main
from costeer.symbolic import plan, render
from costeer.world import parse_formula, parse_world

DISTRACTORS = 15
HELD_AND_FREE = "(and (grasped red_mug edan_arm) (free edan_arm))"
NOWHERE = ("(and (not (on red_mug lab_table)) (not (on red_mug lab_microwave)) "
           "(not (grasped red_mug edan_arm)))")


def _many_mugs(kitchen: Path) -> str:
    """Demo 1 with 15 more mugs on the table (a search of the full task takes minutes)."""
    text = (kitchen / "demo1.yaml").read_text()
    mugs = "".join(f"  mug_{i:02d}:\n    class: _mug\n    pose: {{xyz: [{0.55 + 0.09 * (i % 5):.2f}"
                   f", {0.10 + 0.09 * (i // 5):.2f}, 0.72], rpy: [0, 0, 0]}}\n"
                   for i in range(DISTRACTORS))
    init = "".join(f"  - (on mug_{i:02d} lab_table)\n" for i in range(DISTRACTORS))
    return text.replace("\ninit:\n", "\n" + mugs + "\ninit:\n" + init)


@pytest.fixture(scope="module")
def library(cats_dir):
    return load_library(cats_dir)


@pytest.fixture(scope="module")
def many(kitchen, tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("worlds") / "many_mugs.yaml"
    path.write_text(_many_mugs(kitchen))
    return path


@pytest.mark.parametrize(("goal", "why"), [
    (HELD_AND_FREE, "(grasped red_mug edan_arm) and (free edan_arm) can never hold together"),
    (NOWHERE, f"the other {DISTRACTORS} objects cannot help"),
])
def test_no_plan_with_distractors_exits_3_with_the_reason(capsys, many, cats_dir, goal,
                                                          why) -> None:
    code = main(["plan", "--world", str(many), "--cats", str(cats_dir), "--goal", goal])
    out, err = capsys.readouterr()
    assert code == 3, out + err
    lines = (out + err).strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("no plan for") and why in lines[0]


def test_plans_that_need_a_distractor_are_still_found(many, library) -> None:
    world = parse_world(many.read_text(), str(many))
    # The hand must hold something while the mug is shut in the microwave: another mug.
    busy = plan(library, world, parse_formula(
        "(and (on red_mug lab_microwave) (enclosed lab_microwave) (not (free edan_arm)))"))
    assert busy.found and busy.steps[-1].action == "_container.grasp"
    assert busy.steps[-1].args[1].startswith("mug_")
    both = plan(library, world, parse_formula(
        "(and (on red_mug lab_microwave) (on mug_07 lab_microwave))"))
    assert both.found and {"red_mug", "mug_07"} <= {a for s in both.steps for a in s.args}


def test_the_rendered_effects_drop_what_the_precondition_already_requires(kitchen,
                                                                         library) -> None:
    world = parse_world((kitchen / "demo1.yaml").read_text())
    goal = parse_formula(HELD_AND_FREE)
    close = render(library, world, goal).domain.split("(:action a-microwave-close")[1]
    effect = close.split(":effect")[1].split("(:action")[0]
    assert "(p-enclosed ?micro)" in effect and "p-free" not in effect  # free stays free
    raw = render(library, world, goal, simplify=False).domain.split(
        "(:action a-microwave-close")[1]
    assert "p-free" in raw.split(":effect")[1].split("(:action")[0]
