"""Scene building from world files: the demos run, bad input says what is wrong."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from costeer.errors import RobotError, WorldError
from costeer.robot import Robot
from costeer.sim import Simulation, build_scene, open_world
from costeer.world import load_world

from .motions import LIBRARY


@pytest.mark.parametrize("name", ["demo1.yaml", "demo2.yaml", "demo3.yaml"])
def test_each_demo_world_runs(name):
    sim = open_world(LIBRARY / name)
    assert isinstance(sim.robot(), Robot)
    start = sim.truth.object_pose("red_mug")
    sim.step(1.0)
    assert np.linalg.norm(sim.truth.object_pose("red_mug").translation_m
                          - start.translation_m) < 2e-3
    assert sim.truth.latched("lab_microwave")
    assert not sim.truth.in_contact("edan_arm", "lab_microwave")
    surface = "lab_microwave" if name == "demo2.yaml" else "lab_table"
    assert sim.truth.is_on("red_mug", surface)


def test_every_world_frame_is_a_site_and_links_are_frames(demo1):
    scene = build_scene(demo1)
    for name in ("lab_microwave/button_contact", "red_mug/grasp/edan_arm/pre_grasp",
                 "lab_microwave/open/edan_arm/fingertip", "edan_arm/hand"):
        assert scene.model.site(name).id >= 0
    assert scene.frames["edan_arm/panda_hand"].robot == "edan_arm"
    assert scene.frames["lab_microwave/open/edan_arm/fingertip"].robot == "edan_arm"
    assert scene.frames["lab_microwave/button_contact"].robot is None
    with pytest.raises(WorldError, match="did you mean 'lab_microwave/button_contact'"):
        scene.frame("lab_microwave/button_contactt")


def test_fingertip_frame_is_on_the_hand(demo1):
    sim = Simulation(build_scene(demo1))
    hand = sim.frame_pose("edan_arm/panda_hand")
    tip = sim.frame_pose("lab_microwave/open/edan_arm/fingertip")
    np.testing.assert_allclose(tip.translation_m, hand.transform_point([0, 0, 0.105]), atol=1e-9)


def test_a_class_without_a_template_is_an_error_naming_the_known_templates(demo1):
    classes = {**demo1.classes, "_toaster": "_object"}
    mug = replace(demo1.instances["red_mug"], class_name="_toaster")
    world = replace(demo1, classes=classes, instances={**demo1.instances, "red_mug": mug})
    known = "_bottle, _microwave, _mug, _table"
    with pytest.raises(WorldError, match=rf"'_toaster'.*valid templates: {known}"):
        build_scene(world)


def test_a_subclass_uses_its_ancestors_template(demo1):
    classes = {**demo1.classes, "_cup": "_mug"}
    mug = replace(demo1.instances["red_mug"], class_name="_cup")
    world = replace(demo1, classes=classes, instances={**demo1.instances, "red_mug": mug})
    assert build_scene(world).objects["red_mug"].model == "_mug"


def test_a_bad_property_names_the_key(demo1):
    mug = demo1.instances["red_mug"]
    mug = replace(mug, properties={**mug.properties, "mass": "heavy"})
    world = replace(demo1, instances={**demo1.instances, "red_mug": mug})
    with pytest.raises(WorldError, match=r"'red_mug'.*'mass'"):
        build_scene(world)


def test_an_unknown_robot_model_lists_the_valid_ones(demo1):
    arm = replace(demo1.instances["edan_arm"], robot="panda_wheelchiar")
    world = replace(demo1, instances={**demo1.instances, "edan_arm": arm})
    with pytest.raises(RobotError, match="did you mean 'panda_wheelchair'"):
        build_scene(world)


def test_the_jaco_runs_in_the_same_kitchen(demo1):
    arm = replace(demo1.instances["edan_arm"], robot="jaco_wheelchair",
                  frames={"hand": replace(demo1.instances["edan_arm"].frames["hand"],
                                          link="j2s6s200_end_effector")})
    world = replace(demo1, instances={**demo1.instances, "edan_arm": arm})
    # The kitchen's set frames name the Panda's hand link: a Jaco world must name its own.
    with pytest.raises(WorldError, match="has no link 'panda_hand'"):
        build_scene(world)
    instances = dict(world.instances)
    instances["lab_microwave"] = replace(instances["lab_microwave"], sets={})
    sim = Simulation(build_scene(replace(world, instances=instances)))
    robot = sim.robot()
    assert robot.info.model == "jaco_wheelchair" and len(robot.info.joint_names) == 6
    q0 = robot.state().q
    sim.step(1.0)
    assert np.max(np.abs(robot.state().q - q0)) < 5e-3
    robot.command_fingers([0.8, 0.8])
    sim.step(1.5)
    assert np.all(robot.state().fingers > 0.5)


def test_world_file_with_jaco_loads_from_disk(tmp_path):
    text = (LIBRARY / "demo3.yaml").read_text().replace("panda_wheelchair", "jaco_wheelchair")
    text = text.replace("link: panda_hand", "link: j2s6s200_end_effector")
    path = tmp_path / "jaco.yaml"
    path.write_text(text)
    sim = open_world(load_world(path))
    sim.step(0.2)
    assert sim.robot().info.hand_frame == "edan_arm/j2s6s200_end_effector"
