"""Scripted motions on a simulated robot, as execution would command them (tests only).

Each helper commands targets through the robot interface and steps physics; none touches the
simulator's state directly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from costeer.geometry import Pose
from costeer.sim import Simulation

LIBRARY = Path(__file__).resolve().parents[2] / "library" / "kitchen"
HAND = "edan_arm/hand"
TIP = "lab_microwave/open/edan_arm/fingertip"


def go(sim: Simulation, frame: str, target: Pose, timeout_s: float = 5.0,
       tol_m: float = 0.003, tol_rad: float = 0.03) -> tuple[float, float]:
    """Command a pose and step until it is reached (or the timeout); the final error."""
    robot = sim.robot()
    robot.command_pose(frame, target)
    error = robot.frame_pose(frame).distance_to(target)
    for _ in range(int(timeout_s / 0.05)):
        robot.step(0.05)
        error = robot.frame_pose(frame).distance_to(target)
        if error[0] < tol_m and error[1] < tol_rad:
            break
    return error


def go_to_frame(sim: Simulation, frame: str, target_frame: str, **kw) -> tuple[float, float]:
    return go(sim, frame, sim.frame_pose(target_frame), **kw)


def fingers(sim: Simulation, values: tuple[float, ...], settle_s: float = 0.8) -> None:
    sim.robot().command_fingers(values)
    sim.robot().step(settle_s)


def press_button(sim: Simulation, force_n: float, speed_mps: float = 0.02,
                 hold_s: float = 0.3, timeout_s: float = 4.0) -> float:
    """``_microwave.open``'s push: fingertip along -Z of the button frame until the sensed
    force along +Z (tared at the start) reaches ``force_n``; hold, then back off 8 cm.

    Returns the largest sensed force [N].
    """
    robot = sim.robot()
    go_to_frame(sim, HAND, "lab_microwave/open/edan_arm/start_button")
    fingers(sim, (0.0, 0.0), 0.6)
    R = robot.frame_pose(TIP).rotation
    go(sim, TIP, Pose(R, sim.frame_pose("lab_microwave/button_approach").translation_m))
    robot.step(0.5)  # settle: the sensor reads inertial loads while the arm decelerates
    contact = "lab_microwave/button_contact"
    normal = sim.frame_pose(contact).axis("z")
    tare = robot.wrench(contact).along("z")
    p = robot.frame_pose(TIP).translation_m.copy()
    peak = 0.0
    for _ in range(int(timeout_s / 0.01)):
        p = p - normal * speed_mps * 0.01
        robot.command_pose(TIP, Pose(R, p))
        robot.step(0.01)
        force = robot.wrench(contact).along("z") - tare
        peak = max(peak, force)
        if force >= force_n:
            break
    robot.step(hold_s)
    peak = max(peak, robot.wrench(contact).along("z") - tare)
    go(sim, TIP, Pose(R, p + normal * 0.08), timeout_s=2.0)
    return peak


def grasp_and_lift(sim: Simulation, lift_m: float = 0.06) -> None:
    """``_container.grasp``: open hand, pre-grasp, in along hand Z, close, lift along world Z."""
    fingers(sim, (0.04, 0.04), 0.5)
    go_to_frame(sim, HAND, "red_mug/grasp/edan_arm/pre_grasp")
    go_to_frame(sim, HAND, "red_mug/grasp/edan_arm/grasp")
    fingers(sim, (0.0, 0.0), 1.0)
    T = sim.robot().frame_pose(HAND)
    go(sim, HAND, Pose(T.rotation, T.translation_m + np.array([0, 0, lift_m])))


def place_in_microwave(sim: Simulation) -> None:
    """``_microwave.place``: pre-place, in along the line, open the hand, back out.

    The carry goes round the microwave's corner: back towards the user first, across in
    front of the opening, then to the pre-place pose (a planner's job in execution).
    """
    robot = sim.robot()
    here = robot.frame_pose(HAND)
    pre = sim.frame_pose("lab_microwave/place/edan_arm/pre_place")
    back = np.array([pre.translation_m[0] - 0.05, here.translation_m[1], here.translation_m[2]])
    go(sim, HAND, Pose(here.rotation, back), timeout_s=4.0, tol_m=0.01)
    across = np.array([back[0], pre.translation_m[1], here.translation_m[2]])
    go(sim, HAND, Pose(pre.rotation, across), timeout_s=4.0, tol_m=0.01)
    go_to_frame(sim, HAND, "lab_microwave/place/edan_arm/pre_place", timeout_s=6.0)
    go_to_frame(sim, HAND, "lab_microwave/place/edan_arm/place", timeout_s=6.0)
    fingers(sim, (0.04, 0.04), 1.0)
    go_to_frame(sim, HAND, "lab_microwave/place/edan_arm/pre_place", timeout_s=6.0)
