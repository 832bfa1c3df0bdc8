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


def _handle_towards_the_arm(demo1):  # type: ignore[no-untyped-def]
    mug = demo1.instances["red_mug"].pose
    assert mug is not None
    return demo1.with_instance_pose("red_mug", Pose.from_xyz_rpy(mug.translation_m,
                                                                 (0, 0, np.pi)))


@pytest.mark.slow
def test_a_handle_grasp_stopped_at_the_edge_of_its_tolerance_still_holds(demo1):
    # The simulated user's approach slows near the grasp and the CAT's transition fires
    # 1 cm short (its tolerance): the user's handle grasps in wide bench seeds 0, 4, 9, 11
    # and 20 stopped 8-10 mm short. The handle's bar must still sit on the finger pads
    # there; with the bar 0.108 m along hand Z it sat at 0.118, past the pads' ends
    # (0.113), and the mug turned out of the pinch on the lift or the carry.
    sim = Simulation(build_scene(_handle_towards_the_arm(demo1)))
    fingers(sim, (0.04, 0.04), 0.5)
    go_to_frame(sim, HAND, "red_mug/grasp_by_handle/edan_arm/pre_grasp")
    grasp = sim.frame_pose("red_mug/grasp_by_handle/edan_arm/grasp")
    go(sim, HAND, Pose(grasp.rotation, grasp.translation_m - 0.01 * grasp.axis("z")))
    fingers(sim, (0.0, 0.0), 1.0)
    T_hand_mug = sim.robot().frame_pose(HAND).inverse() @ sim.truth.object_pose("red_mug")
    _carry(sim, np.array([0.0, 0.0, 0.08]), 1.0)
    _carry(sim, np.array([-0.15, 0.0, 0.0]), 1.5)
    _carry(sim, np.array([0.0, 0.15, -0.03]), 1.5)  # clear of the microwave's door
    sim.robot().step(3.0)
    now = sim.robot().frame_pose(HAND).inverse() @ sim.truth.object_pose("red_mug")
    slip_m = float(np.linalg.norm(now.translation_m - T_hand_mug.translation_m))
    turn = T_hand_mug.rotation.T @ now.rotation
    turn_deg = float(np.degrees(np.arccos(np.clip((np.trace(turn) - 1) / 2, -1.0, 1.0))))
    assert slip_m < 0.005 and turn_deg < 5.0, (slip_m, turn_deg)


def test_the_handle_grasps_hold_the_bar_as_deep_as_the_body_grasp_holds_the_body(demo1):
    # The rule of the body grasp (its axis 0.099 m along hand Z, 6 mm inside the fingertip
    # centre, so that 10 mm short stays on the pads) holds for the handle's bar too, in
    # all three approaches (straight, and turned 30 deg either way about the bar).
    mug = demo1.instances["red_mug"]
    bar_m = np.array([0.064, 0.0, 0.05])  # the upright bar's centre at the grasp height
    depths_m = []
    for name in ("grasp_by_handle", "grasp_by_handle_left", "grasp_by_handle_right"):
        T_mug_grasp: Pose = mug.sets[name]["edan_arm"]["grasp"].offset
        bar_in_hand_m = T_mug_grasp.inverse().rotation @ (bar_m - T_mug_grasp.translation_m)
        assert abs(bar_in_hand_m[0]) < 1e-3 and abs(bar_in_hand_m[1]) < 1e-3, (name, bar_in_hand_m)
        depths_m.append(float(bar_in_hand_m[2]))
    assert max(depths_m) - min(depths_m) < 1e-3, depths_m
    assert 0.095 <= depths_m[0] <= 0.113 - 0.01 - 0.005, depths_m  # pads 0.095-0.113, bar 1 cm
