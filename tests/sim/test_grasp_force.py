"""The grasp force: a finger commanded to the end of its travel on the closing side squeezes
with the spec's ``force`` (a force-controlled hand), whatever the width it stops at; a finger
commanded inside its travel stays a position servo (docs/robot-format.md)."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.pipeline import load_inputs
from costeer.resources import default_cats, library_dir
from costeer.robot.models import any_robot_spec
from costeer.sim import Simulation, build_scene


def _sim(robot: str) -> Simulation:
    folder = library_dir() / "kitchen" / ("jaco" if robot == "jaco" else "")
    world, _, _ = load_inputs(folder / "demo3.yaml", default_cats())
    return Simulation(build_scene(world))


def _fingers(sim: Simulation) -> tuple[np.ndarray, np.ndarray]:
    r = sim.robot()
    q = np.array([sim.data.qpos[sim.model.joint(f"edan_arm/{j}").qposadr[0]]
                  for j in r.description.finger_joints])
    return q, np.asarray(sim.data.actuator_force[r._finger_act])


@pytest.mark.slow
def test_the_panda_closed_on_nothing_pushes_with_its_grasp_force_and_stays_at_its_limit():
    sim = _sim("panda")
    spec = any_robot_spec("panda_wheelchair")
    sim.robot().command_fingers([0.0, 0.0])
    sim.step(1.0)
    q, force = _fingers(sim)
    assert np.all(np.abs(q) < 1e-3)  # the joint's limit holds the fingers
    assert np.all(np.abs(force) > 0.9 * spec.finger_force)  # not kp x 0 m = 0 N
    sim.robot().command_fingers([0.04, 0.04])
    sim.step(1.0)
    q, force = _fingers(sim)
    assert np.all(q > 0.035)  # it opens again


@pytest.mark.slow
def test_the_jaco_commanded_inside_its_travel_stays_a_position_servo():
    sim = _sim("jaco")
    sim.robot().command_fingers([1.3, 1.3])  # its `closed`, 0.2 rad short of the limit
    sim.step(1.5)
    q, _ = _fingers(sim)
    assert np.all(np.abs(q - 1.3) < 0.05)
