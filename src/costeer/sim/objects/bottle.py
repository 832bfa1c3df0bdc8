"""The bottle model: a free body (cylindrical body, shoulder and neck) to pour from.

Pouring is not simulated as liquid: nothing flows out. A pour is measured geometrically from
the ground truth, by the tilt of the bottle's axis while its mouth (the tip) is over the cup
(see ``docs/pouring.md``). The body is solid for contact, so a side grasp closes on its wall
exactly as on the mug.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from costeer.sim.objects.base import BuiltObject, add_cylinder, add_free_body
from costeer.world import Instance

__all__ = ["BottleModel"]

_GREEN = (0.10, 0.45, 0.20, 0.9)
_CAP = (0.85, 0.85, 0.80, 1.0)


class BottleModel:
    """``_bottle``: origin at the bottom centre, +Z along the axis to the mouth.

    Three coaxial cylinders: the body (``radius`` x ``body_height``, 85% of the mass), a
    short shoulder (half-way between body and neck radius) and the neck (``neck_radius`` x
    ``neck_height``). The mouth is at ``body_height + neck_height`` on the axis; a world file
    puts the bottle's ``tip`` frame there. Defaults: a half-litre glass bottle with about
    0.3 l left in it (0.45 kg); glass on wood slides at a friction coefficient of about 0.5.
    """

    defaults: Mapping[str, float] = {
        "radius": 0.032,        # body radius [m] (fits the Panda's 0.08 m opening)
        "body_height": 0.15,    # [m], including the shoulder
        "neck_radius": 0.012,   # [m]
        "neck_height": 0.05,    # [m]
        "mass": 0.45,           # [kg]
        "friction": 0.5,        # sliding friction of the glass
    }

    def build(self, spec: Any, instance: Instance, params: Mapping[str, float],
              facts: frozenset[str]) -> BuiltObject:
        name = instance.name
        body = add_free_body(spec, instance)
        r, h, m = params["radius"], params["body_height"], params["mass"]
        rn, hn = params["neck_radius"], params["neck_height"]
        friction = [params["friction"], 0.005, 0.0001]
        shoulder_m = min(0.02, 0.25 * h)
        main_m = h - shoulder_m
        add_cylinder(body, f"{name}/body", r, main_m / 2, (0, 0, main_m / 2), _GREEN,
                     mass=0.85 * m, friction=friction, condim=4)
        add_cylinder(body, f"{name}/shoulder", (r + rn) / 2, shoulder_m / 2,
                     (0, 0, main_m + shoulder_m / 2), _GREEN, mass=0.08 * m,
                     friction=friction, condim=4)
        add_cylinder(body, f"{name}/neck", rn, hn / 2, (0, 0, h + hn / 2), _GREEN,
                     mass=0.07 * m, friction=friction, condim=4)
        add_cylinder(body, f"{name}/mouth", rn * 1.05, 0.002, (0, 0, h + hn - 0.002), _CAP,
                     collide=False)
        params = {**params, "tip_height": h + hn}
        return BuiltObject(name, "_bottle", params, {"free_joint": f"{name}/free", "body": name})
