"""Objects at rest stay at rest: no creep from soft contacts."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.sim import Simulation, build_scene
from costeer.world import load_world


def test_a_mug_left_on_the_table_drifts_less_than_a_millimetre_in_ten_seconds(demo1):
    sim = Simulation(build_scene(demo1))
    sim.step(0.5)  # settle onto the table
    start = sim.truth.object_pose("red_mug")
    sim.step(10.0)
    end = sim.truth.object_pose("red_mug")
    assert np.linalg.norm(end.translation_m - start.translation_m) < 1e-3
    assert end.distance_to(start)[1] < np.radians(0.5)
    assert sim.truth.is_on("red_mug", "lab_table")


@pytest.mark.parametrize("world", ["demo1.yaml", "jaco/demo1.yaml"])
def test_the_robot_holds_still_and_senses_no_wrench_at_rest(kitchen, world):
    """Each robot at its home posture: still, and its wrist sensor (for the Jaco on link 6,
    which carries the fingers) reads no wrench once the hand's weight is compensated."""
    sim = Simulation(build_scene(load_world(kitchen / world)))
    robot = sim.robot()
    q0 = robot.state().q
    sim.step(2.0)
    state = robot.state()
    assert np.max(np.abs(state.q - q0)) < 2e-3
    assert np.linalg.norm(state.wrench.force_n) < 0.1
    assert np.linalg.norm(state.wrench.torque_nm) < 0.05
