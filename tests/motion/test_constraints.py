"""Every constraint family holds at the IK solution, checked independently by FK."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from costeer.errors import MotionError
from costeer.geometry import Pose, angle_between_rotations
from costeer.motion import (
    ComPositionConstraint,
    FrameDistanceConstraint,
    GazeConstraint,
    JointLimits,
    LinearJointEquality,
    LinkFrame,
    MinimumDistanceConstraint,
    OrientationConstraint,
    PoseConstraint,
    PositionConstraint,
    QuasiStaticBalance,
    solve_ik,
)

from .conftest import reachable_targets

SEEDS = range(4)


@pytest.mark.parametrize("seed", SEEDS)
def test_pose_in_world_holds(panda, hand, seed):
    for _q, T in reachable_targets(panda, hand, 3, seed):
        c = PoseConstraint(hand, T, position_tol_m=1e-3, angle_tol_rad=1e-2)
        r = solve_ik(panda, [c])
        assert r.ok, r.status
        X = panda.fk(r.q, hand)
        p = T.inverse().transform_point(X.translation_m)
        assert np.all(np.abs(p) <= 1e-3 + 2e-5)
        assert angle_between_rotations(X.rotation, T.rotation) <= 1e-2 + 2e-4
        assert np.all(r.q >= panda.lower - 1e-9) and np.all(r.q <= panda.upper + 1e-9)


@pytest.mark.parametrize("seed", SEEDS)
def test_pose_in_robot_frame_and_offset_frame(panda, seed):
    tip = LinkFrame("panda_hand", Pose.from_xyz_rpy([0, 0, 0.105]))
    for _q, _T in reachable_targets(panda, tip, 2, seed):
        T_robot = panda.fk(_q, tip, reference="panda_link0")
        r = solve_ik(panda, [PoseConstraint(tip, T_robot, reference="panda_link0")])
        assert r.ok
        d, a = panda.fk(r.q, tip, reference="panda_link0").distance_to(T_robot)
        assert d <= math.sqrt(3) * 1e-3 + 2e-5 and a <= 1e-2 + 2e-4


def test_one_sided_position_keeps_hand_above_a_plane(panda, hand):
    # the hand origin at least 1.3 m high: only the z lower bound is set
    c = PositionConstraint(hand, Pose.identity(), lower_m=(-math.inf, -math.inf, 1.3),
                           upper_m=(math.inf, math.inf, math.inf))
    r = solve_ik(panda, [c])
    assert r.ok
    assert panda.fk(r.q, hand).translation_m[2] >= 1.3 - 2e-5


def test_orientation_alone(panda, hand):
    target = Pose.from_xyz_rpy([0, 0, 0], [math.pi, 0.0, 0.3])
    r = solve_ik(panda, [OrientationConstraint(hand, target, angle_tol_rad=0.02)])
    assert r.ok
    assert angle_between_rotations(panda.fk(r.q, hand).rotation, target.rotation) <= 0.02 + 2e-4


@pytest.mark.parametrize("point", [(0.9, -0.5, 0.8), (0.7, 0.2, 1.0), (0.5, -0.8, 0.9)])
def test_gaze_cone(panda, hand, point):
    c = GazeConstraint(hand, point, axis=(0, 0, 1), cone_half_angle_rad=0.05)
    r = solve_ik(panda, [c])
    assert r.ok
    X = panda.fk(r.q, hand)
    to = np.asarray(point) - X.translation_m
    cosine = X.axis("z") @ to / np.linalg.norm(to)
    assert math.acos(min(1.0, cosine)) <= 0.05 + 2e-4


@pytest.mark.parametrize("bounds", [(0.0, 0.35), (0.55, 0.6), (0.7, math.inf)])
def test_distance_between_frames(panda, hand, bounds):
    c = FrameDistanceConstraint(hand, LinkFrame("panda_link0"), *bounds)
    r = solve_ik(panda, [c])
    assert r.ok
    d = np.linalg.norm(panda.fk(r.q, hand).translation_m
                       - panda.fk(r.q, "panda_link0").translation_m)
    assert bounds[0] - 2e-5 <= d <= bounds[1] + 2e-5


def test_com_position_and_quasi_static(panda):
    com0 = panda.com_w(panda.nominal_q)
    box = ComPositionConstraint(lower_m=(-1.0, -1.0, 0.0), upper_m=(com0[0] - 0.005, 1.0, 2.0))
    r = solve_ik(panda, [box])
    assert r.ok and panda.com_w(r.q)[0] <= com0[0] - 0.005 + 2e-5
    support = ((-0.2, -0.3), (0.3, -0.3), (0.3, 0.3), (-0.2, 0.3))
    qs = QuasiStaticBalance(support, margin_m=0.02)
    r = solve_ik(panda, [qs])
    assert r.ok
    x, y = panda.com_w(r.q)[:2]
    assert -0.18 - 2e-5 <= x <= 0.28 + 2e-5 and -0.28 - 2e-5 <= y <= 0.28 + 2e-5


def test_joint_limits_and_linear_equalities(panda):
    c1 = JointLimits(lower={"panda_joint1": 0.5}, upper={"panda_joint1": 0.7})
    c2 = LinearJointEquality({"panda_joint3": 1.0, "panda_joint5": -1.0}, value=0.2)
    r = solve_ik(panda, [c1, c2])
    assert r.ok
    q1, q3, q5 = (r.q[panda.index(n)] for n in ("panda_joint1", "panda_joint3", "panda_joint5"))
    assert 0.5 - 1e-9 <= q1 <= 0.7 + 1e-9
    assert abs(q3 - q5 - 0.2) <= 1e-5


def test_minimum_distance_keeps_hand_off_the_table(panda_with_table, hand):
    model = panda_with_table
    # reach just above the table top (z = 0.72): the hand mesh must keep 1 cm from it
    target = PositionConstraint(hand, Pose.from_xyz_rpy([0.7, -0.3, 0.80]),
                                lower_m=(-0.01, -0.01, -0.1), upper_m=(0.01, 0.01, 0.1))
    r = solve_ik(model, [target, MinimumDistanceConstraint(min_m=0.01)])
    assert r.ok, dict(r.violations)
    d, a, b = model.min_distance(r.q)
    assert d >= 0.01 - 2e-5, (a, b)


def test_fingers_stay_fixed(panda, hand):
    (_q, T), = reachable_targets(panda, hand, 1, 9)
    r = solve_ik(panda, [PoseConstraint(hand, T)])
    assert r.q[panda.index("panda_finger_joint1")] == pytest.approx(0.04)


def test_constraints_print_and_save(hand):
    cs = [PoseConstraint(hand, Pose.from_xyz_rpy([0.5, 0, 1]), name="reach"),
          PositionConstraint(hand, Pose.identity(), lower_m=(-math.inf, 0, 0)),
          GazeConstraint(hand, (1, 0, 1)), FrameDistanceConstraint(hand, LinkFrame("x")),
          JointLimits.fixed({"a": 1.0}), LinearJointEquality({"a": 1.0, "b": -1.0}),
          ComPositionConstraint(), QuasiStaticBalance(((0, 0), (1, 0), (0, 1))),
          MinimumDistanceConstraint()]
    for c in cs:
        text = json.dumps(c.to_dict())
        assert json.loads(text)["type"] == type(c).__name__
        assert c.kind in c.describe() and repr(c)


def test_unknown_frame_lists_frames(panda):
    with pytest.raises(MotionError, match=r"valid frames: .*panda_hand"):
        solve_ik(panda, [PoseConstraint(LinkFrame("panda_hnd"), Pose.identity())])
    with pytest.raises(MotionError, match="did you mean 'panda_joint1'"):
        solve_ik(panda, [JointLimits.fixed({"panda_jiont1": 0.0})])


def test_bad_window_is_refused(hand):
    with pytest.raises(MotionError, match="window"):
        PoseConstraint(hand, Pose.identity(), window=(0.5, 0.2))


def test_warm_start_gives_the_same_answer_from_the_answer(panda, hand):
    (_q, T), = reachable_targets(panda, hand, 1, 3)
    first = solve_ik(panda, [PoseConstraint(hand, T)])
    again = solve_ik(panda, [PoseConstraint(hand, T)], seed_q=first.q)
    assert again.ok and again.attempts == 1
    assert np.allclose(again.q, first.q, atol=1e-3)
