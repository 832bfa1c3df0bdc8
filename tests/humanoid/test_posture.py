"""Posture changes and the reach-while-standing check: the plans' properties, and execution."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.errors import InputError

pytest.importorskip("pydrake")


@pytest.fixture(scope="module")
def walker():
    from costeer.humanoid import terrain
    from costeer.humanoid.walking import Walker

    return Walker(terrain("flat"))


def _replay(walker, posture):  # type: ignore[no-untyped-def]
    """The planned posture set in a fresh MuJoCo state (kinematics and CoM computed)."""
    import mujoco

    m = walker.model
    d = mujoco.MjData(m)
    d.qpos[:] = walker.data.qpos
    d.qpos[:3], d.qpos[3:7] = posture.base_pos_m, posture.base_quat_wxyz
    for name, value in posture.joints.items():
        d.qpos[m.joint(name).qposadr[0]] = value
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    return d


SOLES = ("left_ankle_roll_link_sole", "right_ankle_roll_link_sole")


@pytest.mark.parametrize("dz, lean, side", [(-0.15, 0.0, 0.0), (0.0, 0.35, 0.0),
                                            (-0.05, 0.1, 0.7), (0.0, 0.0, -0.8)])
def test_a_posture_change_meets_its_goal_with_the_feet_fixed(walker, dz, lean, side) -> None:
    from costeer.humanoid.posture import PostureGoal, plan_posture

    start = walker.data
    plan = plan_posture(walker.model, start.qpos, PostureGoal(dz, lean, side))
    assert plan.ok, plan.posture.status
    d = _replay(walker, plan.posture)
    pelvis = walker.model.body("pelvis").id
    assert abs(d.xpos[pelvis][2] - (start.xpos[pelvis][2] + dz)) < 0.006
    assert abs(plan.lean_rad - lean) < 0.03
    for site in SOLES:
        assert np.allclose(d.site(site).xpos, start.site(site).xpos, atol=1e-3)
    from costeer.humanoid.g1 import G1

    centre_x = np.mean(np.asarray(G1.sole_corners_m)[:, 0])  # the robot faces +X
    left, right = (start.site(s).xpos[:2] + np.array([centre_x, 0.0]) for s in SOLES)
    mid = 0.5 * (left + right)
    want = mid + abs(side) * ((left if side >= 0 else right) - mid)
    assert np.linalg.norm(d.subtree_com[pelvis][:2] - want) < 0.008


def test_an_impossible_posture_is_refused_and_bad_goals_named(walker) -> None:
    from costeer.humanoid.posture import PostureGoal, plan_posture

    # stretched legs cannot lift the pelvis 9 cm
    assert not plan_posture(walker.model, walker.data.qpos, PostureGoal(0.09)).ok
    with pytest.raises(InputError, match="lean_rad"):
        PostureGoal(lean_rad=2.0)


def test_can_reach_plans_or_says_how_close_it_comes() -> None:
    from costeer.humanoid.can_reach import can_reach

    near = can_reach("right", [0.45, -0.25, 0.6])
    assert near.planned and near.miss_m < 0.004
    far = can_reach("left", [1.6, 0.2, 0.6])
    assert not far.planned
    # the closest posture: the palm goes towards the target, no further than the arm allows
    assert 0.5 < far.miss_m < 1.2 and far.hand_m[0] > 0.3
    assert "misses by" in far.describe()
    # the same target relative to a moved, turned stance is reached as well
    yaw = 0.7
    R = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    xy = np.array([2.0, 1.0]) + R @ np.array([0.45, -0.25])
    assert can_reach("right", [xy[0], xy[1], 0.6], stance=(2.0, 1.0, yaw)).planned
    with pytest.raises(InputError, match="hands"):
        can_reach("third", [0.4, 0.0, 0.8])


@pytest.mark.slow
def test_the_controller_crouches_and_shifts_without_falling(walker) -> None:
    from costeer.humanoid import terrain
    from costeer.humanoid.posture import PostureGoal, plan_posture
    from costeer.humanoid.walking import Walker, move_to_posture

    sim = Walker(terrain("flat"))
    plan = plan_posture(sim.model, sim.data.qpos, PostureGoal(-0.12, 0.2, 0.6))
    assert plan.ok
    done = move_to_posture(sim, plan.posture.joints, np.array(plan.posture.com_m),
                           np.array(plan.posture.base_quat_wxyz))
    assert not done.fell, done.reason
    assert done.com_error_m < 0.01
    assert abs(sim.data.xpos[sim.pelvis][2] - plan.pelvis_z_m) < 0.01
