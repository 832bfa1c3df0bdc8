"""The active constraint of an SCT state as drawable geometry (triangle meshes, segments).

An operator must see the allowed region: a cone opening from the target along its axis, a line
through the target, a plane through it, a box or a sphere around it. The shapes are plain
numpy arrays in world coordinates so that they can be tested without a browser; the viewer
only uploads them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry import Pose
from costeer.geometry.constraints.base import axis_vector
from costeer.sct import ConstraintSpec

__all__ = ["Shape", "constraint_shape"]

CONE_LENGTH_M = 0.20
"""How far from its apex a cone is drawn [m]."""
LINE_HALF_LENGTH_M = 0.20
PLANE_HALF_SIZE_M = 0.15


@dataclass(frozen=True, eq=False)
class Shape:
    """Geometry of one constraint: a translucent mesh and/or line segments, world frame."""

    kind: str
    vertices: np.ndarray
    """(N, 3) mesh vertices [m]; empty for a line."""
    faces: np.ndarray
    """(M, 3) vertex indices."""
    segments: np.ndarray
    """(K, 2, 3) line segments [m] (the line itself, a cone's rim, a plane's border)."""


def _basis(axis_w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors orthogonal to ``axis_w`` and to each other."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis_w[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(axis_w, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(axis_w, u)


def _ring_segments(points: np.ndarray) -> np.ndarray:
    return np.stack([points, np.roll(points, -1, axis=0)], axis=1)


def _cone(apex: np.ndarray, axis_w: np.ndarray, half_angle: float, n: int = 32) -> Shape:
    u, v = _basis(axis_w)
    radius = CONE_LENGTH_M * np.tan(half_angle)
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    rim = apex + CONE_LENGTH_M * axis_w + radius * (np.outer(np.cos(t), u) + np.outer(np.sin(t), v))
    vertices = np.vstack([apex, rim])
    faces = np.array([[0, 1 + i, 1 + (i + 1) % n] for i in range(n)])
    spokes = np.array([[apex, rim[i]] for i in range(0, n, n // 4)])
    return Shape("cone", vertices, faces, np.concatenate([_ring_segments(rim), spokes]))


def _plane(origin: np.ndarray, normal_w: np.ndarray) -> Shape:
    u, v = _basis(normal_w)
    s = PLANE_HALF_SIZE_M
    corners = np.array([origin + s * (a * u + b * v) for a, b in ((-1, -1), (1, -1), (1, 1),
                                                                   (-1, 1))])
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    return Shape("plane", corners, faces, _ring_segments(corners))


def _box(T: Pose, half: np.ndarray) -> Shape:
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    vertices = np.array([T.transform_point(s * half) for s in signs])
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8)
             if np.sum(signs[a] != signs[b]) == 1]
    return Shape("box", vertices, faces, np.array([[vertices[a], vertices[b]] for a, b in edges]))


def _sphere(center: np.ndarray, radius: float, n: int = 32) -> Shape:
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    rings = []
    for u, v in ((np.eye(3)[0], np.eye(3)[1]), (np.eye(3)[0], np.eye(3)[2]),
                 (np.eye(3)[1], np.eye(3)[2])):
        rings.append(_ring_segments(center + radius * (np.outer(np.cos(t), u)
                                                       + np.outer(np.sin(t), v))))
    return Shape("sphere", np.zeros((0, 3)), np.zeros((0, 3), int), np.concatenate(rings))


def constraint_shape(spec: ConstraintSpec, T_w_target: Pose) -> Shape | None:
    """The drawable shape of ``spec`` defined by the target frame; None for no constraint."""
    p = np.asarray(T_w_target.translation_m, dtype=float)
    kind = spec.kind
    if kind == "none":
        return None
    if kind == "orientation_limit":
        # A cone of allowed directions of the actuated axis, drawn at the target.
        angle = float(spec.params.get("max_angle_rad", 0.3))
        return _cone(p, axis_vector(T_w_target, spec.axis), min(max(angle, 0.02), 1.5))
    if kind == "cone":
        angle = float(spec.params.get("half_angle_rad", 0.35))
        return _cone(p, axis_vector(T_w_target, spec.axis), min(max(angle, 0.02), 1.5))
    if kind == "line":
        a = axis_vector(T_w_target, spec.axis)
        seg = np.array([[p - LINE_HALF_LENGTH_M * a, p + LINE_HALF_LENGTH_M * a]])
        return Shape("line", np.zeros((0, 3)), np.zeros((0, 3), int), seg)
    if kind == "plane":
        return _plane(p, axis_vector(T_w_target, spec.axis))
    if kind == "box":
        half = np.array([float(spec.params.get(k, 0.05)) for k in ("hx_m", "hy_m", "hz_m")])
        return _box(T_w_target, half)
    if kind == "sphere":
        return _sphere(p, float(spec.params.get("radius_m", 0.05)))
    return None
