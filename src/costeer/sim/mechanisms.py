"""Mechanisms the physics alone does not provide: the microwave's latch catch.

The latch itself is physical (a joint equality constraint holds the door's hinge, so a
closed door resists pulls like a real catch); what is scripted is only when the catch
engages, as a real catch's geometry would decide: it lets go when the button reaches
``RELEASE_FRACTION`` of its stroke, and grips again when a door that has opened past
``ARM_ANGLE_RAD`` comes back within ``CATCH_ANGLE_RAD`` of shut with the button released.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from costeer.sim.objects import BuiltObject
from costeer.sim.objects.microwave import ARM_ANGLE_RAD, CATCH_ANGLE_RAD, RELEASE_FRACTION

__all__ = ["Latch"]


@dataclass
class Latch:
    """The catch of one microwave door; :meth:`update` runs after every physics step."""

    door_qpos: int
    button_qpos: int
    eq_id: int
    stroke_m: float
    armed: bool = False
    """True once the released door has opened far enough to be caught again."""

    @classmethod
    def of(cls, model: Any, built: BuiltObject) -> Latch:
        door = model.joint(built.parts["door_joint"])
        button = model.joint(built.parts["button_joint"])
        return cls(int(door.qposadr[0]), int(button.qposadr[0]),
                   int(model.equality(built.parts["latch"]).id), built.params["button_stroke"])

    def set(self, data: Any, latched: bool) -> None:
        data.eq_active[self.eq_id] = 1 if latched else 0
        self.armed = not latched and data.qpos[self.door_qpos] > ARM_ANGLE_RAD

    def update(self, data: Any) -> None:
        door = data.qpos[self.door_qpos]
        button = data.qpos[self.button_qpos]
        if data.eq_active[self.eq_id]:
            if button >= RELEASE_FRACTION * self.stroke_m:
                data.eq_active[self.eq_id] = 0
                self.armed = False
            return
        if door > ARM_ANGLE_RAD:
            self.armed = True
        elif self.armed and door < CATCH_ANGLE_RAD and button < 0.5 * self.stroke_m:
            data.eq_active[self.eq_id] = 1
            self.armed = False
