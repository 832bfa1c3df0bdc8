"""Every exported name exists; the value types are frozen."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import costeer.robot
import costeer.sim
from costeer.geometry import Pose
from costeer.robot import RobotState, Wrench


@pytest.mark.parametrize("module", [costeer.robot, costeer.sim])
def test_all_exports_exist(module):
    for name in module.__all__:
        assert hasattr(module, name), name


def test_wrench_is_frozen_and_re_expresses_consistently():
    w = Wrench([1.0, 2.0, 3.0], [0.1, 0.2, 0.3], "a")
    with pytest.raises(ValueError):
        w.force_n[0] = 5.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        w.frame = "b"  # type: ignore[misc]
    T_ab = Pose.from_xyz_rpy([0.1, -0.2, 0.3], [0.3, -0.2, 1.0])
    back = w.expressed_in(T_ab, "b").expressed_in(T_ab.inverse(), "a")
    np.testing.assert_allclose(back.force_n, w.force_n, atol=1e-12)
    np.testing.assert_allclose(back.torque_nm, w.torque_nm, atol=1e-12)
    assert w.along("-y") == -2.0


def test_state_arrays_are_copies():
    q = np.zeros(2)
    s = RobotState(0.0, ("a", "b"), q, q, [0.0], Wrench.zero())
    q[0] = 1.0
    assert s.q[0] == 0.0
