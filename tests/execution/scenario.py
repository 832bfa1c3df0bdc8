"""A small press-a-button task on the point robot, used by the executor tests.

States: 0 close the fingers a little; 1 reach an approach pose in front of a wall; 2 push
along a line into the wall until 3 N are felt; 3 back off 5 cm along the wall's normal.
Blocks: prepare (0-1, ``(not (free bot))``), press (2, ``(pressed box)``), back (3,
``(free bot)``).
"""

from __future__ import annotations

import numpy as np

from costeer.geometry import Pose
from costeer.sct.model import ConstraintSpec, ForceCondition
from costeer.world.facts import And

from .fakes import (
    PointRobot,
    atom,
    axis_motion,
    fingers,
    frame,
    lit,
    reach_pose,
    reach_position,
    sct_of,
)

BOX = Pose.from_xyz_rpy([0.6, 0.0, 0.4])
WALL_X = 0.6
OUT = Pose.from_xyz_rpy([0, 0, 0.1], [0, -np.pi / 2, 0])  # z axis -> world -x (out of the wall)
APPROACH = frame("box/approach", "box", Pose.from_xyz_rpy([-0.12, 0.0, 0.1], [0.2, 0, 0.3]))
CONTACT = frame("box/contact", "box", OUT)
GOAL = And((atom("(pressed box)"), atom("(free bot)")))


def press_sct(force_n: float = 3.0, timeout_s: float = 20.0):  # type: ignore[no-untyped-def]
    states = [
        fingers(0, [0.02, 0.02], block="prepare"),
        reach_pose(1, APPROACH, block="prepare"),
        reach_position(2, CONTACT, ConstraintSpec("line", "z"),
                       ForceCondition("z", force_n), timeout_s=timeout_s, block="press"),
        axis_motion(3, CONTACT, "z", 0.05, block="back"),
    ]
    blocks = [("prepare", 0, 1, (lit("(free bot)", False),)),
              ("press", 2, 2, (lit("(pressed box)"),)),
              ("back", 3, 3, (lit("(free bot)"),))]
    return sct_of(states, blocks, [atom("(free bot)")], GOAL)


def press_robot(stiffness_n_m: float = 500.0) -> PointRobot:
    return PointRobot(objects={"box": BOX}, wall=([WALL_X, 0, 0.5], [-1, 0, 0], stiffness_n_m))
