"""Input mappings: deadband, velocity scaling and the geometry of each mapping."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from costeer.errors import ExecutionError
from costeer.execution.command import Command, Shaping
from costeer.execution.mappings import (
    Axis1D,
    CoupledRotation,
    MappingContext,
    NoMotion,
    PathStartStop,
    Translation3D,
    make_mapping,
)
from costeer.geometry import Pose, rotation_exp

stick = st.tuples(*(st.floats(-1, 1, allow_nan=False),) * 3).map(np.array)
rotvec = st.tuples(*(st.floats(-3, 3, allow_nan=False),) * 3).map(np.array)
xyz = st.tuples(*(st.floats(-1, 1, allow_nan=False),) * 3).map(np.array)
poses = st.builds(lambda w, p: Pose(rotation_exp(w), p), rotvec, xyz)
shapings = st.builds(Shaping, st.floats(0.0, 0.3), st.floats(0.01, 0.5), st.floats(0.1, 2.0))
DT = 0.01


def _ctx(here: Pose, target: Pose, entry: Pose | None = None) -> MappingContext:
    return MappingContext(here, target, entry or here, DT)


@given(shapings, stick)
def test_unshape_inverts_shape_within_full_scale(shaping: Shaping, v: np.ndarray) -> None:
    v = v / max(1.0, float(np.linalg.norm(v)))
    assert np.allclose(shaping.shape(shaping.unshape(v)), v, atol=1e-9)


@given(shapings, stick)
def test_shape_removes_the_deadband_and_keeps_direction(shaping: Shaping, v: np.ndarray) -> None:
    out = shaping.shape(v)
    n = np.linalg.norm(v)
    if n <= shaping.deadband:
        assert not np.any(out)
    else:
        assert np.linalg.norm(out) <= 1.0 + 1e-12
        assert np.allclose(np.cross(out, v), 0.0, atol=1e-9) and out @ v >= 0


@given(shapings, stick, poses, poses)
def test_translation_is_bounded_and_follows_the_stick(shaping, v, here, target) -> None:
    d = Translation3D(shaping).displacement(Command(v), _ctx(here, target))
    assert np.linalg.norm(d.translation_m) <= shaping.max_speed_m_s * DT + 1e-12
    assert not np.any(d.rotation_rad)
    new = d.apply(here)
    assert np.allclose(new.rotation, here.rotation)
    if np.any(d.translation_m):
        assert d.translation_m @ v > 0


@given(shapings, stick, poses, poses, st.sampled_from(["x", "y", "z", "-x", "-y", "-z"]))
def test_axis_motion_stays_on_the_axis(shaping, v, here, target, axis) -> None:
    m = Axis1D(axis, shaping)
    d = m.displacement(Command(v), _ctx(here, target))
    a = target.axis(axis)
    assert np.allclose(np.cross(d.translation_m, a), 0.0, atol=1e-12)
    assert np.linalg.norm(d.translation_m) <= shaping.max_speed_m_s * DT + 1e-12
    assert d.translation_m @ a * (v @ a) >= 0  # moves the way the stick points


@pytest.mark.slow
@settings(deadline=None, max_examples=30)
@given(poses, poses)
def test_path_go_reaches_target_with_rotation_and_translation_together(start, target) -> None:
    m = PathStartStop(Shaping(max_speed_m_s=0.2, max_rate_rad_s=1.0), ramp_s=0.1,
                      accel_m_s2=2.0, accel_rad_s2=10.0)
    here = start
    go = Command(np.zeros(3), frozenset({"go"}))
    d0_m, d0_rad = start.distance_to(target)
    for _ in range(4000):
        prev = here
        here = m.propose(go, _ctx(here, target, start))
        step_m, step_rad = prev.distance_to(here)
        assert step_m <= 0.2 * DT + 1e-9 and step_rad <= 1.0 * DT + 1e-9
        left_m, left_rad = here.distance_to(target)
        if d0_m > 1e-3 and d0_rad > 1e-3:  # both arrive together: equal fractions left
            assert left_m / d0_m == pytest.approx(left_rad / d0_rad, abs=1e-6)
        if here.isclose(target, 1e-7, 1e-7):
            break
    assert here.isclose(target, 1e-7, 1e-7)
    back = Command(np.zeros(3), frozenset({"back"}))
    for _ in range(4000):
        here = m.propose(back, _ctx(here, target, start))
    assert here.isclose(start, 1e-7, 1e-7)


def test_path_stops_without_input_and_pulling_away_goes_back() -> None:
    m = PathStartStop()
    start, target = Pose.from_xyz_rpy([0, 0, 0]), Pose.from_xyz_rpy([1, 0, 0])
    mid = Pose.from_xyz_rpy([0.5, 0, 0])
    assert m.propose(Command(np.zeros(3)), _ctx(mid, target, start)) is mid
    assert m.rate(Command([0.02, 0, 0]), _ctx(mid, target, start)) == 0.0  # deadband
    assert m.rate(Command([0, 1, 0]), _ctx(mid, target, start)) > 0  # any push starts
    assert m.rate(Command([-1, 0, 0]), _ctx(mid, target, start)) < 0


@given(poses, poses, stick)
def test_coupled_rotation_keeps_the_pivot_and_turns_about_the_axis(here, target, v) -> None:
    m = CoupledRotation("-z", "y", Shaping(max_rate_rad_s=0.8))
    new = m.propose(Command(v), _ctx(here, target))
    assert np.allclose(new.translation_m, here.translation_m)
    dR = new.rotation @ here.rotation.T
    w = np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]]) / 2
    assert np.allclose(np.cross(w, target.axis("y")), 0.0, atol=1e-9)
    assert here.distance_to(new)[1] <= 0.8 * DT + 1e-9


def test_no_motion_and_factory() -> None:
    here = Pose.identity()
    assert NoMotion().propose(Command([1, 1, 1]), _ctx(here, here)) is here
    assert isinstance(make_mapping("axis_1d", "x"), Axis1D)
    m = make_mapping("translation_3d", params={"max_speed_m_s": 0.3, "deadband": 0.0})
    assert m.shaping.max_speed_m_s == 0.3
    with pytest.raises(ExecutionError, match="did you mean 'axis_1d'"):
        make_mapping("axis1d")


def test_command_is_clipped_and_checks_buttons() -> None:
    c = Command([3, -2, 0.5])
    assert list(c.axes) == [1, -1, 0.5]
    with pytest.raises(ValueError):
        c.axes[0] = 0.0
    with pytest.raises(ValueError, match="unknown buttons"):
        Command([0, 0, 0], frozenset({"jump"}))


def test_path_passes_its_via_points_and_ramps_speed() -> None:
    start = Pose.from_xyz_rpy([0.5, 0.0, 0.8], [0, np.pi / 2, 0])  # hand z along world +x
    target = Pose.from_xyz_rpy([0.6, 0.4, 0.8], [0, np.pi / 2, 0])
    retreat = Pose(start.rotation, start.translation_m - [0.1, 0, 0])
    m = PathStartStop(Shaping(max_speed_m_s=0.2), retreat=retreat, approach_m=0.1)
    go = Command(np.zeros(3), frozenset({"go"}))
    here, points, speeds = start, [], []
    for _ in range(3000):
        nxt = m.propose(go, _ctx(here, target, start))
        speeds.append(here.distance_to(nxt)[0] / DT)
        here = nxt
        points.append(here.translation_m)
    pts = np.array(points)
    approach = target.translation_m - [0.1, 0, 0]
    for via in (retreat.translation_m, approach):
        assert np.linalg.norm(pts - via, axis=1).min() < 1e-6
    assert here.isclose(target, 1e-6, 1e-6)
    assert max(speeds) <= 0.2 + 1e-9
    assert max(np.diff(speeds[:40])) <= 0.2 * DT / 0.3 + 1e-9  # ramped start
    # stops and reverses smoothly: the back button retraces to the entry
    back = Command(np.zeros(3), frozenset({"back"}))
    for _ in range(4000):
        here = m.propose(back, _ctx(here, target, start))
    assert here.isclose(start, 1e-6, 1e-6)


def test_path_passes_an_approach_point_that_jitters_with_its_object() -> None:
    # The approach point is a site on a mug resting on a table: physics moves it by ~1e-5 m
    # every tick. The path must still pass it and reach the target without stalling.
    start = Pose.from_xyz_rpy([0.4, -0.1, 0.9], [0, np.pi / 2, 0])
    target = Pose.from_xyz_rpy([0.6, -0.3, 0.77], [0, np.pi / 2, -0.3])
    m = PathStartStop(Shaping(max_speed_m_s=0.2), approach_m=0.12)
    go = Command(np.zeros(3), frozenset({"go"}))
    rng = np.random.default_rng(0)
    here, ticks = start, 0
    while ticks < 600:
        ticks += 1
        jittered = Pose(target.rotation, target.translation_m + rng.normal(0.0, 1e-5, 3))
        here = m.propose(go, _ctx(here, jittered, start))
        if m.leg == 1 and here.distance_to(jittered)[0] < 1e-4:
            break
    assert m.leg == 1, "stuck at the approach point"
    assert ticks < 400  # ~0.35 m at <= 0.2 m/s with braking: about 3 s, not a stall


def test_path_keeps_its_approach_point_inside_the_workspace() -> None:
    from costeer.geometry import Box

    box = Box.from_bounds([0.30, -0.9, 0.45], [1.3, 0.9, 1.6])
    target = Pose.from_xyz_rpy([0.41, 0.15, 0.8], [0, np.pi / 2, 0])  # hand z along +x
    m = PathStartStop(approach_m=0.12, workspace=box)
    approach = m.path(_ctx(target, target))[0]
    assert approach.translation_m[0] == pytest.approx(0.30)  # 0.29 pulled onto the face
    assert box.distance(approach) == 0.0
