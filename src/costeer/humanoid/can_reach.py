"""Can the standing humanoid reach a point? The reach-while-standing check for ``plan --check``.

``can_reach(hand, target_m, stance=(x, y, yaw))`` puts the standing posture at a stance on
the ground (no simulator: the Drake plant only) and plans the DRC-style standing reach of
:mod:`~costeer.humanoid.reach`: feet fixed, CoM inside the support polygon, joint limits.
When that program has no solution, a second program minimises the palm's distance to the
target under the same constraints, so the answer says how close the closest posture comes
(a check's "misses by 12 cm" rather than only "no"). Either program is SNOPT's, as the reach.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.humanoid.g1 import G1, HumanoidSpec
from costeer.humanoid.reach import HANDS, hand_program
from costeer.humanoid.standing import WholeBodyPosture, positions_from_mujoco, standing_positions

__all__ = ["ReachCheck", "can_reach"]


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
    """Both programs' time when the first failed [ms]."""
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
              spec: HumanoidSpec = G1, margin_m: float = 0.03,
              tolerance_m: float = 0.002) -> ReachCheck:
    """Whether ``hand`` (``left``/``right``) reaches ``target_m`` (world) standing.

    The robot stands in its standing posture with the feet's midpoint at ``stance`` (x, y
    [m], yaw [rad]) on ground at ``ground_z_m``; or, given a MuJoCo ``model`` and ``qpos``,
    as it stands in that state. See the module for what is checked.
    """
    target = np.asarray(target_m, float).reshape(3)
    if not np.all(np.isfinite(target)):
        from costeer.errors import InputError

        raise InputError(f"reach target must be three finite numbers, got {target.tolist()}")
    if model is not None and qpos is not None:
        q_start = positions_from_mujoco(model, qpos, spec)
    else:
        q_start = standing_positions(*stance, ground_z_m=ground_z_m, spec=spec)
    link, point = HANDS[hand] if hand in HANDS else ("", (0.0, 0.0, 0.0))
    program = hand_program(q_start, hand, target, spec=spec, margin_m=margin_m,
                           tolerance_m=tolerance_m)
    _, posture = program.solve()
    hand_m = program.point_m(link, point)
    miss = float(np.linalg.norm(hand_m - target))
    planned = posture.ok and miss <= 2 * tolerance_m
    status, total_ms = posture.status, posture.solve_ms
    if not planned:
        closest = hand_program(q_start, hand, target, spec=spec, margin_m=margin_m,
                               tolerance_m=None)
        _, posture = closest.solve()
        hand_m = closest.point_m(link, point)
        miss = float(np.linalg.norm(hand_m - target))
        total_ms += posture.solve_ms
    return ReachCheck(planned, hand, (float(target[0]), float(target[1]), float(target[2])),
                      (float(hand_m[0]), float(hand_m[1]), float(hand_m[2])), miss, status,
                      total_ms, posture)
