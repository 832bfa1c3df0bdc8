"""Start/stop along a path (``reach_full_pose``): the person only says go, stop or back.

The path runs from the pose at state entry to the target through optional via-points: a
*retreat* point (fixed in the world when the state is entered) and an *approach* point
``approach_m`` behind the target along its ``approach_axis`` (it moves with the target).
Between via-points the path is the geodesic in SE(3); without via-points it is the single
geodesic of the paper's point-to-point motion. Backing off follows the path in reverse. While the
``go`` button is held, or the stick is pushed with a component towards the target, the frame
advances; ``back`` (or pulling the stick away from the target) retraces the path. Speed
follows the stick's magnitude (full speed for a button), ramped over ``ramp_s`` so that
starts and stops are smooth (a held mug does not swing in the fingers), and it brakes into
every via-point and the target; translation and rotation are scaled together so that both
arrive at the same time.

A via-point is passed once a step has landed on it: the approach point is a site on the
target's object, and an object resting on a table jitters by micrometres, so waiting for
the set-point to match the point's pose *now* could take seconds (it chased a point that
moved by 1e-5 m every tick). Via-points are kept inside ``workspace`` when one is
given (a pre-place pose near the workspace's edge has its approach point pulled in rather
than left unreachable behind the clamp).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from costeer.execution.command import Command, Shaping
from costeer.execution.mappings.base import Displacement, InputMapping, MappingContext
from costeer.geometry import Pose, rotation_log

__all__ = ["PathStartStop"]


class PathStartStop(InputMapping):
    """Point-to-point motion in SE(3) that a single input starts, stops or reverses."""

    kind = "path_start_stop"

    def __init__(self, shaping: Shaping | None = None, retreat: Pose | None = None,
                 approach_m: float = 0.0, approach_axis: str = "z", ramp_s: float = 0.3,
                 accel_m_s2: float = 0.5, accel_rad_s2: float = 2.0,
                 workspace: Any = None):
        super().__init__(shaping)
        self.ramp_s = ramp_s
        """Time for the speed to go from stop to full (smooth starts and stops) [s]."""
        self.accel_m_s2 = accel_m_s2
        """Braking deceleration into each via-point and the target [m/s^2]."""
        self.accel_rad_s2 = accel_rad_s2
        self._rate = 0.0
        self.retreat = retreat
        self.approach_m = approach_m
        self.approach_axis = approach_axis
        self.leg = 0
        """Index of the via-point being approached (0 = the first)."""
        self._landed = 0
        """+1 / -1: the last step landed on the point ahead / behind; 0: it did not."""
        self.workspace = workspace
        """A ``costeer.geometry.Box`` the via-points are projected into, or None."""

    def path(self, ctx: MappingContext) -> list[Pose]:
        """The via-points then the target, in world coordinates, for the target now."""
        points = [] if self.retreat is None else [self.retreat]
        if self.approach_m > 0:
            T = ctx.T_w_target
            back = -T.axis(self.approach_axis) * self.approach_m
            approach = Pose(T.rotation, T.translation_m + back)
            points.append(approach if self.workspace is None
                          else self.workspace.project(approach))
        points.append(ctx.T_w_target)
        return points

    def rate(self, command: Command, ctx: MappingContext) -> float:
        """Signed speed fraction in [-1, 1]: positive towards the target, negative back."""
        if command.pressed("go"):
            return 1.0
        if command.pressed("back"):
            return -1.0
        a = self.axes_in_world(command, ctx)
        m = float(self.shaping.shape(np.array([np.linalg.norm(a)]))[0])
        if m == 0.0:
            return 0.0
        towards = ctx.T_w_target.translation_m - ctx.T_w_actuated.translation_m
        n = float(np.linalg.norm(towards))
        if n > 1e-6 and float(a @ towards) < -0.5 * n * float(np.linalg.norm(a)):
            return -m  # clearly pulled away from the target: go back
        return m

    def _step_towards(self, goal: Pose, speed: float, ctx: MappingContext,
                      direction: int) -> Displacement:
        here = ctx.T_w_actuated
        d_m, d_rad = here.distance_to(goal)
        if d_m < 1e-12 and d_rad < 1e-12:
            self._landed = direction
            return Displacement()
        v_m = min(speed * self.shaping.max_speed_m_s, np.sqrt(2 * self.accel_m_s2 * d_m))
        v_rad = min(speed * self.shaping.max_rate_rad_s, np.sqrt(2 * self.accel_rad_s2 * d_rad))
        step_m, step_rad = v_m * ctx.dt_s, v_rad * ctx.dt_s
        s = min(1.0, step_m / d_m if d_m > 0 else np.inf, step_rad / d_rad if d_rad > 0 else np.inf)
        nxt = here.interpolate(goal, s)
        self._landed = direction if s >= 1.0 else 0
        return Displacement(
            translation_m=nxt.translation_m - here.translation_m,
            rotation_rad=rotation_log(nxt.rotation @ here.rotation.T),
        )

    def _passed(self, here: Pose, via: Pose, direction: int) -> bool:
        if self._landed == direction or here.isclose(via, 1e-6, 1e-6):
            self._landed = 0
            return True
        return False

    def ramped_rate(self, command: Command, ctx: MappingContext) -> float:
        """:meth:`rate`, ramped over ``ramp_s`` from the last tick's (one call per tick)."""
        wanted = self.rate(command, ctx)
        ramp = ctx.dt_s / self.ramp_s if self.ramp_s > 0 else 2.0
        self._rate += float(np.clip(wanted - self._rate, -ramp, ramp))
        return self._rate

    def straight(self) -> None:
        """Drop the via-points: from now on the path is the single geodesic to the target."""
        self.retreat, self.approach_m, self.leg, self._landed = None, 0.0, 0, 0

    def displacement(self, command: Command, ctx: MappingContext) -> Displacement:
        r = self.ramped_rate(command, ctx)
        if abs(r) < 1e-9:
            return Displacement()
        points = self.path(ctx)
        here = ctx.T_w_actuated
        if r > 0:
            while self.leg < len(points) - 1 and self._passed(here, points[self.leg], 1):
                self.leg += 1
            return self._step_towards(points[self.leg], r, ctx, 1)
        behind = [ctx.T_w_entry, *points]  # index leg+1 is the point ahead; leg the one behind
        while self.leg > 0 and self._passed(here, behind[self.leg], -1):
            self.leg -= 1
        return self._step_towards(behind[self.leg], -r, ctx, -1)
