"""SCT generation: one state per operation, grounded targets, block effects, primitives,
grounding errors and the exports."""

from __future__ import annotations

import json

import numpy as np
import pytest

from costeer.cat import CatLibrary, load_library, parse_cat
from costeer.errors import CatError, GroundingError
from costeer.sct import generate, to_dict, to_dot, to_mermaid
from costeer.sct.export import from_dict
from costeer.symbolic import GroundedAction, plan
from costeer.world import Atom, WorldState, load_world


@pytest.fixture(scope="module")
def library(cats_dir):
    return load_library(cats_dir)


@pytest.fixture(scope="module")
def demo1(kitchen):
    return load_world(kitchen / "demo1.yaml")


@pytest.fixture(scope="module")
def sct1(library, demo1):
    return generate(plan(library, demo1).steps, library, demo1, goal=demo1.goal)


def test_one_state_per_operation_in_plan_order(sct1, library) -> None:
    expected = []
    for step in sct1.plan:
        for block in library.action(step.action).blocks:
            expected += [(step.action, block.name, op.type) for op in block.operations]
    assert [(s.action, s.block, s.operation) for s in sct1.states] == expected
    assert [s.index for s in sct1.states] == list(range(len(sct1.states)))


def test_block_effects_sit_on_the_last_state_and_replay_to_the_goal(sct1, demo1) -> None:
    state = WorldState.initial(demo1)
    for b in sct1.blocks:
        assert sct1.states[b.last].block_effect == b.effect
        assert all(not s.block_effect for s in sct1.states[b.first:b.last])
        state = state.apply(b.effect)
    assert state.satisfies(demo1.goal)
    assert Atom("free", ("edan_arm",)) in state.facts


def test_targets_are_grounded_to_poses_fingers_and_values(sct1, demo1) -> None:
    push = sct1.states[4]
    assert push.operation == "reach_position" and push.constraint.kind == "line"
    assert push.transition.force is not None
    assert push.transition.force.value_n == demo1.instance("lab_microwave").properties[
        "open_button_force"]
    frame = push.target.frame
    assert frame is not None and frame.anchor == "lab_microwave"
    mw = demo1.instance("lab_microwave")
    assert frame.pose_world is not None
    expected = mw.pose @ mw.frames["button_contact"].offset
    assert frame.pose_world.isclose(expected, 1e-12, 1e-9)
    assert push.motion_ref is not None and push.motion_ref.link == "panda_hand"
    assert np.allclose(push.motion_ref.offset.translation_m, [0, 0, 0.105])
    cone = sct1.states[3]
    assert cone.constraint.kind == "cone" and cone.constraint.params["half_angle_rad"] > 0
    fingers = sct1.states[0]
    assert fingers.operation == "move_fingers" and fingers.target.fingers == (0.04, 0.04)
    assert fingers.motion_ref is None and fingers.robot == "edan_arm"
    lift = next(s for s in sct1.states if s.operation == "local_axis_motion"
                and s.action == "_container.grasp")
    assert lift.transition.kind == "displacement" and lift.transition.threshold == 0.06


def test_targets_follow_the_world_state_they_are_generated_from(library, demo1) -> None:
    from costeer.geometry import Pose

    moved = WorldState.initial(demo1).with_pose("red_mug", Pose.from_xyz_rpy([0.5, 0.1, 0.72]))
    steps = [GroundedAction("_container.grasp", ("lab_table", "red_mug", "edan_arm"))]
    sct = generate(steps, library, demo1, moved)
    pre = sct.states[1].target.frame
    assert pre is not None and pre.pose_world is not None
    assert np.allclose(pre.pose_world.translation_m, [0.5 - 0.20, 0.1, 0.77], atol=1e-3)


