"""A robot spec: one robot installation described as data (``library/robots/*.yaml``).

A spec names the URDF (an ``example-robot-data`` file or a user's), the arm's joints, the
hand link and its tool frame, the fingers with their open and closed values (or a parallel
gripper described by shapes, stroke and force for an arm that has no hand), the mount pose
on the wheelchair, the home posture, the servo gains and the workspace box in the robot's own
frame. The format is ``docs/robot-format.md``. :func:`load_robot_spec` validates a file with
file:line:col in every error; :mod:`costeer.robot.description` compiles a spec for MuJoCo
and Drake, :meth:`RobotSpec.workspace_in_world` for the executor's safety limits.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from costeer.errors import RobotSpecError, SourceLocation
from costeer.geometry import Box, Pose
from costeer.robot.spec_yaml import located_yaml, mark_of

__all__ = ["GripperSpec", "RobotSpec", "load_robot_spec"]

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


# -- the file format -------------------------------------------------------------------------

class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _Pose(_Strict):
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)


class _Urdf(_Strict):
    example_robot_data: str | None = None
    file: str | None = None

    @model_validator(mode="after")
    def _one(self) -> _Urdf:
        if (self.example_robot_data is None) == (self.file is None):
            raise ValueError("give exactly one of example_robot_data or file")
        return self


class _Arm(_Strict):
    base_link: str
    joints: list[str] = Field(min_length=1)
    home_rad: list[float]
    kp: list[float]
    kv: list[float]

    @model_validator(mode="after")
    def _lengths(self) -> _Arm:
        n = len(self.joints)
        for key in ("home_rad", "kp", "kv"):
            if len(getattr(self, key)) != n:
                raise ValueError(f"{key} has {len(getattr(self, key))} values for {n} joints")
        return self


class _Hand(_Strict):
    link: str
    wrist_link: str | None = None
    tool_frame: _Pose = _Pose()
    approach_axis: Literal["x", "y", "z", "-x", "-y", "-z"] = "z"
    closing_axis: Literal["x", "y", "z", "-x", "-y", "-z"] = "y"


class _Fingers(_Strict):
    joints: list[str] = Field(min_length=1)
    coupled: bool = False
    open: list[float]
    closed: list[float]
    kp: float = Field(gt=0)
    force: float = Field(gt=0)
    make_revolute: list[str] = Field(default_factory=list)
    revolute_upper_rad: float = 0.0

    @model_validator(mode="after")
    def _lengths(self) -> _Fingers:
        for key in ("open", "closed"):
            if len(getattr(self, key)) != len(self.joints):
                raise ValueError(f"{key} has {len(getattr(self, key))} values for "
                                 f"{len(self.joints)} finger joints")
        unknown = set(self.make_revolute) - set(self.joints)
        if unknown:
            raise ValueError(f"make_revolute names {sorted(unknown)}, not finger joints")
        return self


class _Box(_Strict):
    size: Vec3
    mass: float = Field(gt=0)


class _FingerBox(_Box):
    z: float


class _Gripper(_Strict):
    kind: Literal["parallel"]
    prefix: str = "gripper_"
    attach_link: str
    attach: _Pose = _Pose()
    palm: _Box
    finger: _FingerBox
    stroke_m: float = Field(gt=0)
    force_n: float = Field(gt=0)
    speed_m_s: float = Field(default=0.1, gt=0)
    kp: float = Field(default=2000.0, gt=0)


class _Mount(_Strict):
    base: Literal["wheelchair"] = "wheelchair"
    xyz: Vec3
    rpy: Vec3 = (0.0, 0.0, 0.0)


class _Workspace(_Strict):
    lower_m: Vec3
    upper_m: Vec3

    @model_validator(mode="after")
    def _ordered(self) -> _Workspace:
        if any(h <= lo for lo, h in zip(self.lower_m, self.upper_m, strict=True)):
            raise ValueError("upper_m must exceed lower_m on every axis")
        return self


class _SpecFile(_Strict):
    name: str
    description: str | None = None
    urdf: _Urdf
    arm: _Arm
    hand: _Hand | None = None
    fingers: _Fingers | None = None
    gripper: _Gripper | None = None
    mount: _Mount
    workspace: _Workspace

    @model_validator(mode="after")
    def _hand_or_gripper(self) -> _SpecFile:
        if self.gripper is None and (self.hand is None or self.fingers is None):
            raise ValueError("give hand and fingers (the URDF's hand), or a gripper")
        if self.gripper is not None and self.fingers is not None:
            raise ValueError("a gripper brings its own fingers: drop fingers")
        return self


# -- loading ---------------------------------------------------------------------------------

def load_robot_spec(path: str | Path) -> RobotSpec:
    """Read and validate a robot spec file; errors name the file, line and column."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise RobotSpecError(f"cannot read robot spec: {exc.strerror or exc}",
                             SourceLocation.of(path)) from None
    data, marks = located_yaml(text, str(path), RobotSpecError)
    if not isinstance(data, dict):
        raise RobotSpecError("a robot spec is a YAML mapping (name, urdf, arm, ...)",
                             SourceLocation.of(path, 1, 1))
    try:
        model = _SpecFile.model_validate(data)
    except ValidationError as exc:
        # A misspelt key shows as an unknown key and a missing one: name the misspelling.
        err = sorted(exc.errors(), key=lambda e: e["type"] != "extra_forbidden")[0]
        loc = tuple(x for x in err["loc"] if not (isinstance(x, str) and "[" in x))
        key = ".".join(str(x) for x in loc) or "(top level)"
        line, col = mark_of(marks, loc)
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            line, col = mark_of(marks, (*loc, "__key__"))
            msg = f"unknown key {loc[-1]!r}; valid keys: {', '.join(_keys(loc[:-1]))}"
        elif err["type"] == "missing":
            msg = "missing required key"
        raise RobotSpecError(f"{key}: {msg}", SourceLocation.of(path, line, col)) from None
    return _compile(model, path, marks)


