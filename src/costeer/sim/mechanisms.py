"""Mechanisms the physics alone does not provide: latch catches and detents, from templates.

A latch itself is physical (a joint equality constraint holds the joint, so a closed door
resists pulls like a real catch); what is scripted is only when the catch engages, as a real
catch's geometry would decide: it lets go when the release joint (a button) reaches
``release_at``, and grips again when a joint that has opened past ``arm_above`` comes back
below ``catch_below`` with the release joint back below ``rearm_below``. A detent is a
position-dependent force on its joint. The numbers come from the template
(``docs/object-templates.md``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from costeer.objects import Detent as DetentSpec
from costeer.objects import Latch as LatchSpec
from costeer.sim.compile import BuiltObject

__all__ = ["Detent", "Latch"]


@dataclass
class Latch:
    """The catch of one latch; :meth:`update` runs after every physics step."""

    instance: str
    name: str
    joint_qpos: int
    release_qpos: int
    eq_id: int
    release_at: float
    rearm_below: float
    arm_above: float
    catch_below: float
    armed: bool = False
    """True once the released joint has opened far enough to be caught again."""

    @classmethod
    def of(cls, model: Any, built: BuiltObject, spec: LatchSpec) -> Latch:
        joint = model.joint(built.element(spec.joint))
        release = model.joint(built.element(spec.release))
        return cls(built.instance, spec.name, int(joint.qposadr[0]), int(release.qposadr[0]),
                   int(model.equality(built.element(spec.name)).id), float(spec.release_at),
                   float(spec.rearm_below), float(spec.arm_above), float(spec.catch_below))

    def engaged(self, data: Any) -> bool:
        return bool(data.eq_active[self.eq_id])

    def set(self, data: Any, latched: bool) -> None:
        data.eq_active[self.eq_id] = 1 if latched else 0
        self.armed = not latched and data.qpos[self.joint_qpos] > self.arm_above

    def update(self, data: Any) -> None:
        q = data.qpos[self.joint_qpos]
        release = data.qpos[self.release_qpos]
        if data.eq_active[self.eq_id]:
            if release >= self.release_at:
                data.eq_active[self.eq_id] = 0
                self.armed = False
            return
        if q > self.arm_above:
            self.armed = True
        elif self.armed and q < self.catch_below and release < self.rearm_below:
            data.eq_active[self.eq_id] = 1
            self.armed = False


@dataclass
class Detent:
    """A detent's force on its joint, set after every physics step for the next one."""

    qpos: int
    dof: int
    at: float
    width: float
    force: float

    @classmethod
    def of(cls, model: Any, built: BuiltObject, spec: DetentSpec) -> Detent:
        joint = model.joint(built.element(spec.joint))
        return cls(int(joint.qposadr[0]), int(joint.dofadr[0]), float(spec.at),
                   float(spec.width), float(spec.force))

    def generalized_force(self, q: float) -> float:
        """Towards ``at``: rising to ``force`` at ``width / 2``, zero beyond ``width``."""
        e = q - self.at
        d = abs(e)
        if d >= self.width:
            return 0.0
        half = self.width / 2
        magnitude = self.force * (d / half if d <= half else (self.width - d) / half)
        return -magnitude if e > 0 else magnitude

    def update(self, data: Any) -> None:
        data.qfrc_applied[self.dof] = self.generalized_force(float(data.qpos[self.qpos]))