def test_a_missing_name_reports_action_block_operation_and_valid_names(demo1) -> None:
    text = (
        "(?micro - _microwave ?rob - _manipulator)\n@precondition\n(and (free ?rob))\n"
        "@sets\nuse micro.sets.open[rob] as rmset\n@block.push\n"
        'operation(rmset.fingertip, "reach_position", micro.frames.buton_contact)\n'
    )
    lib = CatLibrary.of([parse_cat(text, "_microwave.poke", "poke.cat")])
    with pytest.raises(GroundingError) as info:
        generate([GroundedAction("_microwave.poke", ("lab_microwave", "edan_arm"))], lib, demo1)
    msg = str(info.value)
    for part in ["poke.cat:7:46", "_microwave.poke(lab_microwave, edan_arm)", "block 'push'",
                 "operation 1 ('reach_position')", "'buton_contact'",
                 "did you mean 'button_contact'", "button_approach", "valid frames:"]:
        assert part in msg, msg


@pytest.mark.parametrize(
    ("ref", "words"),
    [
        ("micro.mass_kgg", ["no property of 'lab_microwave' named 'mass_kgg'",
                            "valid attributes:", "frames"]),
        ("micro.sets.opn[rob].fingertip", ["no set of 'lab_microwave' named 'opn'",
                                           "did you mean 'open'", "valid sets:"]),
        ("micro.sets.open[robo].fingertip", ["no parameter named 'robo'", "valid parameters:"]),
        ("micro.sets.open[rob].fingertp", ["named 'fingertp'", "valid entries:"]),
    ],
)
def test_every_missing_name_is_said_in_plain_words(demo1, ref, words) -> None:
    text = (
        "(?micro - _microwave ?rob - _manipulator)\n@precondition\n(and (free ?rob))\n"
        "@block.push\n"
        f'operation(rob.frames.hand, "reach_position", {ref})\n'
    )
    lib = CatLibrary.of([parse_cat(text, "_microwave.poke", "poke.cat")])
    with pytest.raises(GroundingError) as info:
        generate([GroundedAction("_microwave.poke", ("lab_microwave", "edan_arm"))], lib, demo1)
    msg = str(info.value)
    assert "nameds" not in msg and "s:" in msg, msg
    for part in words:
        assert part in msg, msg


@pytest.mark.parametrize(
    ("op", "words"),
    [
        ('operation(rmset.fingertip, "local_axis_motion", micro.frames.button_contact, '
         'axis = "z")', ["threshold", "required"]),
        ('operation(rmset.fingertip, "reach_position", micro.frames.button_contact, '
         'use_constraint = "tube")', ["tube", "valid values"]),
        ('operation(rob, "move_fingers", micro.frames.button_contact)', ["fingers"]),
        ('operation(rmset.fingertip, "reach_position", micro.frames.button_contact, '
         'end_effector_force = {axis: "w", value: 3})', ["end_effector_force", "axis"]),
        ('operation(rmset.fingertip, "reach_position", micro.frames.button_contact, '
         'use_constraint = "line", shortfall = -0.02)', ["shortfall", ">= 0", "-0.02"]),
        ('operation(rmset.fingertip, "reach_position", micro.frames.button_contact, '
         'shortfall = 0.02)', ["shortfall", "on a line", "'none'"]),
    ],
)
def test_primitives_check_their_keywords(demo1, op: str, words: list[str]) -> None:
    text = ("(?micro - _microwave ?rob - _manipulator)\n@precondition\n(and (free ?rob))\n"
            "@sets\nuse micro.sets.open[rob] as rmset\n@block.b\n" + op + "\n")
    lib = CatLibrary.of([parse_cat(text, "_microwave.poke", "poke.cat")])
    with pytest.raises(CatError) as info:
        generate([GroundedAction("_microwave.poke", ("lab_microwave", "edan_arm"))], lib, demo1)
    for w in words:
        assert w in str(info.value), str(info.value)


def test_json_round_trip_and_diagrams(sct1) -> None:
    data = to_dict(sct1)
    assert data["schema"] == "costeer.sct/1"
    assert json.loads(json.dumps(data)) == data
    assert to_dict(from_dict(data)) == data
    dot = to_dot(sct1)
    assert dot.startswith("digraph sct") and dot.count("->") == len(sct1.states)
    assert "force z >= 4 N" in dot
    mermaid = to_mermaid(sct1)
    assert mermaid.startswith("stateDiagram-v2")
    assert mermaid.count("-->") == len(sct1.states) + 1
