"""Knot trajectories: windows hold where they apply, the spline starts still and ends still."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion import (
    LinkFrame,
    PoseConstraint,
    PositionConstraint,
    TrajectoryOptions,
    solve_trajectory,
)
from costeer.motion.spline import knot_derivative_maps, spline

from .conftest import reachable_targets


@pytest.mark.parametrize("knots", [3, 5, 8])
def test_spline_maps_match_the_spline(knots):
    rng = np.random.default_rng(knots)
    q = rng.normal(size=(knots, 4))
    t = np.linspace(0.0, 1.7, knots)
    Mv, Ma = knot_derivative_maps(knots, 1.7)
    s = spline(t, q)
    assert np.allclose(Mv @ q, s(t, 1), atol=1e-9)
    assert np.allclose(Ma @ q, s(t, 2), atol=1e-8)


@pytest.mark.parametrize("seed", range(3))
def test_final_pose_holds_and_start_is_kept(panda, hand, seed):
    q0 = panda.nominal_q
    for _q, T in reachable_targets(panda, hand, 2, 100 + seed):
        c = PoseConstraint(hand, T, window=(1.0, 1.0), name="reach")
        r = solve_trajectory(panda, [c], q0, options=TrajectoryOptions(knots=5))
        assert r.ok, (r.status, dict(r.violations))
        assert np.allclose(r.knots_q[0], q0)
        assert c.satisfied(panda, r.q_final)
        assert r.violations["reach"]["position_m"] <= 2e-5
        assert np.allclose(r.velocities([0.0, r.times_s[-1]]), 0.0, atol=1e-9)
        _t, qs = r.sample(25)
        assert np.all(qs >= panda.lower - 0.05) and np.all(qs <= panda.upper + 0.05)


def test_windowed_constraint_holds_at_every_knot_in_its_window(panda, hand):
    q0 = panda.nominal_q
    z0 = panda.fk(q0, hand).translation_m[2]
    (_q, T), = reachable_targets(panda, hand, 1, 7)
    low = PositionConstraint(hand, Pose.identity(), lower_m=(-np.inf, -np.inf, z0 - 0.05),
                             upper_m=(np.inf, np.inf, np.inf), name="stay_high",
                             window=(0.0, 0.5))
    goal = PositionConstraint(hand, Pose.from_xyz_rpy(T.translation_m), name="goal",
                              window=(1.0, 1.0))
    r = solve_trajectory(panda, [low, goal], q0, options=TrajectoryOptions(knots=7))
    assert r.ok
    for q in r.configurations((0.0, 0.5)):
        assert panda.fk(q, hand).translation_m[2] >= z0 - 0.05 - 2e-5
    assert goal.satisfied(panda, r.q_final)


def test_smoother_with_more_acceleration_weight(panda, hand):
    q0 = panda.nominal_q
    (_q, T), = reachable_targets(panda, hand, 1, 11)
    c = PoseConstraint(hand, T, window=(1.0, 1.0))
    rough = solve_trajectory(panda, [c], q0, options=TrajectoryOptions(knots=6,
                                                                       acceleration_weight=0.0))
    smooth = solve_trajectory(panda, [c], q0, options=TrajectoryOptions(knots=6,
                                                                        acceleration_weight=5.0))
    assert rough.ok and smooth.ok
    t = np.linspace(0, 2.0, 200)

    def effort(r):
        return float(np.sum(spline(r.times_s, r.knots_q)(t, 2) ** 2))

    assert effort(smooth) <= effort(rough) * 1.0001


def test_warm_start_from_previous_knots(panda, hand):
    q0 = panda.nominal_q
    (_q, T), = reachable_targets(panda, hand, 1, 21)
    c = [PoseConstraint(hand, T, window=(1.0, 1.0))]
    first = solve_trajectory(panda, c, q0)
    again = solve_trajectory(panda, c, q0, seed_knots=first.knots_q)
    assert again.ok and again.attempts == 1
    assert np.allclose(again.knots_q, first.knots_q, atol=1e-2)


def test_jaco_reach_in_robot_frame(jaco):
    tool = LinkFrame("j2s6s200_end_effector")
    q0 = jaco.nominal_q
    for _q, _T in reachable_targets(jaco, tool, 2, 5):
        T = jaco.fk(_q, tool, reference="robot")
        r = solve_trajectory(jaco, [PoseConstraint(tool, T, reference="robot",
                                                   window=(1.0, 1.0))], q0)
        assert r.ok
