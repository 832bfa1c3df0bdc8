"""The robot models costeer knows: where their URDF comes from and how they are mounted.

A robot model is an arm from the ``example-robot-data`` wheel mounted on the side of a
wheelchair body (EDAN in the CATs paper, section V, is a wheelchair with a light-weight arm).
This file holds only data; :mod:`costeer.robot.description` turns a spec into prepared files.
"""

from __future__ import annotations

from dataclasses import dataclass

from costeer.errors import RobotError, format_choices

__all__ = ["DEFAULT_ROBOT", "ROBOTS", "RobotSpec", "robot_spec"]


@dataclass(frozen=True)
class RobotSpec:
    """How to build one robot model from an example-robot-data URDF."""

    name: str
    """The robot model name used in world files (``robot: panda_wheelchair``)."""
    urdf: str
    """Source URDF, relative to example-robot-data's ``robots/`` folder."""
    arm_base_link: str
    """The arm's root link; it is bolted to the wheelchair's arm mount."""
    arm_joints: tuple[str, ...]
    """Actuated arm joints, base to tip."""
    hand_link: str
    """The link whose frame is the hand (the wrist F/T sensor sits at its origin)."""
    finger_joints: tuple[str, ...]
    """Finger joints in the order of a world file's ``fingers: [...]`` list."""
    finger_mimic: bool
    """True when the fingers are coupled (one motor, the second joint mirrors the first)."""
    finger_open: tuple[float, ...]
    """Finger positions of the open hand [m or rad]."""
    arm_mount_xyz: tuple[float, float, float]
    """Arm base position in the wheelchair frame [m]."""
    arm_mount_rpy: tuple[float, float, float]
    """Arm base orientation in the wheelchair frame [rad]."""
    home: tuple[float, ...]
    """A comfortable configuration of the arm joints [rad], clear of the wheelchair."""
    kp: tuple[float, ...]
    """Position-servo stiffness per arm joint [N m/rad]."""
    kv: tuple[float, ...]
    """Position-servo damping per arm joint [N m s/rad]."""
    finger_kp: float
    """Finger servo stiffness [N/m or N m/rad]."""
    finger_force: float
    """Finger actuator force limit [N or N m] (the gripper's grasp force)."""
    revolute_fingers: tuple[str, ...] = ()
    """Finger joints that the source URDF declares ``fixed`` and that move on the real hand;
    preparation makes them revolute in ``[0, finger_limit]``."""
    finger_limit: float = 0.0
    """Upper limit for ``revolute_fingers`` [rad]."""


_PANDA_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
_JACO_JOINTS = tuple(f"j2s6s200_joint_{i}" for i in range(1, 7))

ROBOTS: dict[str, RobotSpec] = {
    "panda_wheelchair": RobotSpec(
        name="panda_wheelchair",
        urdf="panda_description/urdf/panda.urdf",
        arm_base_link="panda_link0",
        arm_joints=_PANDA_JOINTS,
        hand_link="panda_hand",
        finger_joints=("panda_finger_joint1", "panda_finger_joint2"),
        finger_mimic=True,
        finger_open=(0.04, 0.04),
        arm_mount_xyz=(0.10, -0.36, 0.62),
        arm_mount_rpy=(0.0, 0.0, 0.0),
        home=(-0.49, -0.47, 1.2, -2.6, -2.21, 2.37, 0.56),
        kp=(1500.0, 1500.0, 1200.0, 1200.0, 400.0, 400.0, 200.0),
        kv=(60.0, 60.0, 45.0, 45.0, 12.0, 12.0, 6.0),
        finger_kp=2000.0,
        finger_force=70.0,
    ),
    "jaco_wheelchair": RobotSpec(
        name="jaco_wheelchair",
        urdf="kinova_description/robots/kinova.urdf",
        arm_base_link="base",
        arm_joints=_JACO_JOINTS,
        hand_link="j2s6s200_end_effector",
        finger_joints=("j2s6s200_joint_finger_1", "j2s6s200_joint_finger_2"),
        finger_mimic=False,
        finger_open=(0.0, 0.0),
        arm_mount_xyz=(0.10, -0.36, 0.62),
        arm_mount_rpy=(0.0, 0.0, 0.0),
        home=(0.0, 2.9, 1.3, -2.07, 1.4, 0.0),
        kp=(600.0, 800.0, 600.0, 150.0, 150.0, 150.0),
        kv=(30.0, 40.0, 30.0, 6.0, 6.0, 6.0),
        finger_kp=20.0,
        finger_force=2.0,
        revolute_fingers=("j2s6s200_joint_finger_1", "j2s6s200_joint_finger_2"),
        finger_limit=1.51,
    ),
}
"""Every robot model by name; ``panda_wheelchair`` is the default."""

DEFAULT_ROBOT = "panda_wheelchair"


def robot_spec(name: str) -> RobotSpec:
    """The spec of a robot model, or a :class:`RobotError` listing the valid names."""
    try:
        return ROBOTS[name]
    except KeyError:
        raise RobotError(
            f"unknown robot {name!r}; {format_choices(name, ROBOTS, 'robots')}"
        ) from None