def _keys(loc: tuple[Any, ...]) -> list[str]:
    """The valid keys of the mapping at ``loc`` in the spec format."""
    cls: Any = _SpecFile
    for part in loc:
        field = cls.model_fields.get(part) if isinstance(part, str) else None
        if field is None:
            return []
        annotation = field.annotation
        args = getattr(annotation, "__args__", ())
        cls = next((a for a in (annotation, *args) if isinstance(a, type)
                    and issubclass(a, BaseModel)), None)
        if cls is None:
            return []
    return sorted(cls.model_fields)


def _compile(m: _SpecFile, path: Path, marks: Any) -> RobotSpec:
    if m.urdf.file is not None:
        urdf_path = (path.parent / m.urdf.file).resolve()
        if not urdf_path.is_file():
            raise RobotSpecError(f"urdf.file: no such file {str(urdf_path)!r}",
                                 SourceLocation.of(path, *mark_of(marks, ("urdf", "file"))))
        urdf, urdf_from = str(urdf_path), "file"
        sha = hashlib.sha256(urdf_path.read_bytes()).hexdigest()[:16]
    else:
        urdf, urdf_from, sha = m.urdf.example_robot_data or "", "example-robot-data", ""
    gripper = None
    if m.gripper is not None:
        g = m.gripper
        gripper = GripperSpec(g.prefix, g.attach_link, g.attach.xyz, g.attach.rpy, g.palm.size,
                              g.palm.mass, g.finger.size, g.finger.z, g.finger.mass,
                              g.stroke_m, g.speed_m_s)
        tool = m.hand.tool_frame if m.hand else _Pose(xyz=(0.0, 0.0, g.finger.z))
        hand_link = m.hand.link if m.hand else gripper.palm_link
        wrist = (m.hand.wrist_link if m.hand else None) or hand_link
        fingers: dict[str, Any] = dict(
            finger_joints=gripper.finger_joints, finger_mimic=True,
            finger_open=(g.stroke_m, g.stroke_m), finger_closed=(0.0, 0.0), finger_kp=g.kp,
            finger_force=g.force_n)
    else:
        assert m.hand is not None and m.fingers is not None
        f = m.fingers
        tool, hand_link = m.hand.tool_frame, m.hand.link
        wrist = m.hand.wrist_link or hand_link
        fingers = dict(finger_joints=tuple(f.joints), finger_mimic=f.coupled,
                       finger_open=tuple(f.open), finger_closed=tuple(f.closed),
                       finger_kp=f.kp, finger_force=f.force,
                       revolute_fingers=tuple(f.make_revolute), finger_limit=f.revolute_upper_rad)
    return RobotSpec(
        name=m.name, urdf=urdf, urdf_from=urdf_from, arm_base_link=m.arm.base_link,
        arm_joints=tuple(m.arm.joints), hand_link=hand_link, wrist_link=wrist,
        tool_xyz=tool.xyz, tool_rpy=tool.rpy, arm_mount_xyz=m.mount.xyz,
        arm_mount_rpy=m.mount.rpy, home=tuple(m.arm.home_rad), kp=tuple(m.arm.kp),
        kv=tuple(m.arm.kv), workspace_lower_m=m.workspace.lower_m,
        workspace_upper_m=m.workspace.upper_m, gripper=gripper, source=str(path),
        urdf_sha256=sha, approach_axis=m.hand.approach_axis if m.hand else "z",
        closing_axis=m.hand.closing_axis if m.hand else "y", description=m.description or "",
        **fingers)
