"""The mug model: a cylinder with a handle, a free body with realistic mass and friction."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from costeer.sim.objects.base import BuiltObject, add_box, add_cylinder, add_free_body
from costeer.world import Instance

__all__ = ["MugModel"]

_RED = (0.75, 0.08, 0.08, 1.0)
_INSIDE = (0.25, 0.03, 0.03, 1.0)


class MugModel:
    """``_container`` / ``_mug``: origin at the bottom centre, handle on +X, +Z up.

    The body is a solid cylinder for contact (a grasp closes on its wall; nothing is poured),
    90% of the mass; the handle (a U of three bars) carries the rest. Ceramic on wood slides
    at a friction coefficient of about 0.5-0.7; the gripper's rubber pads set their own.
    """

    defaults: Mapping[str, float] = {
        "radius": 0.035,    # outer radius [m]
        "height": 0.10,     # [m]
        "mass": 0.25,       # [kg] (an empty ceramic mug)
        "friction": 0.6,    # sliding friction of the glaze
    }

    def build(self, spec: Any, instance: Instance, params: Mapping[str, float],
              facts: frozenset[str]) -> BuiltObject:
        name = instance.name
        body = add_free_body(spec, instance)
        r, h, m = params["radius"], params["height"], params["mass"]
        friction = [params["friction"], 0.005, 0.0001]
        add_cylinder(body, f"{name}/wall", r, h / 2, (0, 0, h / 2), _RED, mass=0.9 * m,
                     friction=friction, condim=4)
        add_cylinder(body, f"{name}/inside", 0.85 * r, 0.001, (0, 0, h - 0.0005), _INSIDE,
                     collide=False)
        bar, reach = 0.005, 0.032
        lo, hi = 0.25 * h, 0.8 * h
        for i, z in enumerate((lo, hi)):
            add_box(body, f"{name}/handle{i}", (reach / 2, bar, bar), (r + reach / 2 - 0.003, 0, z),
                    _RED, mass=0.03 * m, friction=friction)
        add_box(body, f"{name}/handle2", (bar, bar, (hi - lo) / 2 + bar),
                (r + reach - 0.003, 0, (lo + hi) / 2), _RED, mass=0.04 * m, friction=friction)
        return BuiltObject(name, "_mug", params, {"free_joint": f"{name}/free", "body": name})
