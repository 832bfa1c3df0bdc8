"""Coupled mapping: translation input drives a rotation about a frame (pouring).

The paper's bottle example: while pouring, the bottle's tip keeps its position and the
person's stick tilts the bottle. The stick's component along ``input_axis`` of the target
frame (for a cup: towards the cup, or down) becomes a rotation about ``rotation_axis`` of the
target frame, pivoting about the actuated frame's origin (the tip), at ``max_rate_rad_s``.
"""

from __future__ import annotations

import numpy as np

from costeer.execution.command import Command, Shaping
from costeer.execution.mappings.base import Displacement, InputMapping, MappingContext
from costeer.geometry import Pose
from costeer.geometry.constraints import axis_vector

__all__ = ["CoupledRotation"]


class CoupledRotation(InputMapping):
    """Stick along ``input_axis`` -> rotation about ``rotation_axis`` (both target-frame axes)."""

    kind = "coupled_rotation"

    def __init__(self, input_axis: str = "-z", rotation_axis: str = "y",
                 shaping: Shaping | None = None):
        super().__init__(shaping)
        for name in (input_axis, rotation_axis):
            axis_vector(Pose.identity(), name)  # validates the name
        self.input_axis = input_axis
        self.rotation_axis = rotation_axis

    def displacement(self, command: Command, ctx: MappingContext) -> Displacement:
        u = axis_vector(ctx.T_w_target, self.input_axis)
        s = float(self.shaping.shape(np.array([self.axes_in_world(command, ctx) @ u]))[0])
        if s == 0.0:
            return Displacement()
        w = axis_vector(ctx.T_w_target, self.rotation_axis)
        angle = s * self.shaping.max_rate_rad_s * ctx.dt_s
        return Displacement(rotation_rad=w * angle, pivot_m=ctx.T_w_actuated.translation_m)
