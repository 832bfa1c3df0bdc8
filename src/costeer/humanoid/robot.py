"""The humanoid behind one small execution API: measure the feet, plan and walk footsteps,
plan and execute a standing reach, read where a hand is.

:class:`HumanoidRobot` wraps one MuJoCo simulation of a humanoid spec on a terrain (a
:class:`~costeer.humanoid.walking.Walker`). It is what the SCT executor for humanoids
(:mod:`costeer.humanoid.task`) drives, and what a UI uses for a draggable walking goal: plan
(:meth:`plan_steps`) as often as the goal moves, then walk the approved plan (:meth:`walk`).
Every method works in the world frame; times are simulated seconds (:attr:`time_s`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.humanoid.footsteps import FootstepPlan, FootstepPlanner, FootstepProblem, Stance
from costeer.humanoid.g1 import G1, HumanoidSpec
from costeer.humanoid.terrain import Terrain

__all__ = ["HumanoidRobot", "StanceError"]


@dataclass(frozen=True)
class StanceError:
    """How far the feet stand from a stance: their midpoint [m] and heading [rad]."""

    position_m: float
    yaw_rad: float


class HumanoidRobot:
    """One simulated humanoid (see the module). ``time_s`` counts every simulated second."""

    def __init__(self, terrain: Terrain, spec: HumanoidSpec = G1):
        from costeer.humanoid.walking import Walker

        self.spec = spec
        self.terrain = terrain
        self.walker = Walker(terrain, spec)
        self.planner = FootstepPlanner()
        self.time_s = 0.0
        self.walker.settle(0.3)
        self.time_s += 0.3

    # -- reading ----------------------------------------------------------------------------
    def stance(self) -> Stance:
        """The feet as they stand now (sole frames, world)."""
        return self.walker.stance()

    def stance_goal(self, x_m: float, y_m: float, yaw_rad: float) -> Stance:
        """The stance with the feet's midpoint at (x, y) facing ``yaw_rad``, the spec's width
        apart, on the terrain's height there."""
        return Stance.at(x_m, y_m, yaw_rad, self.spec.stance_width_m,
                         z_m=self.terrain.height_at(np.array([x_m, y_m])))

    def stance_error(self, goal: Stance) -> StanceError:
        """How far the feet stand from ``goal``."""
        now = self.stance()
        mid = 0.5 * (now.left.xy + now.right.xy)
        mid_goal = 0.5 * (goal.left.xy + goal.right.xy)
        yaw = 0.5 * (now.left.yaw_rad + now.right.yaw_rad)
        yaw_goal = 0.5 * (goal.left.yaw_rad + goal.right.yaw_rad)
        d_yaw = float(np.arctan2(np.sin(yaw - yaw_goal), np.cos(yaw - yaw_goal)))
        return StanceError(float(np.linalg.norm(mid - mid_goal)), abs(d_yaw))

    def hand_position(self, hand: str, point_m: tuple[float, float, float] | None = None
                      ) -> np.ndarray:
        """Where the hand's palm point (or ``point_m`` in its link) is now [m], world."""
        h = self.spec.hand(hand)
        body = self.walker.data.body(h.link)
        p = np.asarray(point_m if point_m is not None else h.palm_point_m, float)
        return np.asarray(body.xpos + body.xmat.reshape(3, 3) @ p)

    # -- walking ----------------------------------------------------------------------------
    def plan_steps(self, goal: Stance, max_steps: int = 10) -> FootstepPlan:
        """Footsteps from the measured feet to ``goal`` (fewest that reach; N = 1..max_steps).
        Cheap (milliseconds): call it whenever a dragged or steered goal moves."""
        return self.planner.plan(FootstepProblem(self.terrain, self.stance(), goal),
                                 n_max=max_steps)

    def walk(self, plan: FootstepPlan) -> Any:
        """Walk ``plan`` from the current state; a :class:`~costeer.humanoid.walking.WalkResult`
        (``fell``, ``reason``, ``final_error_m`` ...)."""
        result = self.walker.walk(plan)
        self.time_s += result.duration_s
        return result

    # -- reaching ---------------------------------------------------------------------------
    def plan_reach(self, hand: str, target_m: np.ndarray,
                   point_m: tuple[float, float, float] | None = None) -> Any:
        """A standing whole-body posture putting the hand's palm point (or ``point_m`` in its
        link) on ``target_m``, feet fixed, the CoM over the soles: a
        :class:`~costeer.humanoid.reach.ReachPlan` (``ok`` False when none is found)."""
        from costeer.humanoid.reach import plan_reach

        return plan_reach(self.walker.model, self.walker.data.qpos, hand,  # type: ignore[arg-type]
                          np.asarray(target_m, float), self.spec, point_m=point_m)

    def execute_reach(self, plan: Any) -> Any:
        """Move to a planned reach posture in double support; a ``PostureResult``."""
        from costeer.humanoid.walking.walker import move_to_posture

        done = move_to_posture(self.walker, plan.joints, np.asarray(plan.com_m),
                               np.asarray(plan.base_quat_wxyz))
        self.time_s += done.duration_s
        return done
