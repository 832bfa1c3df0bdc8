"""3-D translation: the stick moves the actuated frame like a cursor; its rotation is held."""

from __future__ import annotations

from costeer.execution.command import Command
from costeer.execution.mappings.base import Displacement, InputMapping, MappingContext

__all__ = ["Translation3D"]


class Translation3D(InputMapping):
    """Full stick moves the actuated frame at ``max_speed_m_s`` in the stick's direction."""

    kind = "translation_3d"

    def displacement(self, command: Command, ctx: MappingContext) -> Displacement:
        v = self.shaping.shape(self.axes_in_world(command, ctx))
        return Displacement(translation_m=v * (self.shaping.max_speed_m_s * ctx.dt_s))
