"""The hand's retreat out of a cavity before the joint-space path (``costeer.motion.retreat``).

The Jaco with its hand 14 cm inside an open box (a microwave's cavity without the
microwave), the arm stretched with the elbow just past straight as it reaches there (demo 2
wide seed 1's posture after the lift): RRT-Connect alone finds no way out to home, the
retreat along the hand's approach axis in its start tree does.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion import KinematicModel, Obstacle
from costeer.motion.retreat import RETREAT_M, retreat_branches
from costeer.motion.rrt import PathOptions, edge_free, plan_path

HAND = "j2s6s200_end_effector"
ARM_Q = (-2.41, 4.9, 3.42, -1.69, 2.5, 1.72)
"""The Jaco's arm reaching deep and level into a cavity, joint 3 just past straight [rad]."""


def _arm_q(model: KinematicModel) -> np.ndarray:
    q = np.array(model.nominal_q)
    names = [n for n, a in zip(model.position_names, model.active, strict=True) if a]
    for name, value in zip(names, ARM_Q, strict=True):
        q[model.index(name)] = value
    return q


@pytest.fixture(scope="module")
def cavity() -> tuple[KinematicModel, np.ndarray]:
    """(the Jaco with an open box around its hand on a table, the configuration inside)."""
    bare = KinematicModel.for_robot("jaco_wheelchair")
    q = _arm_q(bare)
    T = bare.fk(q, HAND)
    ahead = T.rotation[:, 0] * np.array([1.0, 1.0, 0.0])
    ahead /= np.linalg.norm(ahead)
    R = Pose.from_xyz_rpy([0, 0, 0], [0, 0, float(np.arctan2(ahead[1], ahead[0]))]).rotation
    depth, width, height, wall = 0.32, 0.26, 0.22, 0.02
    centre = T.translation_m + ahead * (depth / 2 - 0.14)  # the hand 14 cm inside

    def board(name: str, size: tuple[float, float, float], at: tuple[float, float, float]
              ) -> Obstacle:
        return Obstacle(f"cavity/{name}", "box", size, Pose(R, centre + R @ np.array(at)))

    below = centre[2] - height / 2 - wall
    obstacles = [
        board("floor", (depth, width + 2 * wall, wall), (0, 0, -(height + wall) / 2)),
        board("top", (depth, width + 2 * wall, wall), (0, 0, (height + wall) / 2)),
        board("back", (wall, width, height), ((depth + wall) / 2, 0, 0)),
        board("left", (depth, wall, height), (0, (width + wall) / 2, 0)),
        board("right", (depth, wall, height), (0, -(width + wall) / 2, 0)),
        Obstacle("table/top", "box", (0.8, 1.4, 0.04),
                 Pose.from_xyz_rpy([centre[0], centre[1], below - 0.07]))]
    model = KinematicModel.for_robot("jaco_wheelchair", obstacles=obstacles)
    return model, _arm_q(model)


def test_the_retreat_leads_out_where_sampling_alone_does_not(cavity):
    model, q = cavity
    home = np.array(model.nominal_q)
    assert not model.in_collision(q) and not model.in_collision(home)
    assert not edge_free(model, q, home)
    options = PathOptions(max_samples=300)
    assert plan_path(model, q, home, options) is None  # 3000 samples miss it too (15 s)
    branches = retreat_branches(model, q, home, options)
    path = plan_path(model, q, home, options, branches)
    assert path is not None
    assert np.array_equal(path[0], q) and np.array_equal(path[-1], home)
    assert all(edge_free(model, a, b, options) for a, b in itertools.pairwise(path))


def test_the_retreat_backs_the_hand_out_along_its_approach_axis(cavity):
    model, q = cavity
    T0 = model.fk(q, HAND)
    back = -T0.rotation[:, 0]  # the Jaco's hand approaches along +X (its robot spec)
    chains = retreat_branches(model, q, np.array(model.nominal_q), PathOptions())
    assert chains
    for chain in chains:
        assert all(not model.in_collision(x) for x in chain)
        # each chain's last pose: the start's orientation, moved straight back by up to
        # RETREAT_M (the first chain from the start posture itself, the others from a
        # posture of the hand at its start pose in another branch)
        T = model.fk(chain[-1], HAND)
        _d_m, d_rad = T0.distance_to(T)
        moved = T.translation_m - T0.translation_m
        assert d_rad < 0.03
        assert 0.1 < float(moved @ back) <= RETREAT_M + 0.002
        assert np.linalg.norm(moved - (moved @ back) * back) < 0.003
    # near its straight posture, the other elbow branch holds the hand at the same pose:
    # joint 3 on the other side of pi, reached by a free straight joint move
    j3 = model.index("j2s6s200_joint_3")
    sides = {bool(chain[0][j3] > np.pi) for chain in chains}
    assert sides == {True, False}
