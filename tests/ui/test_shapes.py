"""Constraint geometry: the drawn shape is where the constraint is."""

from __future__ import annotations

import numpy as np

from costeer.geometry import Pose
from costeer.geometry.constraints.cone import Cone
from costeer.sct import ConstraintSpec
from costeer.ui.shapes import CONE_LENGTH_M, constraint_shape

T = Pose.from_xyz_rpy([0.6, 0.1, 0.8], [0.3, -0.2, 1.0])


def test_cone_opens_from_the_target_along_its_axis() -> None:
    shape = constraint_shape(ConstraintSpec("cone", "z", {"half_angle_rad": 0.35}), T)
    assert shape is not None and shape.kind == "cone"
    assert np.allclose(shape.vertices[0], T.translation_m)
    cone = Cone.from_frame(T, "z", 0.35)
    for rim in shape.vertices[1:]:
        v = rim - T.translation_m
        assert np.isclose(v @ T.axis("z"), CONE_LENGTH_M)
        angle = np.arccos(v @ T.axis("z") / np.linalg.norm(v))
        assert np.isclose(angle, 0.35)
        assert np.allclose(cone.project_point(rim), rim, atol=1e-9)  # on the boundary


def test_line_runs_through_the_target_along_the_axis() -> None:
    shape = constraint_shape(ConstraintSpec("line", "-x"), T)
    assert shape is not None and len(shape.faces) == 0
    a, b = shape.segments[0]
    assert np.allclose((a + b) / 2, T.translation_m)
    d = (b - a) / np.linalg.norm(b - a)
    assert np.isclose(abs(d @ T.axis("x")), 1.0)


def test_plane_is_normal_to_the_axis() -> None:
    shape = constraint_shape(ConstraintSpec("plane", "y"), T)
    assert shape is not None
    offsets = shape.vertices - T.translation_m
    assert np.allclose(offsets @ T.axis("y"), 0.0)


def test_box_and_sphere_and_none() -> None:
    box = constraint_shape(ConstraintSpec("box", "z", {"hx_m": 0.1, "hy_m": 0.2, "hz_m": 0.3}), T)
    assert box is not None and len(box.segments) == 12
    local = np.array([T.inverse().transform_point(v) for v in box.vertices])
    assert np.allclose(np.abs(local), [0.1, 0.2, 0.3])
    sphere = constraint_shape(ConstraintSpec("sphere", "z", {"radius_m": 0.05}), T)
    assert sphere is not None
    assert np.allclose(np.linalg.norm(sphere.segments.reshape(-1, 3) - T.translation_m, axis=1),
                       0.05)
    assert constraint_shape(ConstraintSpec("none"), T) is None
