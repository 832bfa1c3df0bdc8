"""An object's rotational symmetry, from its template, and the turns a grasp may use.

A template's ``symmetry: {axis: z, except: [handle0, ...]}`` says the object looks the same
turned about its ``axis`` (through the object's origin), but for the ``except`` shapes (a mug's
handle). A grasp authored in the object's frame (an object-robot set: pre-grasp, grasp) then
has symmetric copies: the same grasp turned about the axis. Copies are usable only while the
excepted shapes stay clear of the hand: :func:`clear_turns` keeps the turns that leave every
point of the excepted shapes at least :data:`HAND_CLEARANCE_RAD` (around the axis) from the
direction the hand comes from, i.e. behind the body, outside the fingers' reach. Which copy to
use (reachable, nearest the arm) is the motion layer's choice
(:mod:`costeer.motion.symmetric_grasp`); this module is pure geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from costeer.geometry import Pose, rotation_exp
from costeer.objects.library import library_for
from costeer.objects.resolve import resolve
from costeer.objects.shapes import shapes_at
from costeer.world.model import World

__all__ = ["HAND_CLEARANCE_RAD", "TURN_STEP_RAD", "Symmetry", "clear_turns", "symmetry_of"]

HAND_CLEARANCE_RAD = math.radians(120.0)
"""How far (around the axis) the excepted shapes must stay from the hand's side. A parallel
gripper closing across the body touches it at +-90 deg from its approach and its fingertips
reach a little past the axis; a handle 120 deg or more from the approach is behind them (the
Panda's pads on a 35 mm mug clear a 32 mm handle from about 115 deg)."""
TURN_STEP_RAD = math.radians(10.0)
"""Spacing of the candidate turns."""

_AXES = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True, eq=False)
class Symmetry:
    """An instance's symmetry axis and the points of the shapes that break it."""

    instance: str
    axis: str
    """``x``, ``y`` or ``z`` of the object's frame (through its origin)."""
    except_points_m: np.ndarray
    """(n, 3) corners of the excepted shapes in the object's frame (empty: fully symmetric)."""

    def turn(self, angle_rad: float) -> Pose:
        """``T_object_turned``: the rotation by ``angle_rad`` about the axis."""
        e = np.zeros(3)
        e[_AXES[self.axis]] = angle_rad
        return Pose(rotation_exp(e), np.zeros(3))

    def azimuth(self, point_m: np.ndarray) -> float:
        """The angle of a point (object frame) around the axis [rad]."""
        i = _AXES[self.axis]
        a, b = (i + 1) % 3, (i + 2) % 3
        return math.atan2(float(point_m[b]), float(point_m[a]))


def _corners(kind: str, size_m: tuple[float, ...], T_object_shape: Pose) -> np.ndarray:
    if kind == "box":
        half = 0.5 * np.asarray(size_m[:3], dtype=float)
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        local = signs * half
    else:  # a round shape: its rim in its own x-y plane (radius first)
        r = float(size_m[0])
        local = np.array([[r * math.cos(a), r * math.sin(a), 0.0]
                          for a in np.linspace(0.0, 2 * math.pi, 8, endpoint=False)])
    return np.array([T_object_shape.transform_point(p) for p in local])


def symmetry_of(world: World, instance: str) -> Symmetry | None:
    """The symmetry the instance's template declares, or None (no template or none given)."""
    inst = world.instance(instance)
    if inst.is_robot:
        return None
    template = library_for(world).template_for(world, inst.class_name)
    if template is None or not template.symmetry:
        return None
    axis = str(template.symmetry.get("axis", "z"))
    if axis not in _AXES:
        return None
    excepted = {str(s) for s in template.symmetry.get("except", ())}
    points: list[np.ndarray] = []
    if excepted:
        model = resolve(template, inst, world.source)
        for shape in shapes_at(model, Pose.identity(), collides_only=False):
            if shape.name.split("/", 1)[-1] in excepted:
                points.extend(_corners(shape.kind, shape.size_m, shape.T_world_shape))
    return Symmetry(instance, axis, np.array(points, dtype=float).reshape(-1, 3))


def _gap(a: float, b: float) -> float:
    """The unsigned angle between two azimuths [rad], in [0, pi]."""
    return abs(math.remainder(a - b, 2 * math.pi))


def clear_turns(symmetry: Symmetry, approach_m: np.ndarray,
                clearance_rad: float = HAND_CLEARANCE_RAD,
                step_rad: float = TURN_STEP_RAD) -> tuple[float, ...]:
    """The turns (rad, nearest 0 first) whose copy keeps the excepted shapes clear of a hand
    at ``approach_m`` (a grasp frame's position in the object's frame). The authored grasp
    (turn 0) always comes first: the author's word stands even when it is closer."""
    hand = symmetry.azimuth(approach_m)
    marks = [symmetry.azimuth(p) for p in symmetry.except_points_m]
    n = round(math.pi / step_rad)
    turns = sorted({k * step_rad for k in range(-n + 1, n + 1)}, key=lambda t: (abs(t), t))
    out = [0.0]
    for t in turns[1:]:
        if all(_gap(hand + t, m) >= clearance_rad for m in marks):
            out.append(t)
    return tuple(out)
