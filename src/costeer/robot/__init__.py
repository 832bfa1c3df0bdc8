"""The robot interface and prepared robot models.

- :mod:`costeer.robot.interface`: the :class:`Robot` Protocol execution drives, and its
  frozen value types (:class:`RobotState`, :class:`Wrench`, :class:`RobotInfo`).
- :mod:`costeer.robot.description`: :func:`prepare` builds a robot model once into the cache
  (URDF for Drake, MJCF for MuJoCo, .obj meshes) and returns a :class:`RobotDescription`.
- :mod:`costeer.robot.spec`: the robot spec (a file per robot installation, the format of
  ``docs/robot-format.md``); :mod:`costeer.robot.models` finds specs by library name
  (``library/robots/*.yaml``: ``panda_wheelchair``, ``jaco_wheelchair``) or path.
- :mod:`costeer.robot.controllers`: the differential-IK Cartesian controller (mink).

Importing this package is cheap: trimesh, MuJoCo and mink load only when used.
"""

from costeer.robot.description import JointLimit, RobotDescription, cache_dir, prepare
from costeer.robot.interface import WORLD_FRAME, Robot, RobotInfo, RobotState, Wrench
from costeer.robot.models import DEFAULT_ROBOT, robot_names, robot_spec
from costeer.robot.spec import GripperSpec, RobotSpec
from costeer.robot.spec_load import load_robot_spec

__all__ = [
    "DEFAULT_ROBOT",
    "WORLD_FRAME",
    "GripperSpec",
    "JointLimit",
    "Robot",
    "RobotDescription",
    "RobotInfo",
    "RobotSpec",
    "RobotState",
    "Wrench",
    "cache_dir",
    "load_robot_spec",
    "prepare",
    "robot_names",
    "robot_spec",
]
