"""SE(3) poses: group axioms and conversions, by properties."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from costeer.geometry import (
    Pose,
    matrix_from_quat,
    matrix_from_rpy,
    quat_from_matrix,
    rotation_exp,
    rotation_log,
    rpy_from_matrix,
)

finite = st.floats(-3.0, 3.0, allow_nan=False)
vec3 = st.tuples(finite, finite, finite)
rpy = st.tuples(st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1))
poses = st.builds(Pose.from_xyz_rpy, vec3, rpy)


@settings(max_examples=60, deadline=None)
@given(poses, poses, poses)
def test_composition_is_associative(a: Pose, b: Pose, c: Pose) -> None:
    assert ((a @ b) @ c).isclose(a @ (b @ c), 1e-9, 1e-9)


@settings(max_examples=60, deadline=None)
@given(poses)
def test_inverse_gives_identity(a: Pose) -> None:
    assert (a @ a.inverse()).isclose(Pose.identity(), 1e-9, 1e-7)
    assert (a.inverse() @ a).isclose(Pose.identity(), 1e-9, 1e-7)


@settings(max_examples=60, deadline=None)
@given(rpy)
def test_rpy_and_quat_round_trip(angles: tuple[float, float, float]) -> None:
    R = matrix_from_rpy(angles)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(matrix_from_rpy(rpy_from_matrix(R)), R, atol=1e-9)
    q = quat_from_matrix(R)
    assert q[0] >= 0 and np.isclose(np.linalg.norm(q), 1.0)
    assert np.allclose(matrix_from_quat(q), R, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.tuples(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0), st.floats(-3.0, 3.0)))
def test_exp_log_round_trip(w: tuple[float, float, float]) -> None:
    v = np.asarray(w)
    if np.linalg.norm(v) >= np.pi - 1e-3:
        v = v / np.linalg.norm(v) * (np.pi - 1e-3)
    assert np.allclose(rotation_log(rotation_exp(v)), v, atol=1e-7)


def test_pose_is_a_read_only_copy() -> None:
    p = np.array([1.0, 2.0, 3.0])
    pose = Pose(np.eye(3), p)
    p[0] = 99.0
    assert pose.translation_m[0] == 1.0
    assert not pose.translation_m.flags.writeable


def test_interpolation_end_points_and_axis() -> None:
    a = Pose.from_xyz_rpy([0, 0, 0], [0, 0, 0])
    b = Pose.from_xyz_rpy([1, 2, 3], [0.3, -0.2, 1.0])
    assert a.interpolate(b, 0.0).isclose(a, 1e-12, 1e-9)
    assert a.interpolate(b, 1.0).isclose(b, 1e-12, 1e-7)
    mid = a.interpolate(b, 0.5)
    d0, r0 = a.distance_to(mid)
    d1, r1 = mid.distance_to(b)
    assert np.isclose(d0, d1) and np.isclose(r0, r1, atol=1e-7)
    assert np.allclose(Pose.from_xyz_rpy([0, 0, 0], [0, np.pi / 2, 0]).axis("z"), [1, 0, 0])
    assert np.allclose(Pose.identity().axis("-y"), [0, -1, 0])
