"""Whole-body reach while standing: the Drake plan's properties, and executing it in MuJoCo."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("pydrake")


@pytest.fixture(scope="module")
def walker():
    from costeer.humanoid import terrain
    from costeer.humanoid.walking import Walker

    return Walker(terrain("flat"))


def _palm(model, data, link: str, point) -> np.ndarray:
    body = data.body(link)
    return body.xpos + body.xmat.reshape(3, 3) @ np.asarray(point)


def test_a_reach_plan_keeps_the_feet_and_the_com_over_them(walker) -> None:
    import mujoco

    from costeer.humanoid.reach import HANDS, plan_reach

    m = walker.model
    target = np.array([0.45, -0.25, 0.6])
    plan = plan_reach(m, walker.data.qpos, "right", target)
    assert plan.ok, plan.status
    assert np.linalg.norm(np.array(plan.hand_m) - target) < 0.005
    # replay the plan's posture in MuJoCo: the same hand point, the soles where they were
    d = mujoco.MjData(m)
    d.qpos[:] = walker.data.qpos
    d.qpos[:3], d.qpos[3:7] = plan.base_pos_m, plan.base_quat_wxyz
    for name, value in plan.joints.items():
        d.qpos[m.joint(name).qposadr[0]] = value
    mujoco.mj_kinematics(m, d)
    link, point = HANDS["right"]
    assert np.linalg.norm(_palm(m, d, link, point) - target) < 0.005
    for foot in ("left_ankle_roll_link", "right_ankle_roll_link"):
        assert np.allclose(d.site(f"{foot}_sole").xpos, walker.data.site(f"{foot}_sole").xpos,
                           atol=1e-3)
    mujoco.mj_comPos(m, d)
    com = d.subtree_com[m.body("pelvis").id]
    assert np.allclose(com, plan.com_m, atol=1e-3)
    soles = np.array([walker.data.site(f"{f}_sole").xpos[:2]
                      for f in ("left_ankle_roll_link", "right_ankle_roll_link")])
    assert soles[:, 1].min() < com[1] < soles[:, 1].max()


def test_an_out_of_reach_point_is_refused(walker) -> None:
    from costeer.humanoid.reach import plan_reach

    plan = plan_reach(walker.model, walker.data.qpos, "left", np.array([1.6, 0.2, 0.6]))
    assert not plan.ok


@pytest.mark.slow
def test_the_controller_executes_the_reach_without_falling(walker) -> None:
    from costeer.humanoid.reach import HANDS, plan_reach
    from costeer.humanoid.walking.walker import move_to_posture

    target = np.array([0.4, 0.2, 0.9])
    plan = plan_reach(walker.model, walker.data.qpos, "left", target)
    assert plan.ok
    result = move_to_posture(walker, plan.joints, np.array(plan.com_m),
                             np.array(plan.base_quat_wxyz))
    assert not result.fell, result.reason
    link, point = HANDS["left"]
    assert np.linalg.norm(_palm(walker.model, walker.data, link, point) - target) < 0.015
