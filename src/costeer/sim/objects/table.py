"""The table model: a top at the instance's height on four legs; a static body."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from costeer.sim.objects.base import BuiltObject, add_box, pose_of
from costeer.world import Instance

__all__ = ["TableModel"]

_WOOD = (0.62, 0.45, 0.30, 1.0)
_LEG = (0.35, 0.28, 0.22, 1.0)


class TableModel:
    """``_table``: origin on the floor at the centre of the top's footprint, +Z up."""

    defaults: Mapping[str, float] = {
        "height": 0.72,      # top surface above the floor [m]
        "depth": 0.60,       # extent along the table's X [m]
        "width": 1.20,       # extent along the table's Y [m]
        "thickness": 0.03,   # top slab [m]
        "friction": 0.6,     # sliding friction of the top (varnished wood)
    }

    def build(self, spec: Any, instance: Instance, params: Mapping[str, float],
              facts: frozenset[str]) -> BuiltObject:
        name = instance.name
        pos, quat = pose_of(instance)
        body = spec.worldbody.add_body(name=name, pos=pos, quat=quat)
        h, d, w, t = params["height"], params["depth"], params["width"], params["thickness"]
        add_box(body, f"{name}/top", (d / 2, w / 2, t / 2), (0, 0, h - t / 2), _WOOD,
                friction=[params["friction"], 0.005, 0.0001])
        leg = 0.025
        for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
            add_box(body, f"{name}/leg{i}", (leg, leg, (h - t) / 2),
                    (sx * (d / 2 - 0.05), sy * (w / 2 - 0.05), (h - t) / 2), _LEG)
        return BuiltObject(name, "_table", params, {"top": f"{name}/top"})
