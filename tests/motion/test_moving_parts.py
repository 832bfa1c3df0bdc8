"""The check puts doors and drawers where the plan's motions leave them (issue 10, item 4).

A hand that holds a handle carries the joint along (``costeer.motion.parts``); an effect
whose fact the joints contradict puts them where the template's rule has them; a mug in a
drawer rides along. The CAT copies with other swing and pull amounts are written to a
temporary folder; the shipped CATs and worlds are not changed.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from costeer.execution import SafetyLimits
from costeer.geometry import Pose
from costeer.motion.feasibility import check_sct
from costeer.motion.parts import MovingParts
from costeer.objects.shapes import link_poses
from costeer.pipeline import load_inputs, plan_task
from costeer.robot import robot_spec
from costeer.world import Atom
from costeer.world.facts import Literal

KITCHEN = Path(__file__).resolve().parents[2] / "library" / "kitchen"
WORKSPACE = SafetyLimits.for_robot(robot_spec("panda_wheelchair")).workspace


def _cats(tmp_path: Path, cat: str, old: str, new: str) -> Path:
    folder = tmp_path / "cats"
    shutil.copytree(KITCHEN / "cats", folder)
    path = folder / cat
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    return folder


def _check(world_name: str, cats: Path):  # type: ignore[no-untyped-def]
    world, library, _ = load_inputs(KITCHEN / world_name, cats)
    task = plan_task(world, library)
    return task, check_sct(task.sct, world, workspace=WORKSPACE)


def _joint(check, instance: str, joint: str) -> float:  # type: ignore[no-untyped-def]
    return next(v for i, j, v in check.parts if (i, j) == (instance, joint))


def _after(task, report, block: str) -> list:  # type: ignore[no-untyped-def]
    """The checked states after the last state of ``block`` (a block name of the SCT)."""
    last = max(s.index for s in task.sct.states if s.block == block)
    return [c for c in report.states if c.index > last and c.parts]


@pytest.mark.slow
def test_a_door_swung_further_is_checked_where_the_swing_leaves_it(tmp_path):
    # the template's fact rule puts an opened door at 1.35 rad; this swing turns it 1.1 rad
    cats = _cats(tmp_path, "_cupboard.open.cat", "threshold = 1.35,", "threshold = 1.1,")
    task, report = _check("cupboard.yaml", cats)
    swing = next(s for s in task.sct.states if s.operation == "rotate_about")
    # (whether the shelf is still reachable past a door 6 deg less open is not the point)
    assert report.failure is None or report.failure.index > swing.index + 1, report.failure
    assert _joint(report.states[swing.index], "cupboard", "door_hinge") == 0.0  # shut before
    later = _after(task, report, swing.block)
    assert later
    for c in later:
        assert _joint(c, "cupboard", "door_hinge") == pytest.approx(1.1, abs=0.02)


@pytest.mark.slow
def test_a_drawer_pulled_short_is_where_the_mug_cannot_go_and_the_check_says_so(tmp_path):
    # pulled 0.10 m instead of 0.17: the place pose (0.26 m out) is in the drawer's face.
    # The run stops there too: target_blocked in state 12, the carried mug against
    # drawers/face (costeer run --no-recover with these CATs).
    cats = _cats(tmp_path, "_drawer_unit.open.cat", "threshold = 0.17, speed",
                 "threshold = 0.10, speed")
    task, report = _check("drawer.yaml", cats)
    assert not report.ok
    failure = report.failure
    assert task.sct.states[failure.index].grounded_action.startswith("_drawer_unit.place")
    assert "drawers/face" in failure.reason
    assert _joint(failure, "drawers", "drawer_slide") == pytest.approx(0.10, abs=0.005)


def _drawer_world():  # type: ignore[no-untyped-def]
    world, _library, _ = load_inputs(KITCHEN / "drawer.yaml", KITCHEN / "cats")
    return world


def test_an_effect_moves_only_joints_that_contradict_its_fact():
    parts = MovingParts(_drawer_world())
    assert parts.joints["drawers"]["drawer_slide"] == 0.0
    opened = Atom("open", ("drawers",))
    # a hand pulled the drawer 0.12 m: (open drawers) holds already, the effect keeps it
    T_unit = parts.pose("drawers")
    p0 = T_unit.translation_m + np.array([0.0, 0.0, 0.16])
    assert parts.carry("drawers", "drawer", p0, p0 + 0.12 * (T_unit.rotation @ [1.0, 0.0, 0.0]))
    assert parts.apply([Literal(opened, True)]) == {}
    assert parts.joints["drawers"]["drawer_slide"] == pytest.approx(0.12)
    # an effect that shuts it where the joints say open: the rule's if_false (0)
    assert parts.apply([Literal(opened, False)])
    assert parts.joints["drawers"]["drawer_slide"] == 0.0


def test_a_slide_follows_the_hand_along_its_axis_within_its_range():
    world = _drawer_world()
    parts = MovingParts(world)
    T_unit = world.instances["drawers"].pose
    out = T_unit.rotation @ [1.0, 0.0, 0.0]  # the drawer slides along the unit's +X
    p0 = T_unit.translation_m + np.array([0.0, 0.0, 0.16])
    parts.carry("drawers", "drawer", p0, p0 + 0.13 * out + np.array([0.0, 0.01, 0.0]))
    assert parts.joints["drawers"]["drawer_slide"] == pytest.approx(0.13, abs=1e-3)
    parts.carry("drawers", "drawer", p0, p0 + 5.0 * out)  # far beyond the travel: the stop
    travel = parts.models["drawers"].joint("drawer_slide").range[1]
    assert parts.joints["drawers"]["drawer_slide"] == pytest.approx(
        min(float(travel), 0.13 + 5.0))


def test_a_mug_in_the_drawer_rides_in_when_it_is_pushed_shut():
    world = _drawer_world()
    parts = MovingParts(world)
    opened = Atom("open", ("drawers",))
    parts.apply([Literal(opened, True)])
    slide = parts.joints["drawers"]["drawer_slide"]
    assert slide > 0.05
    T_unit = world.instances["drawers"].pose
    model = parts.models["drawers"]
    floor = model.supports[0]
    T_drawer = link_poses(model, T_unit, parts.joints["drawers"])[floor.link]
    x_mid = sum(float(v) for v in floor.x_m) / 2
    T_mug = T_drawer @ Pose.from_xyz_rpy([x_mid, 0.0, float(floor.z_m) + 0.005])
    T_table_mug = Pose.from_xyz_rpy([0.6, -0.4, 0.72])
    moved = parts.apply([Literal(opened, False)])
    riders = parts.riders(moved, {"red_mug": T_mug, "blue_mug": T_table_mug})
    assert set(riders) == {"red_mug"}  # the one on the table stays
    shift = T_unit.inverse().transform_point(riders["red_mug"].translation_m) - \
        T_unit.inverse().transform_point(T_mug.translation_m)
    assert shift == pytest.approx([-slide, 0.0, 0.0], abs=1e-6)
    assert math.isclose(riders["red_mug"].translation_m[2], T_mug.translation_m[2])
