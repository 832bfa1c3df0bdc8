"""Objects at rest stay at rest: no creep from soft contacts."""

from __future__ import annotations

import numpy as np

from costeer.sim import Simulation, build_scene


def test_a_mug_left_on_the_table_drifts_less_than_a_millimetre_in_ten_seconds(demo1):
    sim = Simulation(build_scene(demo1))
    sim.step(0.5)  # settle onto the table
    start = sim.truth.object_pose("red_mug")
    sim.step(10.0)
    end = sim.truth.object_pose("red_mug")
    assert np.linalg.norm(end.translation_m - start.translation_m) < 1e-3
    assert end.distance_to(start)[1] < np.radians(0.5)
    assert sim.truth.is_on("red_mug", "lab_table")


def test_the_robot_holds_still_and_senses_no_wrench_at_rest(demo1):
    sim = Simulation(build_scene(demo1))
    robot = sim.robot()
    q0 = robot.state().q
    sim.step(2.0)
    state = robot.state()
    assert np.max(np.abs(state.q - q0)) < 2e-3
    assert np.linalg.norm(state.wrench.force_n) < 0.1
    assert np.linalg.norm(state.wrench.torque_nm) < 0.05
