"""Same seed, same trajectory; seeded randomisation within documented ranges."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.sim import INSIDE_RANGES, RANGES, Simulation, build_scene, randomize_world

from .motions import HAND


def _run(world) -> np.ndarray:
    sim = Simulation(build_scene(world))
    robot = sim.robot()
    T = robot.frame_pose(HAND)
    trajectory = []
    for offset in ([0.08, 0.05, -0.08], [0.0, -0.05, 0.0]):
        robot.command_pose(HAND, Pose(T.rotation, T.translation_m + np.array(offset)))
        for _ in range(40):
            robot.step(0.025)
            trajectory.append(sim.qpos())
    return np.array(trajectory)


def test_same_world_and_commands_give_identical_trajectories(demo1):
    world = randomize_world(demo1, seed=3)
    a, b = _run(world), _run(world)
    assert np.array_equal(a, b)
    assert np.ptp(a[:, :7], axis=0).max() > 0.05  # the arm really moved


def test_randomisation_is_seeded_and_stays_in_its_ranges(demo1):
    assert randomize_world(demo1, 5) == randomize_world(demo1, 5)
    moved = [randomize_world(demo1, s).instances["red_mug"].pose for s in range(20)]
    origin = demo1.instances["red_mug"].pose
    table = demo1.instances["lab_table"].pose
    dxy = [np.abs(p.translation_m[:2] - origin.translation_m[:2]) for p in moved]
    # The mug moves by its own range plus its support's (the table).
    bound = RANGES["_mug"].xy_m + RANGES["_table"].xy_m + 1e-9
    assert max(d.max() for d in dxy) <= bound
    assert len({tuple(p.translation_m.round(6)) for p in moved}) == 20
    assert table is not None


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_frames_move_with_their_objects_and_the_mug_stays_inside(demo2, seed):
    world = randomize_world(demo2, seed)
    sim = Simulation(build_scene(world))
    sim.step(0.5)
    assert sim.truth.is_on("red_mug", "lab_microwave")
    for holder, frame in (("red_mug", "red_mug/grasp/edan_arm/grasp"),
                          ("lab_microwave", "lab_microwave/button_contact")):
        T_holder = sim.frame_pose(holder)
        spec_offset = sim.scene.frames[frame].offset
        expected = T_holder @ spec_offset
        assert sim.frame_pose(frame).isclose(expected, atol_m=1e-6, atol_rad=1e-6)
    assert sim.frame_pose("red_mug").isclose(world.instances["red_mug"].pose, atol_m=3e-3,
                                             atol_rad=1e-2)


def test_a_mug_inside_the_microwave_stays_near_where_a_hand_put_it(demo2):
    r = INSIDE_RANGES[("_mug", "_microwave")]
    assert r.yaw_rad < RANGES["_mug"].yaw_rad and r.xy_m < RANGES["_mug"].xy_m
    T_mw0 = demo2.instances["lab_microwave"].pose
    T_mug0 = T_mw0.inverse() @ demo2.instances["red_mug"].pose
    for seed in range(20):
        world = randomize_world(demo2, seed)
        # the mug's pose relative to the (moved) microwave changed by the inside range only
        T_rel = world.instances["lab_microwave"].pose.inverse() @ world.instances["red_mug"].pose
        d_m, d_rad = T_mug0.distance_to(T_rel)
        assert d_rad <= r.yaw_rad + 1e-9
        assert d_m <= np.sqrt(2) * r.xy_m + 1e-9
