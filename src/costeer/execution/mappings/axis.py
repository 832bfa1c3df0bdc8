"""1-D motion along one axis of the target frame (``local_axis_motion``: lift, retreat).

The person pushes the stick in the direction they want to go; only its component along the
axis counts, so sideways tremor does nothing.
"""

from __future__ import annotations

import numpy as np

from costeer.execution.command import Command, Shaping
from costeer.execution.mappings.base import Displacement, InputMapping, MappingContext
from costeer.geometry import Pose
from costeer.geometry.constraints import axis_vector

__all__ = ["Axis1D"]


class Axis1D(InputMapping):
    """Translation along ``axis`` of the target frame, driven by the stick's component on it."""

    kind = "axis_1d"

    def __init__(self, axis: str = "z", shaping: Shaping | None = None):
        super().__init__(shaping)
        axis_vector(Pose.identity(), axis)  # validates the name
        self.axis = axis

    def direction_w(self, ctx: MappingContext) -> np.ndarray:
        """Unit vector of the motion axis in world coordinates."""
        return axis_vector(ctx.T_w_target, self.axis)

    def displacement(self, command: Command, ctx: MappingContext) -> Displacement:
        a = self.direction_w(ctx)
        s = float(self.shaping.shape(np.array([self.axes_in_world(command, ctx) @ a]))[0])
        return Displacement(translation_m=a * (s * self.shaping.max_speed_m_s * ctx.dt_s))
