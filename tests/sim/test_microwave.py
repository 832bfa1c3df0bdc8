"""The microwave's latch, button and door, driven only through the robot interface."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from costeer.sim import Simulation, build_scene
from costeer.world import World

from .motions import press_button

MICRO = "lab_microwave"


def _with_force(world: World, force_n: float) -> World:
    micro = world.instances[MICRO]
    props = {**micro.properties, "open_button_force": force_n}
    return replace(world, instances={**world.instances,
                                     MICRO: replace(micro, properties=props)})


def test_closed_microwave_starts_latched(demo1):
    sim = Simulation(build_scene(demo1))
    sim.step(1.0)
    assert sim.truth.latched(MICRO)
    assert abs(sim.truth.door_angle_rad(MICRO)) < 1e-3


@pytest.mark.parametrize("threshold_n", [4.0, 8.0])
def test_a_press_above_the_threshold_opens_the_door_and_it_stays_open(demo1, threshold_n):
    sim = Simulation(build_scene(_with_force(demo1, threshold_n)))
    peak = press_button(sim, 1.25 * threshold_n)
    assert peak >= 1.2 * threshold_n
    assert not sim.truth.latched(MICRO)
    sim.step(2.0)
    opened = sim.truth.door_angle_rad(MICRO)
    assert opened >= np.radians(80)
    sim.step(3.0)
    assert sim.truth.door_angle_rad(MICRO) >= np.radians(80)
    assert abs(sim.truth.door_angle_rad(MICRO) - opened) < np.radians(2)


@pytest.mark.parametrize("threshold_n", [4.0, 8.0])
def test_a_press_below_the_threshold_leaves_the_door_shut(demo1, threshold_n):
    sim = Simulation(build_scene(_with_force(demo1, threshold_n)))
    peak = press_button(sim, 0.6 * threshold_n, hold_s=1.5)
    assert peak >= 0.55 * threshold_n  # the button was really pushed
    assert sim.truth.latched(MICRO)
    sim.step(2.0)
    assert sim.truth.door_angle_rad(MICRO) < np.radians(1)


def test_the_open_door_pushed_shut_latches_and_holds(demo1):
    """Opened by the robot, then pushed shut by a hand (a force on the door's free edge): the
    latch catches, and the door stays shut against its spring once the push stops."""
    import mujoco

    sim = Simulation(build_scene(demo1))
    press_button(sim, 5.0)
    sim.step(1.5)
    assert sim.truth.door_angle_rad(MICRO) > np.radians(80)
    door = sim.model.body(f"{MICRO}/door").id
    for _ in range(300):  # 3 s: push along the door's outward normal, at its free edge
        T = sim.body_pose(f"{MICRO}/door")
        sim.data.xfrc_applied[door] = 0.0
        edge = T.transform_point([-0.01, 0.35, 0.15])
        force = -3.0 * T.axis("x")  # the door's outer face normal, pushed inwards
        torque = np.cross(edge - sim.data.xipos[door], force)
        sim.data.xfrc_applied[door, :3] = force
        sim.data.xfrc_applied[door, 3:] = torque
        sim.step(0.01)
        if sim.truth.latched(MICRO):
            break
    sim.data.xfrc_applied[door] = 0.0
    mujoco.mj_forward(sim.model, sim.data)
    assert sim.truth.latched(MICRO)
    sim.step(2.0)
    assert sim.truth.latched(MICRO)
    assert abs(sim.truth.door_angle_rad(MICRO)) < np.radians(1)
