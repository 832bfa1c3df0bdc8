"""Can the standing humanoid reach a point? The reach-while-standing check for ``plan --check``.

``can_reach(hand, target_m, stance=(x, y, yaw))`` puts the standing posture at a stance on
the ground (no simulator: the Drake plant only) and plans the DRC-style standing reach of
:mod:`~costeer.humanoid.reach`: feet fixed, CoM inside the support polygon, joint limits.
It first minimises the palm's distance to the target under those constraints (a program
that always has a solution, so SNOPT never has to prove infeasibility, which took it about
3 s per unreachable target here); when the closest posture comes within ``CONFIRM_M``, the
reach program with the palm constrained to the target, started from that posture, confirms
and gives the plan. So the answer says how close the closest posture comes (a check's
"misses by 12 cm" rather than only "no"). Both programs are SNOPT's, as the reach.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.humanoid.g1 import G1, HumanoidSpec
from costeer.humanoid.reach import hand_point, hand_program
from costeer.humanoid.standing import WholeBodyPosture, positions_from_mujoco, standing_positions

__all__ = ["CONFIRM_M", "ReachCheck", "can_reach"]

CONFIRM_M = 0.03
"""A closest posture this near the target is confirmed by the constrained reach [m]."""


@dataclass(frozen=True)
class ReachCheck:
    """The answer: planned or not, and how far the palm stays from the target."""

    planned: bool
    hand: str
    target_m: tuple[float, float, float]
    hand_m: tuple[float, float, float]
    """Where the palm point ends in the planned (or closest) posture [m] (world)."""
    miss_m: float
    """Distance of the palm from the target [m]: within the tolerance when planned."""
    status: str
    solve_ms: float
    """Both programs' time [ms]."""
    posture: WholeBodyPosture
    """The planned posture, or the closest one."""

    def describe(self) -> str:
        """One line for a check report."""
        x, y, z = self.target_m
        if self.planned:
            return f"the {self.hand} hand reaches ({x:.2f}, {y:.2f}, {z:.2f}) m standing"
        return (f"the {self.hand} hand cannot reach ({x:.2f}, {y:.2f}, {z:.2f}) m standing: "
                f"the closest posture misses by {self.miss_m * 100:.1f} cm")


def can_reach(hand: str, target_m: Any, *, stance: tuple[float, float, float] = (0.0, 0.0, 0.0),
              ground_z_m: float = 0.0, model: Any = None, qpos: np.ndarray | None = None,
              spec: HumanoidSpec = G1, margin_m: float = 0.03, tolerance_m: float = 0.002,
              point_m: tuple[float, float, float] | None = None) -> ReachCheck:
    """Whether ``hand`` (``left``/``right``) reaches ``target_m`` (world) standing.

    The robot stands in its standing posture with the feet's midpoint at ``stance`` (x, y
    [m], yaw [rad]) on ground at ``ground_z_m``; or, given a MuJoCo ``model`` and ``qpos``,
    as it stands in that state. The hand's palm point reaches, or ``point_m`` in the hand's
    link. See the module for what is checked.
    """
    target = np.asarray(target_m, float).reshape(3)
    if not np.all(np.isfinite(target)):
        from costeer.errors import InputError

        raise InputError(f"reach target must be three finite numbers, got {target.tolist()}")
    if model is not None and qpos is not None:
        q_start = positions_from_mujoco(model, qpos, spec)
    else:
        q_start = standing_positions(*stance, ground_z_m=ground_z_m, spec=spec)
    link, point = hand_point(spec, hand, point_m)
    closest = hand_program(q_start, hand, target, spec=spec, margin_m=margin_m,
                           tolerance_m=None, point_m=point_m)
    _, posture = closest.solve()
    hand_m = closest.point_m(link, point)
    miss = float(np.linalg.norm(hand_m - target))
    status, total_ms, planned = "closest posture only", posture.solve_ms, False
    if miss <= CONFIRM_M:
        exact = hand_program(q_start, hand, target, spec=spec, margin_m=margin_m,
                             tolerance_m=tolerance_m, point_m=point_m)
        exact.ik.prog().SetInitialGuess(exact.q, closest.plant.GetPositions(closest.ctx))
        _, confirmed = exact.solve()
        total_ms += confirmed.solve_ms
        exact_m = exact.point_m(link, point)
        exact_miss = float(np.linalg.norm(exact_m - target))
        status = confirmed.status
        if confirmed.ok and exact_miss <= 2 * tolerance_m:
            planned, posture, hand_m, miss = True, confirmed, exact_m, exact_miss
    return ReachCheck(planned, hand, (float(target[0]), float(target[1]), float(target[2])),
                      (float(hand_m[0]), float(hand_m[1]), float(hand_m[2])), miss, status,
                      total_ms, posture)
