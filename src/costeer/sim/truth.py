"""Ground truth of the simulation, for tests and for execution's "agrees with physics" checks.

Only the simulation knows these exactly (a real robot would estimate them by perception):
door angles, latch states, object poses, containment, support and contacts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from costeer.errors import WorldError, format_choices
from costeer.geometry import Pose
from costeer.objects.state import resting_on
from costeer.sim.compile import BuiltObject

if TYPE_CHECKING:
    from costeer.sim.simulation import Simulation

__all__ = ["Contact", "GroundTruth"]


@dataclass(frozen=True)
class Contact:
    """One active contact between two bodies."""

    body1: str
    body2: str
    geom1: str
    geom2: str
    normal_force_n: float
    """Normal force magnitude [N]."""
    position_w: tuple[float, float, float]
    """Contact point in world coordinates [m]."""


class GroundTruth:
    """Read-only queries on a :class:`Simulation`'s current state."""

    def __init__(self, sim: Simulation):
        self._sim = sim

    def _object(self, name: str) -> BuiltObject:
        objects = self._sim.scene.objects
        if name not in objects:
            raise WorldError(f"no object instance {name!r}; "
                             f"{format_choices(name, objects, 'instances')}")
        return objects[name]

    # -- joints and latches ---------------------------------------------------------------
    def joint_position(self, instance: str, joint: str) -> float:
        """A hinge [rad] or slide [m] of an object's template, now."""
        built = self._object(instance)
        built.object.joint(joint)  # a clear error for a joint the template lacks
        jnt = self._sim.model.joint(built.element(joint))
        return float(self._sim.data.qpos[jnt.qposadr[0]])

    def door_angle_rad(self, instance: str) -> float:
        """The ``door_hinge`` of a microwave (or any template with a joint of that name)."""
        return self.joint_position(instance, "door_hinge")

    def button_travel_m(self, instance: str) -> float:
        return self.joint_position(instance, "button_slide")

    def latched(self, instance: str, latch: str | None = None) -> bool:
        """True when the latch (the object's first, by default) is engaged."""
        built = self._object(instance)
        names = [la.name for la in built.object.latches()]
        if latch is None and names:
            latch = names[0]
        if latch not in names:
            raise WorldError(f"{instance!r} has no latch {latch!r}; "
                             f"{format_choices(str(latch), names, 'latches')}")
        return self._sim.latches[(instance, latch)].engaged(self._sim.data)

    # -- objects --------------------------------------------------------------------------
    def object_pose(self, name: str) -> Pose:
        """``T_world_instance`` now (objects on free joints move; static ones do not)."""
        if name in self._sim.scene.robots:
            return self._sim.frame_pose(name)
        self._object(name)
        return self._sim.body_pose(name)

    def is_inside(self, obj: str, container: str, margin_m: float = 0.0,
                  region: str | None = None) -> bool:
        """True when ``obj``'s origin is within a region (the first, by default) of
        ``container``'s template, grown by ``margin_m`` in X and Y."""
        built = self._object(container)
        regions = {r.name: r for r in built.object.regions}
        name = region or next(iter(regions), None)
        if name not in regions:
            raise WorldError(f"{container!r} has no region {region!r}; "
                             f"{format_choices(str(region), regions, 'regions')}")
        r = regions[str(name)]
        T_world_link = self._sim.body_pose(built.body(r.link))
        p = T_world_link.inverse().transform_point(self.object_pose(obj).translation_m)
        grow = np.array([margin_m, margin_m, 0.0])
        lo = np.asarray(r.min_m, dtype=float) - grow
        hi = np.asarray(r.max_m, dtype=float) + grow
        return bool(np.all(lo <= p) and np.all(p <= hi))

    def is_on(self, obj: str, surface: str) -> bool:
        """True when ``obj`` rests on one of ``surface``'s supports (its template's)."""
        built = self._object(surface)
        if not built.object.supports:
            with_supports = [n for n, o in self._sim.scene.objects.items() if o.object.supports]
            raise WorldError(f"{surface!r} has no support surface in its template; "
                             f"{format_choices(surface, with_supports, 'surfaces')}")
        states = self._sim.object_states()
        return surface in resting_on(obj, {surface: built.object}, states)

    # -- contacts -------------------------------------------------------------------------
    def contacts(self) -> list[Contact]:
        import mujoco

        m, d = self._sim.model, self._sim.data
        out = []
        force = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            mujoco.mj_contactForce(m, d, i, force)
            out.append(Contact(m.body(m.geom_bodyid[c.geom1]).name,
                               m.body(m.geom_bodyid[c.geom2]).name,
                               m.geom(c.geom1).name, m.geom(c.geom2).name,
                               float(abs(force[0])),
                               (float(c.pos[0]), float(c.pos[1]), float(c.pos[2]))))
        return out

    def in_contact(self, a: str, b: str) -> bool:
        """True when any body whose name is ``a`` or starts with ``a/`` touches one of ``b``.

        Instance names cover all their bodies (``lab_microwave`` includes its door and
        button; ``edan_arm`` the whole robot); full body names select one body.
        """
        def match(body: str, name: str) -> bool:
            return body == name or body.startswith(name + "/")

        return any((match(c.body1, a) and match(c.body2, b)) or
                   (match(c.body1, b) and match(c.body2, a)) for c in self.contacts())
