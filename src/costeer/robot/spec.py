"""A robot spec: one robot installation described as data (``library/robots/*.yaml``).

A spec (:class:`RobotSpec`, read by :func:`costeer.robot.spec_load.load_robot_spec`) names
the URDF (an ``example-robot-data`` file or a user's), the arm's joints, the hand link and
its tool frame, the fingers with their open and closed values (or a parallel
gripper described by shapes, stroke and force for an arm that has no hand), the mount pose
on the wheelchair, the home posture, the servo gains and the workspace box in the robot's own
frame. The format is ``docs/robot-format.md``. :mod:`costeer.robot.description` compiles a
spec for MuJoCo and Drake, :meth:`RobotSpec.workspace_in_world` for the executor's safety
limits.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from costeer.geometry import Box, Pose

__all__ = ["GripperSpec", "RobotSpec"]

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class GripperSpec:
    """A parallel two-finger gripper built from boxes, for an arm whose URDF has no hand.

    Links: ``<prefix>palm`` fixed to ``attach_link``; ``<prefix>finger_left`` and
    ``<prefix>finger_right`` slide along palm +Y and -Y, from touching (0) to ``stroke_m``.
    """

    prefix: str
    attach_link: str
    attach_xyz: Vec3
    attach_rpy: Vec3
    palm_size_m: Vec3
    """Full extents of the palm box [m]; the box spans palm z in [0, size z]."""
    palm_mass_kg: float
    finger_size_m: Vec3
    """Full extents of one finger box [m] (y: its thickness)."""
    finger_z_m: float
    """Palm z of the finger boxes' centres [m]."""
    finger_mass_kg: float
    stroke_m: float
    """Travel of each finger from closed (touching) to open [m]."""
    speed_m_s: float

    @property
    def palm_link(self) -> str:
        return f"{self.prefix}palm"

    @property
    def finger_joints(self) -> tuple[str, str]:
        return (f"{self.prefix}finger_left_joint", f"{self.prefix}finger_right_joint")


@dataclass(frozen=True)
class RobotSpec:
    """One robot installation, as its spec file gives it (see ``docs/robot-format.md``)."""

    name: str
    """The robot model name (``robot: panda_wheelchair`` in a world file)."""
    urdf: str
    """Source URDF: relative to example-robot-data's ``robots/`` folder, or an absolute path."""
    urdf_from: Literal["example-robot-data", "file"]
    arm_base_link: str
    """The arm's root link; it is bolted to the wheelchair's arm mount."""
    arm_joints: tuple[str, ...]
    """Actuated arm joints, base to tip."""
    hand_link: str
    """The link whose frame world files' hand frames use (``frames: {hand: {link: ...}}``)."""
    wrist_link: str
    """The link at whose origin the wrist force/torque sensor sits (the hand's parent side)."""
    tool_xyz: Vec3
    """The tool frame (fingertip centre) in the hand link's frame [m] ..."""
    tool_rpy: Vec3
    """... and its orientation [rad]."""
    finger_joints: tuple[str, ...]
    """Finger joints in the order of a world file's ``fingers: [...]`` list."""
    finger_mimic: bool
    """True when the fingers are coupled (one motor, the second joint mirrors the first)."""
    finger_open: tuple[float, ...]
    """Finger positions of the open hand [m or rad]."""
    finger_closed: tuple[float, ...]
    """Finger positions of the empty closed hand [m or rad]."""
    arm_mount_xyz: Vec3
    """Arm base position in the wheelchair frame [m]."""
    arm_mount_rpy: Vec3
    """Arm base orientation in the wheelchair frame [rad]."""
    home: tuple[float, ...]
    """The resting configuration of the arm joints [rad], clear of the wheelchair."""
    kp: tuple[float, ...]
    """Position-servo stiffness per arm joint [N m/rad]."""
    kv: tuple[float, ...]
    """Position-servo damping per arm joint [N m s/rad]."""
    finger_kp: float
    """Finger servo stiffness [N/m or N m/rad]."""
    finger_force: float
    """Finger actuator force limit [N or N m] (the gripper's grasp force)."""
    workspace_lower_m: Vec3
    """Lower corner of the box the hand link's origin stays in, robot frame [m]."""
    workspace_upper_m: Vec3
    """Upper corner of that box, robot frame [m]."""
    revolute_fingers: tuple[str, ...] = ()
    """Finger joints that the source URDF declares ``fixed`` and that move on the real hand;
    preparation makes them revolute in ``[0, finger_limit]``."""
    finger_limit: float = 0.0
    """Upper limit for ``revolute_fingers`` [rad]."""
    gripper: GripperSpec | None = None
    """The gripper built from the spec, when the URDF has no hand."""
    approach_axis: str = "z"
    """The hand link's axis that approaches what the hand grasps (``x``, ``-y`` ...)."""
    closing_axis: str = "y"
    """The hand link's axis the fingers close along."""
    description: str = ""
    source: str = ""
    """The spec file (for messages; not part of the robot)."""
    urdf_sha256: str = ""
    """Hash of a user URDF file's text (prepared models are rebuilt when it changes)."""

    @property
    def T_hand_tool(self) -> Pose:
        """The tool frame (fingertip centre) in the hand link's frame."""
        return Pose.from_xyz_rpy(self.tool_xyz, self.tool_rpy)

    def workspace_in_world(self, T_world_robot: Pose | None = None) -> Box:
        """The workspace box placed with the robot instance (an oriented box in the world)."""
        box = Box.from_bounds(self.workspace_lower_m, self.workspace_upper_m)
        T = T_world_robot or Pose.identity()
        return Box(T @ box.T_w_box, box.half_extents_m)
