"""Shared fixtures: Drake models of the prepared robots (built once per session)."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion import KinematicModel, LinkFrame, Obstacle


@pytest.fixture(scope="session")
def panda() -> KinematicModel:
    return KinematicModel.for_robot("panda_wheelchair")


@pytest.fixture(scope="session")
def jaco() -> KinematicModel:
    return KinematicModel.for_robot("jaco_wheelchair")


@pytest.fixture(scope="session")
def panda_with_table() -> KinematicModel:
    """The Panda with a table top 0.8 m ahead of the wheelchair (a box obstacle)."""
    table = Obstacle("table", "box", (0.6, 1.2, 0.04), Pose.from_xyz_rpy([0.8, 0.0, 0.70]))
    return KinematicModel.for_robot("panda_wheelchair", obstacles=[table])


@pytest.fixture
def hand() -> LinkFrame:
    return LinkFrame("panda_hand")


def reachable_targets(model: KinematicModel, frame: LinkFrame, count: int, seed: int
                      ) -> list[tuple[np.ndarray, Pose]]:
    """(configuration, pose) pairs: FK of seeded random configurations within the limits."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        q = model.random_q(rng)
        out.append((q, model.fk(q, frame)))
    return out
