"""walk_to: the operation type parses, validates and generates its SCT state; the humanoid
kitchen world plans with Fast Downward; its terrain comes from the templates."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.errors import CatError
from costeer.pipeline import load_inputs, plan_task


@pytest.fixture(scope="module")
def humanoid(kitchen, cats_dir):
    return load_inputs(kitchen / "humanoid" / "demo1.yaml", cats_dir)


def test_the_kitchen_task_plans_walk_then_reach(humanoid) -> None:
    world, library, warnings = humanoid
    assert warnings == []
    assert "_container.grasp" not in library.actions  # an arm's action: no _manipulator here
    task = plan_task(world, library)
    assert [str(s) for s in task.sct.plan] == ["_table.walk_to(kitchen_table, g1)",
                                                "_container.reach(kitchen_table, red_mug, g1)"]
    walk = task.sct.states[0]
    assert walk.operation == "walk_to" and walk.motion_ref is None
    assert walk.mapping.kind == "walk_goal" and walk.transition.kind == "stance_reached"
    assert walk.transition.tolerance_m == pytest.approx(0.05)
    # the table template's stance frame: on the floor, 0.30 m before the front edge
    table = world.instance("kitchen_table")
    front = table.pose.translation_m[0] - 0.60 / 2
    assert walk.target.frame.pose_world.translation_m == pytest.approx([front - 0.30, 0, 0])
    reach = task.sct.states[2]
    assert reach.motion_ref.link == "right_wrist_yaw_link"
    mug = world.instance("red_mug").pose.translation_m
    at_mug = mug + np.array([-0.05, 0, 0.05])
    assert reach.target.frame.pose_world.translation_m == pytest.approx(at_mug)


def test_the_stance_frame_moves_with_the_table(humanoid) -> None:
    from costeer.geometry import Pose

    world, library, _ = humanoid
    moved = world.with_instance_pose("kitchen_table", Pose.from_xyz_rpy([2.5, 0.3, 0.0]))
    sct = plan_task(moved, library).sct
    assert sct.states[0].target.frame.pose_world.translation_m == pytest.approx([2.5 - 0.6, 0.3, 0])


def _generate(world, library, text: str):
    from costeer.cat import CatLibrary, parse_cat
    from costeer.sct import generate
    from costeer.symbolic import plan

    action = parse_cat(text, "_table.walk_to")
    lib = CatLibrary({**library.actions, action.name: action}, library.source)
    return generate(plan(lib, world).steps, lib, world, goal=world.goal)


WALK = """(?table - _table ?rob - _humanoid)
@precondition
(and (not (at ?rob ?table)))
@block.walk
operation({ref}, "walk_to", table.frames.stance_front{kw})
effect = (and (at ?rob ?table))
"""


def test_walk_to_moves_the_robot_not_a_frame_and_checks_max_steps(humanoid) -> None:
    world, library, _ = humanoid
    with pytest.raises(CatError, match="the robot itself"):
        _generate(world, library, WALK.format(ref="rob.frames.right_palm", kw=""))
    with pytest.raises(CatError, match="max_steps must be a whole number"):
        _generate(world, library, WALK.format(ref="rob", kw=", max_steps = 2.5"))
    sct = _generate(world, library, WALK.format(ref="rob", kw=", max_steps = 4, speed = 0.2"))
    assert sct.states[0].transition.threshold == 4 and sct.states[0].mapping.speed_mps == 0.2


def test_the_terrain_is_the_floor_before_the_table(humanoid) -> None:
    from costeer.humanoid.world_terrain import FLOOR_MARGIN_M, terrain_of_world

    world, _, _ = humanoid
    terrain = terrain_of_world(world)
    names = {o.name for o in terrain.obstacles}
    assert {"kitchen_table_top", "kitchen_table_leg0"} <= names
    front = min(o.centre_m[0] - o.size_m[0] / 2 for o in terrain.obstacles)
    assert front == pytest.approx(2.2 - 0.3)
    (floor,) = terrain.patches
    assert np.max(np.asarray(floor.vertices_xy_m)[:, 0]) == pytest.approx(front - FLOOR_MARGIN_M)
    top = next(o for o in terrain.obstacles if o.name == "kitchen_table_top")
    assert top.centre_m[2] + top.size_m[2] / 2 == pytest.approx(0.75)
    assert any(p.name.startswith("red_mug") for p in terrain.props)
    assert not any(o.name.startswith("red_mug") for o in terrain.obstacles)


def test_an_arm_world_does_not_get_the_humanoid_actions(kitchen, cats_dir) -> None:
    _world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    assert "_table.walk_to" not in library.actions and "_container.grasp" in library.actions
