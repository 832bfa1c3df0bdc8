"""The station over the link draws the robot from ``ROBOT_STATE`` in a kinematic copy of the
scene; an object the SCT says is grasped rides on the hand there, and stays where it is put
down (:class:`~costeer.ui.remote_link.RobotMirror`, :func:`held_objects`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.ui.remote_link import RobotMirror, grasped_by, held_objects


@pytest.fixture(scope="module")
def scene(kitchen: Path, cats_dir: Path):
    from costeer.pipeline import load_inputs, plan_task
    from costeer.sim import Simulation, build_scene

    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    task = plan_task(world, library, world.goal)
    assert task.found and task.sct is not None
    return Simulation(build_scene(world)), task.sct


def _state(sim, q: np.ndarray) -> t.robot_state_t:
    desc = next(iter(sim.scene.robots.values())).description
    msg = t.robot_state_t()
    msg.num_joints = len(desc.arm_joints)
    msg.joint_names = list(desc.arm_joints)
    msg.q_rad = [float(v) for v in q]
    msg.gripper_m = 0.02
    return msg


def _mirror(sim) -> RobotMirror:
    instance = next(iter(sim.scene.robots))
    return RobotMirror(sim, instance, sim.robot(instance).info.hand_frame)


def test_held_objects_follow_the_grasp_and_release_effects(scene) -> None:
    _sim, sct = scene
    held = [held_objects(sct, left) for left in range(len(sct.states) + 1)]
    assert held[0] == frozenset() and held[-1] == frozenset()  # demo 1 puts the mug down
    carrying = [i for i, h in enumerate(held) if h == {"red_mug"}]
    assert carrying and carrying == list(range(carrying[0], carrying[-1] + 1))


def test_a_grasped_object_rides_on_the_hand_and_stays_where_it_is_put(scene) -> None:
    sim, _sct = scene
    mirror = _mirror(sim)
    hand = mirror.hand_frame
    desc = next(iter(sim.scene.robots.values())).description
    home = np.array(desc.home, float)
    moved = home + np.array([0.3, -0.2, 0.1, 0.2, 0.0, 0.1, 0.0])[:len(home)]
    mirror.show(_state(sim, home))
    T_mug_start = sim.body_pose("red_mug")
    mirror.show(_state(sim, home), {"red_mug"})  # grasped here
    T_hand_mug = sim.frame_pose(hand).inverse() @ sim.body_pose("red_mug")
    assert np.allclose(sim.body_pose("red_mug").translation_m, T_mug_start.translation_m)
    mirror.show(_state(sim, moved), {"red_mug"})  # carried
    T_now = sim.frame_pose(hand).inverse() @ sim.body_pose("red_mug")
    assert np.allclose(T_now.translation_m, T_hand_mug.translation_m, atol=1e-6)
    assert np.allclose(np.abs(T_now.quat_wxyz @ T_hand_mug.quat_wxyz), 1.0, atol=1e-6)
    p_put = sim.body_pose("red_mug").translation_m
    assert np.linalg.norm(p_put - T_mug_start.translation_m) > 0.05  # it moved with the hand
    mirror.show(_state(sim, moved))  # released
    mirror.show(_state(sim, home))
    assert np.allclose(sim.body_pose("red_mug").translation_m, p_put)  # it stays put


def test_an_object_held_before_the_station_saw_it_is_not_carried(scene) -> None:
    sim, _sct = scene
    mirror = _mirror(sim)  # a station restarted while the robot carries the mug
    desc = next(iter(sim.scene.robots.values())).description
    home = np.array(desc.home, float)
    before = sim.body_pose("red_mug").translation_m
    mirror.show(_state(sim, home + 0.2), {"red_mug"})
    assert np.allclose(sim.body_pose("red_mug").translation_m, before)


def test_the_grip_is_taken_in_the_state_that_grasps_not_when_the_next_status_arrives(
        scene) -> None:
    """The robot state and the SCT status arrive separately: by the first state seen with
    the object held the hand may have lifted it already; the grip is where it was while the
    fingers closed."""
    sim, sct = scene
    mirror = _mirror(sim)
    desc = next(iter(sim.scene.robots.values())).description
    home = np.array(desc.home, float)
    lifted = home + np.array([0.0, -0.15, 0.0, 0.15, 0.0, 0.0, 0.0])[:len(home)]
    grasp = next(i for i in range(len(sct.states)) if "red_mug" in grasped_by(sct, i))
    mirror.show(_state(sim, home), held_objects(sct, grasp), grasped_by(sct, grasp))
    T_grip = sim.frame_pose(mirror.hand_frame).inverse() @ sim.body_pose("red_mug")
    mirror.show(_state(sim, lifted), held_objects(sct, grasp + 1), grasped_by(sct, grasp + 1))
    T_now = sim.frame_pose(mirror.hand_frame).inverse() @ sim.body_pose("red_mug")
    assert np.allclose(T_now.translation_m, T_grip.translation_m, atol=1e-6)
