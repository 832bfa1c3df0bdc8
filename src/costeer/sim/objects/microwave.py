"""The microwave model: a cavity behind a hinged door, held shut by a latch, and a button.

Geometry in the microwave's frame: origin at the bottom centre, +X out through the door,
the control panel (with the push button) on +Y, the hinge on the -Y edge of the door, +Z up.

Mechanics (all in MuJoCo; :mod:`costeer.sim.mechanisms` runs the latch's catch):

- The door hangs on a hinge with a torsion spring that opens it to its stop at
  ``door_open_angle`` (95 degrees by default) and holds it there; pushed shut, it latches.
- The latch is a joint equality constraint that pins the hinge at 0. It lets go when the
  button has travelled ``release_fraction`` of its ``button_stroke`` and catches again when
  the door, having opened, comes back to within 1.5 degrees of shut.
- The button slides in the panel on a preloaded spring: 30% of ``open_button_force`` at rest,
  all of it at full stroke, so releasing takes about ``open_button_force``.

If the instance has a ``button_contact`` frame the button's face sits at that frame's origin
(at rest), pressed along the frame's -Z; otherwise it is centred on the panel.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from costeer.sim.objects.base import BuiltObject, add_box, add_cylinder, pose_of
from costeer.world import Instance

__all__ = ["ARM_ANGLE_RAD", "CATCH_ANGLE_RAD", "RELEASE_FRACTION", "MicrowaveModel"]

RELEASE_FRACTION = 0.95
"""The latch lets go once the button has travelled this fraction of its stroke."""
CATCH_ANGLE_RAD = math.radians(1.5)
"""A closing door within this angle of shut is caught by the latch."""
ARM_ANGLE_RAD = math.radians(10.0)
"""The door must have opened this far before the latch can catch it again."""

_SHELL = (0.86, 0.86, 0.84, 1.0)
_PANEL = (0.20, 0.20, 0.22, 1.0)
_DOOR = (0.30, 0.30, 0.32, 1.0)
_GLASS = (0.08, 0.10, 0.12, 1.0)
_BUTTON = (0.10, 0.65, 0.25, 1.0)


class MicrowaveModel:
    """``_microwave``: a static body with a door, a latch and a push button."""

    defaults: Mapping[str, float] = {
        "width": 0.50,               # along Y [m]
        "depth": 0.36,               # along X [m]
        "height": 0.30,              # [m]
        "wall": 0.015,               # wall thickness [m]
        "panel_width": 0.13,         # control panel on +Y [m]
        "door_thickness": 0.02,      # [m]
        "door_mass": 0.8,            # [kg]
        "door_open_angle": math.radians(95.0),    # stop of the open door [rad]
        "door_torque_shut": 0.35,    # spring torque with the door shut [N m]
        "door_torque_open": 0.12,    # spring torque at the stop [N m]
        "open_button_force": 4.0,    # force that presses the button home [N]
        "button_stroke": 0.006,      # travel of the button [m]
        "button_radius": 0.012,      # [m]
        "button_protrusion": 0.010,  # face in front of the panel at rest [m]
    }

    def build(self, spec: Any, instance: Instance, params: Mapping[str, float],
              facts: frozenset[str]) -> BuiltObject:
        import mujoco

        p = params
        name = instance.name
        pos, quat = pose_of(instance)
        body = spec.worldbody.add_body(name=name, pos=pos, quat=quat)
        D, W, H, t = p["depth"], p["width"], p["height"], p["wall"]
        y_panel = W / 2 - p["panel_width"]
        # Shell: bottom, top, back, outer left wall, divider, solid panel block.
        add_box(body, f"{name}/bottom", (D / 2, W / 2, t / 2), (0, 0, t / 2), _SHELL)
        add_box(body, f"{name}/top", (D / 2, W / 2, t / 2), (0, 0, H - t / 2), _SHELL)
        add_box(body, f"{name}/back", (t / 2, W / 2, H / 2), (-D / 2 + t / 2, 0, H / 2), _SHELL)
        add_box(body, f"{name}/left", (D / 2, t / 2, H / 2), (0, -W / 2 + t / 2, H / 2), _SHELL)
        add_box(body, f"{name}/divider", (D / 2, t / 2, H / 2), (0, y_panel - t / 2, H / 2),
                _SHELL)
        add_box(body, f"{name}/panel", (D / 2, p["panel_width"] / 2, H / 2 - t),
                (0, (y_panel + W / 2) / 2, H / 2), _PANEL)
        cavity = {"cavity_x0": -D / 2 + t, "cavity_x1": D / 2, "cavity_y0": -W / 2 + t,
                  "cavity_y1": y_panel - t, "cavity_z0": t, "cavity_z1": H - t}

        # Door on a hinge at its outer -Y edge; positive angle opens it (axis -Z).
        dt = p["door_thickness"]
        length = y_panel + W / 2
        door = body.add_body(name=f"{name}/door", pos=[D / 2 + dt, -W / 2, 0])
        angle = p["door_open_angle"]
        stiffness = (p["door_torque_shut"] - p["door_torque_open"]) / angle
        hinge = door.add_joint(name=f"{name}/door_hinge", type=mujoco.mjtJoint.mjJNT_HINGE,
                               axis=[0, 0, -1], range=[0, angle], limited=True,
                               stiffness=[stiffness, 0, 0],
                               springref=p["door_torque_shut"] / stiffness,
                               damping=[0.08, 0, 0], armature=0.002)
        hinge.solref_limit = [0.005, 1.0]  # a stiff stop (2.5 physics steps)
        add_box(door, f"{name}/door_panel", (dt / 2, length / 2, H / 2 - 0.002),
                (-dt / 2, length / 2, H / 2), _DOOR, mass=p["door_mass"])
        add_box(door, f"{name}/window", (0.001, length / 2 - 0.04, H / 2 - 0.05),
                (0.0005, length / 2, H / 2), _GLASS, collide=False)
        spec.add_equality(name=f"{name}/latch", type=mujoco.mjtEq.mjEQ_JOINT,
                          name1=f"{name}/door_hinge", active=True)

        # Button: a slider along the button frame's -Z, preloaded spring, stop at the stroke.
        stroke, force = p["button_stroke"], p["open_button_force"]
        k = 0.7 * force / stroke
        preload_m = 0.3 * force / k
        face, normal = self._button_face(instance, p, y_panel)
        R = _frame_with_z(normal)
        button = body.add_body(name=f"{name}/button", pos=face.tolist(),
                               quat=_quat_of(R).tolist())
        slide = button.add_joint(name=f"{name}/button_slide", type=mujoco.mjtJoint.mjJNT_SLIDE,
                         axis=[0, 0, -1], range=[0, stroke], limited=True,
                         stiffness=[k, 0, 0], springref=-preload_m, damping=[0.5, 0, 0],
                         armature=0.05)
        slide.solref_limit = [0.005, 1.0]
        depth = p["button_protrusion"] + stroke
        add_cylinder(button, f"{name}/button_cap", p["button_radius"], depth / 2,
                     (0, 0, -depth / 2), _BUTTON, mass=0.01, friction=[0.8, 0.005, 0.0001])
        # Both moving parts are children of a body welded to the world, which MuJoCo's
        # parent-child filter does not cover: exclude their contacts with the shell.
        spec.add_exclude(bodyname1=name, bodyname2=f"{name}/door")
        spec.add_exclude(bodyname1=name, bodyname2=f"{name}/button")
        initially_open = 0.0 if f"(enclosed {name})" in facts else 1.0
        params_out = {**p, **cavity, "button_spring_k": k, "initially_open": initially_open}
        return BuiltObject(name, "_microwave", params_out, {
            "door_joint": f"{name}/door_hinge",
            "button_joint": f"{name}/button_slide",
            "latch": f"{name}/latch",
            "door": f"{name}/door",
            "button": f"{name}/button",
        })

    @staticmethod
    def _button_face(instance: Instance, p: Mapping[str, float],
                     y_panel: float) -> tuple[np.ndarray, np.ndarray]:
        spec = instance.frames.get("button_contact")
        if spec is not None and spec.link is None and spec.relative_to in (None, instance.name):
            return spec.offset.translation_m.copy(), spec.offset.axis("z").copy()
        face = np.array([p["depth"] / 2 + p["button_protrusion"],
                         (y_panel + p["width"] / 2) / 2, p["height"] / 3])
        return face, np.array([1.0, 0.0, 0.0])


def _frame_with_z(z: np.ndarray) -> np.ndarray:
    z = z / np.linalg.norm(z)
    helper = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _quat_of(R: np.ndarray) -> np.ndarray:
    from costeer.geometry.se3 import quat_from_matrix

    return quat_from_matrix(R)
