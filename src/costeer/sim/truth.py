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

    def _object(self, name: str, model: str | None = None):
        objects = self._sim.scene.objects
        if name not in objects or (model and objects[name].model != model):
            valid = [n for n, o in objects.items() if model is None or o.model == model]
            raise WorldError(f"no {model or 'object'} instance {name!r}; "
                             f"{format_choices(name, valid, 'instances')}")
        return objects[name]

    # -- microwave --------------------------------------------------------------------------
    def door_angle_rad(self, microwave: str) -> float:
        built = self._object(microwave, "_microwave")
        joint = self._sim.model.joint(built.parts["door_joint"])
        return float(self._sim.data.qpos[joint.qposadr[0]])

    def button_travel_m(self, microwave: str) -> float:
        built = self._object(microwave, "_microwave")
        joint = self._sim.model.joint(built.parts["button_joint"])
        return float(self._sim.data.qpos[joint.qposadr[0]])

    def latched(self, microwave: str) -> bool:
        self._object(microwave, "_microwave")
        latch = self._sim.latches[microwave]
        return bool(self._sim.data.eq_active[latch.eq_id])

    # -- objects --------------------------------------------------------------------------
    def object_pose(self, name: str) -> Pose:
        """``T_world_instance`` now (objects on free joints move; static ones do not)."""
        if name in self._sim.scene.robots:
            return self._sim.frame_pose(name)
        self._object(name)
        return self._sim.body_pose(name)

    def is_inside(self, obj: str, microwave: str, margin_m: float = 0.0) -> bool:
        """True when ``obj``'s origin (bottom centre) is within the microwave's cavity."""
        p = self._in_frame_of(obj, microwave)
        c = self._object(microwave, "_microwave").params
        return bool(c["cavity_x0"] - margin_m <= p[0] <= c["cavity_x1"] + margin_m
                    and c["cavity_y0"] - margin_m <= p[1] <= c["cavity_y1"] + margin_m
                    and c["cavity_z0"] - 0.01 <= p[2] <= c["cavity_z1"])

    def is_on(self, obj: str, surface: str, tol_m: float = 0.01) -> bool:
        """True when ``obj`` rests upright on ``surface``: on its table top (within its
        footprint, bottom at the top's height) or on a microwave's cavity floor."""
        built = self._object(surface)
        if built.model == "_microwave":
            p = self._in_frame_of(obj, surface)
            return self.is_inside(obj, surface) and abs(p[2] - built.params["cavity_z0"]) < tol_m
        if built.model != "_table":
            raise WorldError(f"{surface!r} is not a surface (a table or a microwave)")
        p = self._in_frame_of(obj, surface)
        prm = built.params
        upright = self.object_pose(obj).axis("z")[2] > np.cos(np.radians(10))
        return bool(abs(p[0]) <= prm["depth"] / 2 and abs(p[1]) <= prm["width"] / 2
                    and abs(p[2] - prm["height"]) < tol_m and upright)

    def _in_frame_of(self, obj: str, holder: str) -> np.ndarray:
        T_world_holder = self._sim.body_pose(holder)
        return T_world_holder.inverse().transform_point(self.object_pose(obj).translation_m)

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
