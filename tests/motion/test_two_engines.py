"""One robot description, two engines: Drake and MuJoCo forward kinematics agree (1e-6 m)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from costeer.geometry import Pose, angle_between_rotations
from costeer.motion import KinematicModel
from costeer.robot.models import arm_names as robot_names


@pytest.fixture(scope="module")
def ur5_spec(tmp_path_factory) -> str:
    """A third arm that the library does not ship (tests/sim/third_arm.py)."""
    from tests.sim.third_arm import write_ur5

    return str(write_ur5(tmp_path_factory.mktemp("ur5"))["spec"])


@pytest.mark.parametrize("robot", [*robot_names(), "ur5 spec file"])
def test_drake_and_mujoco_fk_agree(robot, request):
    if robot == "ur5 spec file":
        robot = request.getfixturevalue("ur5_spec")
    drake = KinematicModel.for_robot(robot)  # the robot instance at the world origin
    d = drake.description
    mj = mujoco.MjModel.from_xml_path(str(d.mjcf_path))
    data = mujoco.MjData(mj)
    mj_joints = [mj.joint(i).name for i in range(mj.njnt)]
    # map Drake's position order onto MuJoCo's qpos addresses by joint name
    address = [int(mj.jnt_qposadr[mj_joints.index(n)]) for n in drake.position_names]
    bodies = [mj.body(i).name for i in range(1, mj.nbody)]
    assert d.hand_link in bodies and d.arm_base_link in bodies
    rng = np.random.default_rng(2024)
    worst_m = worst_rad = 0.0
    for _ in range(25):
        q = drake.random_q(rng)
        for i, name in enumerate(drake.position_names):  # fingers too, within their limits
            if name in d.finger_joints:
                lim = d.finger_limits[d.finger_joints.index(name)]
                q[i] = rng.uniform(lim.lower, lim.upper)
        data.qpos[:] = 0.0
        data.qpos[address] = q
        mujoco.mj_kinematics(mj, data)
        drake.plant.SetPositions(drake.context, q)
        for name in bodies:
            X = drake.plant.CalcRelativeTransform(
                drake.context, drake.plant.world_frame(), drake.plant.GetFrameByName(name))
            T_drake = Pose.from_matrix(X.GetAsMatrix4())
            b = mj.body(name).id
            T_mj = Pose(data.xmat[b].reshape(3, 3), data.xpos[b])
            gap_m = float(np.linalg.norm(T_drake.translation_m - T_mj.translation_m))
            worst_m = max(worst_m, gap_m)
            worst_rad = max(worst_rad, angle_between_rotations(T_drake.rotation, T_mj.rotation))
    assert worst_m <= 1e-6, worst_m
    assert worst_rad <= 1e-6, worst_rad
