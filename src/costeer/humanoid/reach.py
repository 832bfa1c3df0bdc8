"""Quasi-static whole-body reach for the humanoid: one hand to a point, both feet fixed, the
centre of mass over the support polygon (the DRC's whole-body IK planner class).

The shared standing program (:class:`~costeer.humanoid.standing.StandingProgram`: soles
fixed, CoM ``margin_m`` inside their hull, joint limits, posture cost) plus the hand's palm
point within ``tolerance_m`` of the target; SNOPT solves it. The answer is a joint-space
posture that :func:`~costeer.humanoid.walking.move_to_posture` executes with the walking
controller in double support. :func:`~costeer.humanoid.can_reach.can_reach` asks the same
question without a simulation and says how close a miss comes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from costeer.humanoid.g1 import G1, HumanoidSpec
from costeer.humanoid.standing import StandingProgram, WholeBodyPosture, positions_from_mujoco

__all__ = ["HANDS", "ReachPlan", "hand_point", "hand_program", "plan_reach"]

HANDS = {name: (hand.link, hand.palm_point_m) for name, hand in G1.hands}
"""Per hand of the G1: the link and the palm point in its frame [m] that reaches the target
(the spec's ``hands``; other specs: :meth:`HumanoidSpec.hand`)."""


@dataclass(frozen=True)
class ReachPlan(WholeBodyPosture):
    """A whole-body posture that puts a hand on a point while standing (the standing
    program's posture, and where the hand ends)."""

    hand_m: tuple[float, float, float]
    """Where the palm point ends [m] (world)."""


def hand_point(spec: HumanoidSpec, hand: str,
               point_m: tuple[float, float, float] | None = None) -> tuple[str, np.ndarray]:
    """The link of ``hand`` and the point in it that reaches: ``point_m``, else the palm's.
    An unknown hand raises the spec's error, which lists the valid ones."""
    spec_hand = spec.hand(hand)
    return spec_hand.link, np.asarray(point_m if point_m is not None else
                                      spec_hand.palm_point_m, float)


def hand_program(q_start: np.ndarray, hand: str, target_m: np.ndarray, *,
                 spec: HumanoidSpec = G1, margin_m: float = 0.03,
                 tolerance_m: float | None = 0.002,
                 point_m: tuple[float, float, float] | None = None) -> StandingProgram:
    """The standing program with the hand's point (:func:`hand_point`) on ``target_m``:
    within ``tolerance_m`` per axis, or (``tolerance_m=None``) as close as it gets (a cost,
    for the closest miss)."""
    link, point = hand_point(spec, hand, point_m)
    program = StandingProgram(q_start, spec, margin_m)
    frame = program.plant.GetFrameByName(link)
    target = np.asarray(target_m, float)
    if tolerance_m is None:
        program.ik.AddPositionCost(frame, np.asarray(point), program.W, target, 1e3 * np.eye(3))
    else:
        program.ik.AddPositionConstraint(frame, np.asarray(point), program.W,
                                         target - tolerance_m, target + tolerance_m)
    return program


def plan_reach(model: Any, qpos: np.ndarray, hand: Literal["left", "right"],
               target_m: np.ndarray, spec: HumanoidSpec = G1, margin_m: float = 0.03,
               tolerance_m: float = 0.002,
               point_m: tuple[float, float, float] | None = None) -> ReachPlan:
    """Plan a standing reach from the MuJoCo state ``qpos`` (of ``model``): the hand's palm
    point (or ``point_m`` in the hand's link) to ``target_m``."""
    program = hand_program(positions_from_mujoco(model, qpos, spec), hand, target_m, spec=spec,
                           margin_m=margin_m, tolerance_m=tolerance_m, point_m=point_m)
    _, posture = program.solve()
    link, point = hand_point(spec, hand, point_m)
    hand_m = program.point_m(link, point)
    target = np.asarray(target_m, float)
    ok = posture.ok and float(np.linalg.norm(hand_m - target)) <= 2 * tolerance_m
    return ReachPlan(**{**vars(posture), "ok": ok, "hand_m": tuple(hand_m)})
