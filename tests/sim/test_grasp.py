"""Demo 1's physical work: open the microwave, lift the mug by friction, put it inside."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.sim import Simulation, build_scene

from .motions import (
    HAND,
    fingers,
    go,
    go_to_frame,
    grasp_and_lift,
    place_in_microwave,
    press_button,
)


def _mug_only_touches(sim: Simulation, prefix: str) -> bool:
    touching = [c for c in sim.truth.contacts() if "red_mug" in (c.body1, c.body2)]
    others = [c.body2 if c.body1 == "red_mug" else c.body1 for c in touching]
    return bool(others) and all(o.startswith(prefix) for o in others)


def test_grasp_lifts_by_friction_then_the_mug_stays_in_the_microwave(demo1):
    sim = Simulation(build_scene(demo1))
    n_eq = sim.model.neq
    press_button(sim, 5.0)
    grasp_and_lift(sim)
    mug = sim.truth.object_pose("red_mug")
    table_height = sim.scene.objects["lab_table"].params["height"]
    assert mug.translation_m[2] > table_height + 0.05  # lifted 6 cm
    assert _mug_only_touches(sim, "edan_arm/panda_")  # held by the fingers' contacts
    assert sim.model.neq == n_eq and sim.data.eq_active.sum() <= n_eq  # no weld was added
    sim.step(1.0)  # held in the air by friction alone
    assert sim.truth.object_pose("red_mug").translation_m[2] > table_height + 0.05

    place_in_microwave(sim)
    assert sim.truth.is_inside("red_mug", "lab_microwave")
    assert sim.truth.is_on("red_mug", "lab_microwave")
    assert not sim.truth.in_contact("red_mug", "edan_arm")
    placed = sim.truth.object_pose("red_mug")
    sim.step(3.0)
    later = sim.truth.object_pose("red_mug")
    assert sim.truth.is_on("red_mug", "lab_microwave")
    assert np.linalg.norm(later.translation_m - placed.translation_m) < 0.002


def _tilt_deg(sim: Simulation) -> float:
    R = sim.truth.object_pose("red_mug").rotation
    return float(np.degrees(np.arccos(np.clip(R[2, 2], -1.0, 1.0))))


def _carry(sim: Simulation, dp: np.ndarray, duration_s: float) -> None:
    """Move the hand by ``dp`` along a smoothstep profile (as the executor ramps a path)."""
    robot = sim.robot()
    T = robot.frame_pose(HAND)
    n = int(duration_s / 0.01)
    for k in range(1, n + 1):
        s = k / n
        s = s * s * (3 - 2 * s)
        robot.command_pose(HAND, Pose(T.rotation, T.translation_m + s * dp))
        robot.step(0.01)


@pytest.mark.parametrize("short_m", [0.0, 0.01])
def test_a_grasp_anywhere_in_its_tolerance_carries_the_mug_without_creep(demo1, short_m):
    # A person stops up to 10 mm short of the grasp frame (the CAT's tolerance); the mug
    # must still sit on the finger pads, survive a carry and a long hold without creeping
    # (soft contacts let a held mug creep under gravity: 0.4 mm/s at impratio 5).
    sim = Simulation(build_scene(demo1))
    fingers(sim, (0.04, 0.04), 0.5)
    go_to_frame(sim, HAND, "red_mug/grasp/edan_arm/pre_grasp")
    grasp = sim.frame_pose("red_mug/grasp/edan_arm/grasp")
    go(sim, HAND, Pose(grasp.rotation, grasp.translation_m - short_m * grasp.axis("z")))
    fingers(sim, (0.0, 0.0), 1.0)
    T_hand_mug = sim.robot().frame_pose(HAND).inverse() @ sim.truth.object_pose("red_mug")
    _carry(sim, np.array([0.0, 0.0, 0.08]), 1.0)
    _carry(sim, np.array([-0.20, 0.0, 0.0]), 2.0)  # back out, then across the microwave
    _carry(sim, np.array([0.0, 0.40, -0.03]), 3.0)
    sim.robot().step(10.0)  # hold it in the air
    now = sim.robot().frame_pose(HAND).inverse() @ sim.truth.object_pose("red_mug")
    slip_m = float(np.linalg.norm(now.translation_m - T_hand_mug.translation_m))
    assert _tilt_deg(sim) < 5.0 and slip_m < 0.003, (_tilt_deg(sim), slip_m)
