"""Properties of the active constraints: projection is idempotent, lands inside, is closest."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from costeer.geometry import (
    Box,
    Cone,
    Constraint,
    Line,
    OrientationLimit,
    Plane,
    Pose,
    Sphere,
    Unconstrained,
    rotation_exp,
)

coord = st.floats(-2.0, 2.0, allow_nan=False, allow_infinity=False)
vec3 = st.tuples(coord, coord, coord).map(np.array)
unit3 = vec3.filter(lambda v: np.linalg.norm(v) > 1e-3).map(lambda v: v / np.linalg.norm(v))
rotvec = st.tuples(*(st.floats(-3.1, 3.1, allow_nan=False),) * 3).map(np.array)
poses = st.builds(lambda w, p: Pose(rotation_exp(w), p), rotvec, vec3)

cones = st.builds(Cone, vec3, unit3, st.floats(0.05, 1.5))
lines = st.builds(Line, vec3, unit3)
planes = st.builds(Plane, vec3, unit3)
boxes = st.builds(Box, poses, st.tuples(*(st.floats(0.0, 1.0),) * 3).map(np.array))
spheres = st.builds(Sphere, vec3, st.floats(0.0, 1.5))
position_constraints = st.one_of(cones, lines, planes, boxes, spheres)
orientation_limits = st.builds(OrientationLimit, unit3, unit3, st.floats(0.0, np.pi))
constraints = st.one_of(position_constraints, orientation_limits, st.just(Unconstrained()))


def _gap(c: Constraint, a: Pose, b: Pose) -> float:
    d_m, d_rad = a.distance_to(b)
    return d_rad if c.unit == "rad" else d_m


@settings(max_examples=300, deadline=None)
@given(constraints, poses)
def test_projection_is_inside_and_idempotent(c: Constraint, pose: Pose) -> None:
    q = c.project(pose)
    assert c.distance(q) <= 1e-7
    assert c.contains(q, tol=1e-7)
    assert q.isclose(c.project(q), atol_m=1e-7, atol_rad=1e-7)


@settings(max_examples=300, deadline=None)
@given(constraints, poses)
def test_distance_is_the_gap_to_the_projection(c: Constraint, pose: Pose) -> None:
    assert c.distance(pose) == pytest.approx(_gap(c, pose, c.project(pose)), abs=1e-7)


@settings(max_examples=300, deadline=None)
@given(constraints, poses)
def test_allowed_pose_is_left_unchanged(c: Constraint, pose: Pose) -> None:
    inside = c.project(pose)
    assert c.project(inside).isclose(inside, atol_m=1e-9, atol_rad=1e-7)


@settings(max_examples=200, deadline=None)
@given(position_constraints, poses, st.lists(vec3, min_size=1, max_size=8))
def test_position_projection_is_the_closest_allowed_point(c, pose, others) -> None:
    q = c.project(pose)
    # the rotation is untouched by a position constraint
    assert np.allclose(q.rotation, pose.rotation)
    best = float(np.linalg.norm(pose.translation_m - q.translation_m))
    for o in others:  # any allowed point is at least as far away
        allowed = c.project_point(o)
        assert best <= np.linalg.norm(pose.translation_m - allowed) + 1e-7


@settings(max_examples=200, deadline=None)
@given(orientation_limits, poses, st.lists(rotvec, min_size=1, max_size=8))
def test_orientation_projection_is_the_closest_allowed_rotation(c, pose, others) -> None:
    q = c.project(pose)
    assert np.allclose(q.translation_m, pose.translation_m)
    best = pose.distance_to(q)[1]
    for w in others:
        allowed = c.project(Pose(rotation_exp(w), pose.translation_m))
        assert best <= pose.distance_to(allowed)[1] + 1e-6


def test_cone_from_frame_opens_along_the_target_axis() -> None:
    T = Pose.from_xyz_rpy([1.0, 0.0, 0.5], [0, np.pi / 2, 0])  # local z = world x
    cone = Cone.from_frame(T, "z", 0.3)
    assert cone.contains(Pose.from_xyz_rpy([1.5, 0.05, 0.5]))
    assert not cone.contains(Pose.from_xyz_rpy([0.5, 0.0, 0.5]))  # behind the apex
    assert cone.project(Pose.from_xyz_rpy([0.5, 0.0, 0.5])).isclose(
        Pose.from_xyz_rpy([1.0, 0.0, 0.5]))


def test_line_and_plane_from_frame() -> None:
    T = Pose.from_xyz_rpy([0.2, 0.3, 0.4])
    assert np.allclose(Line.from_frame(T, "-z").project_point([1, 1, 1]), [0.2, 0.3, 1.0])
    assert np.allclose(Plane.from_frame(T, "z").project_point([1, 1, 1]), [1, 1, 0.4])


def test_box_from_bounds_and_bad_values() -> None:
    box = Box.from_bounds([0, 0, 0], [1, 2, 3])
    assert np.allclose(box.project_point([-1, 5, 1]), [0, 2, 1])
    with pytest.raises(ValueError):
        Box.from_bounds([1, 0, 0], [0, 1, 1])
    with pytest.raises(ValueError):
        Cone([0, 0, 0], [0, 0, 1], 2.0)
    with pytest.raises(ValueError):
        Line.from_frame(Pose.identity(), "w")


def test_tilt_limit_rotates_about_the_horizontal() -> None:
    limit = OrientationLimit(np.array([0, 0, 1.0]), np.array([0, 0, 1.0]), 0.5)
    tilted = Pose(rotation_exp([0.0, 1.2, 0.0]), np.zeros(3))
    fixed = limit.project(tilted)
    assert limit.angle(fixed) == pytest.approx(0.5)
    assert tilted.distance_to(fixed)[1] == pytest.approx(0.7)
    upside_down = Pose(rotation_exp([np.pi, 0.0, 0.0]), np.zeros(3))
    assert limit.angle(limit.project(upside_down)) == pytest.approx(0.5)
