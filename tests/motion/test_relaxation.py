"""Relaxation reports how much each pose was relaxed; infeasible requests are explained."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion import (
    JointLimits,
    LinkFrame,
    PoseConstraint,
    PositionConstraint,
    RelaxationSchedule,
    SolverOptions,
    explain_infeasible,
    solve_ik,
    solve_relaxed,
)

from .conftest import reachable_targets

FAST = SolverOptions(restarts=3)


def _solve(model):
    return lambda cs: solve_ik(model, cs, options=FAST)


@pytest.mark.parametrize("seed", range(3))
def test_relaxed_amounts_are_reported_and_true(panda, hand, seed):
    # the pose of q*, with joints 1-3 pinned a little off q*: not exactly reachable, but
    # reachable within the displacement that the pinning causes
    ((q_star, T),) = reachable_targets(panda, hand, 1, 40 + seed)
    q_pin = np.array(q_star)
    names = ("panda_joint1", "panda_joint2", "panda_joint3")
    for n in names:
        q_pin[panda.index(n)] = np.clip(q_star[panda.index(n)] + 0.06, panda.lower[panda.index(n)],
                                        panda.upper[panda.index(n)])
    pin = JointLimits.fixed({n: float(q_pin[panda.index(n)]) for n in names}, name="pin")
    reach = PoseConstraint(hand, T, name="reach", position_tol_m=1e-3, angle_tol_rad=1e-2)
    schedule = RelaxationSchedule(position_step_m=0.01, angle_step_rad=np.radians(2),
                                  max_steps=15)
    r = solve_relaxed(panda, _solve(panda), [reach, pin], schedule)
    assert r.ok
    assert r.steps > 0  # four free joints cannot make up for three pinned ones
    (amount,) = r.relaxations
    assert amount.constraint == "reach"
    # the reported amounts are the solution's real distance beyond the original tolerance
    d, a = panda.fk(r.result.q, hand).distance_to(T)
    assert amount.position_m <= amount.added_position_m * np.sqrt(3) + 2e-5
    assert amount.angle_rad == pytest.approx(max(0.0, a - 1e-2), abs=1e-6)
    assert amount.added_position_m == pytest.approx(r.steps * 0.01)
    assert pin.satisfied(panda, r.result.q)
    assert d <= 1e-3 * np.sqrt(3) + amount.added_position_m * np.sqrt(3) + 1e-4


def test_exactly_feasible_request_is_not_relaxed(panda, hand):
    ((_q, T),) = reachable_targets(panda, hand, 1, 2)
    r = solve_relaxed(panda, _solve(panda), [PoseConstraint(hand, T)])
    assert r.ok and r.steps == 0 and r.relaxations == ()


def test_out_of_reach_is_explained_with_the_closest_distance(panda, hand):
    far = Pose.from_xyz_rpy([2.5, -0.3, 1.0], [np.pi, 0, 0])
    r = solve_relaxed(panda, _solve(panda), [PoseConstraint(hand, far, name="reach")],
                      RelaxationSchedule(max_steps=3))
    assert not r.ok
    assert r.conflict is not None and r.conflict.constraints == ("reach",)
    assert "joint limits" in r.conflict.message and "reach" in r.conflict.message
    # the arm reaches at most ~1.2 m from the origin: at least 1.2 m short
    assert r.conflict.violations["reach"]["position_m"] > 1.0


def test_conflicting_pair_is_named_and_bystanders_are_not(panda, hand):
    here = panda.fk(panda.nominal_q, hand)
    a = PositionConstraint(hand, here, name="here")
    b = PositionConstraint(hand, Pose.from_xyz_rpy(here.translation_m + np.array([0.0, 0.2, 0.0])),
                           name="there")
    bystander = JointLimits(lower={"panda_joint7": -1.0}, upper={"panda_joint7": 1.5},
                            name="wrist")
    conflict = explain_infeasible(_solve(panda), [a, bystander, b])
    assert set(conflict.constraints) == {"here", "there"}
    assert "here" in conflict.message and "there" in conflict.message
    assert "wrist" not in conflict.constraints


def test_feasible_request_has_no_conflict(panda, hand):
    # A pose a few degrees per joint away from the nominal posture: certainly reachable, and
    # easy for the fast solver (a random pose near the limits may need more restarts).
    q = panda.clip(np.asarray(panda.nominal_q) + np.random.default_rng(4).uniform(
        -0.15, 0.15, len(panda.nominal_q)))
    T = panda.fk(q, hand)
    assert explain_infeasible(_solve(panda), [PoseConstraint(hand, T)]).constraints == ()


def test_unrelaxable_conflict_is_explained_without_relaxing(panda):
    a = JointLimits.fixed({"panda_joint1": 0.3}, name="j1_a")
    b = JointLimits.fixed({"panda_joint1": 0.5}, name="j1_b")
    r = solve_relaxed(panda, _solve(panda), [a, b])
    assert not r.ok and r.relaxations == ()
    assert set(r.conflict.constraints) == {"j1_a", "j1_b"}


def test_gaze_is_relaxable(panda):
    tip = LinkFrame("panda_hand")
    from costeer.motion import GazeConstraint

    g = GazeConstraint(tip, (0.8, -0.3, 0.7), cone_half_angle_rad=0.01)
    assert g.relaxed(0.0, 0.02).cone_half_angle_rad == pytest.approx(0.03)
