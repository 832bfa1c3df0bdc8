"""IK with some joints held: targets reachable by the free joints alone are reached.

A regression guard for SNOPT declaring infeasibility at its starting point when only a few
joints are free (the loose optimality tolerance also governs its infeasibility test): the
attempt is resumed with the tight tolerance (``SolverOptions.polish_optimality_tol``).
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from costeer.motion import JointLimits, LinkFrame, PoseConstraint, SolverOptions, solve_ik

ARM = tuple(f"panda_joint{i}" for i in range(1, 8))
HAND = LinkFrame("panda_hand")


def _held_problem(model, free, deltas, angle_tol_rad=0.05):
    """(constraints, goal, held values): FK of home with ``free`` moved by ``deltas``."""
    q0 = np.array(model.nominal_q)
    q_goal = q0.copy()
    for name, dq in zip(free, deltas, strict=True):
        q_goal[model.index(name)] += dq
    q_goal = model.clip(q_goal)
    held = {n: float(q0[model.index(n)]) for n in ARM if n not in free}
    constraints = [PoseConstraint(HAND, model.fk(q_goal, HAND), angle_tol_rad=angle_tol_rad,
                                  name="reach"), JointLimits.fixed(held, name="held")]
    return constraints, q_goal, held


def test_three_free_joints_reach_from_home_in_one_attempt(panda):
    # the case that failed: 3 of 7 joints free, a 5.5 cm reach, seeded at home
    cs, _q, _held = _held_problem(panda, ("panda_joint2", "panda_joint4", "panda_joint6"),
                                   (0.06, -0.08, 0.05))
    r = solve_ik(panda, cs, seed_q=panda.nominal_q, options=SolverOptions(restarts=0))
    assert r.ok, (r.status, dict(r.violations))
    assert r.attempts == 1


def test_without_the_continuation_the_stall_is_reported(panda):
    # documents why the continuation exists: SNOPT at the loose tolerance alone (no Newton
    # pre-solve, which would hand it a feasible start) gives up
    cs, _q, _h = _held_problem(panda, ("panda_joint2", "panda_joint4", "panda_joint6"),
                               (0.06, -0.08, 0.05))
    r = solve_ik(panda, cs, seed_q=panda.nominal_q,
                 options=SolverOptions(restarts=0, polish_optimality_tol=0.0,
                                       presolve_iterations=0))
    assert not r.ok and r.status == "kInfeasibleConstraints"


def test_the_newton_presolve_keeps_held_joints(panda):
    # the pre-solve moves only the free joints and brings them onto the target
    from costeer.motion.newton import pose_targets, refine

    cs, _q, held = _held_problem(panda, ("panda_joint2", "panda_joint4", "panda_joint6"),
                                 (0.06, -0.08, 0.05))
    lo, hi = np.array(panda.lower), np.array(panda.upper)
    for name, value in held.items():
        lo[panda.index(name)] = hi[panda.index(name)] = value
    q, converged = refine(panda, pose_targets(cs), panda.nominal_q, (lo, hi), 12)
    assert converged
    for name, value in held.items():
        assert q[panda.index(name)] == value


@settings(max_examples=25, deadline=None, derandomize=True)
@given(free=st.lists(st.sampled_from(ARM), min_size=3, max_size=6, unique=True),
       deltas=st.lists(st.floats(-0.3, 0.3), min_size=6, max_size=6))
def test_held_joints_stay_and_free_joints_reach_fk_targets(panda, free, deltas):
    free = tuple(sorted(free))
    cs, _q_goal, held = _held_problem(panda, free, deltas[:len(free)])
    r = solve_ik(panda, cs, seed_q=panda.nominal_q)
    assert r.ok, (free, r.status, dict(r.violations))
    for name, value in held.items():
        assert r.q[panda.index(name)] == value  # bounds, not a penalty: exactly held
    d, a = panda.fk(r.q, HAND).distance_to(cs[0].target)
    assert d <= np.sqrt(3) * 1e-3 + 2e-5 and a <= 0.05 + 2e-4
