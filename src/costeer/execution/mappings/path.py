"""Start/stop along a path (``reach_full_pose``): the person only says go, stop or back.

The path is the geodesic in SE(3) from the pose at state entry to the target. While the
``go`` button is held, or the stick is pushed with a component towards the target, the frame
advances; ``back`` (or pulling the stick away from the target) retraces the path. Speed
follows the stick's magnitude (full speed for a button), and translation and rotation are
scaled together so that both arrive at the same time.
"""

from __future__ import annotations

import numpy as np

from costeer.execution.command import Command
from costeer.execution.mappings.base import Displacement, InputMapping, MappingContext
from costeer.geometry import Pose, rotation_log

__all__ = ["PathStartStop"]


class PathStartStop(InputMapping):
    """Point-to-point motion in SE(3) that a single input starts, stops or reverses."""

    kind = "path_start_stop"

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

    def _step_towards(self, goal: Pose, speed: float, ctx: MappingContext) -> Displacement:
        here = ctx.T_w_actuated
        d_m, d_rad = here.distance_to(goal)
        if d_m < 1e-12 and d_rad < 1e-12:
            return Displacement()
        step_m = speed * self.shaping.max_speed_m_s * ctx.dt_s
        step_rad = speed * self.shaping.max_rate_rad_s * ctx.dt_s
        s = min(1.0, step_m / d_m if d_m > 0 else np.inf, step_rad / d_rad if d_rad > 0 else np.inf)
        nxt = here.interpolate(goal, s)
        return Displacement(
            translation_m=nxt.translation_m - here.translation_m,
            rotation_rad=rotation_log(nxt.rotation @ here.rotation.T),
        )

    def displacement(self, command: Command, ctx: MappingContext) -> Displacement:
        r = self.rate(command, ctx)
        if r > 0:
            return self._step_towards(ctx.T_w_target, r, ctx)
        if r < 0:
            return self._step_towards(ctx.T_w_entry, -r, ctx)
        return Displacement()
