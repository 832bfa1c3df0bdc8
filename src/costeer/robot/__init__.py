"""The robot interface and prepared robot models.

- :mod:`costeer.robot.interface`: the :class:`Robot` Protocol execution drives, and its
  frozen value types (:class:`RobotState`, :class:`Wrench`, :class:`RobotInfo`).
- :mod:`costeer.robot.description`: :func:`prepare` builds a robot model once into the cache
  (URDF for Drake, MJCF for MuJoCo, .obj meshes) and returns a :class:`RobotDescription`.
- :mod:`costeer.robot.models`: the known robot models (``panda_wheelchair``,
  ``jaco_wheelchair``).
- :mod:`costeer.robot.controllers`: the differential-IK Cartesian controller (mink).

Importing this package is cheap: trimesh, MuJoCo and mink load only when used.
"""

from costeer.robot.description import JointLimit, RobotDescription, cache_dir, prepare
from costeer.robot.interface import WORLD_FRAME, Robot, RobotInfo, RobotState, Wrench
from costeer.robot.models import DEFAULT_ROBOT, ROBOTS, RobotSpec, robot_spec

__all__ = [
    "DEFAULT_ROBOT",
    "ROBOTS",
    "WORLD_FRAME",
    "JointLimit",
    "Robot",
    "RobotDescription",
    "RobotInfo",
    "RobotSpec",
    "RobotState",
    "Wrench",
    "cache_dir",
    "prepare",
    "robot_spec",
]
