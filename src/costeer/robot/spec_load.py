"""Read a robot spec file (``docs/robot-format.md``) into a :class:`RobotSpec`.

pydantic models check the shape; every error names the file, line and column, says what was
expected and, for an unknown key, lists the valid ones.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any, Literal, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from costeer.errors import RobotSpecError, SourceLocation, read_source
from costeer.robot.spec import GripperSpec, RobotSpec, Vec3
from costeer.world.load import Marks, load_yaml

__all__ = [
    "SpecPose",
    "SpecUrdf",
    "Strict",
    "load_robot_spec",
    "read_spec_file",
    "urdf_source",
    "validate_spec",
]

_M = TypeVar("_M", bound=BaseModel)


# -- the file format -------------------------------------------------------------------------

class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class SpecPose(Strict):
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 = (0.0, 0.0, 0.0)


class SpecUrdf(Strict):
    example_robot_data: str | None = None
    file: str | None = None

    @model_validator(mode="after")
    def _one(self) -> SpecUrdf:
        if (self.example_robot_data is None) == (self.file is None):
            raise ValueError("give exactly one of example_robot_data or file")
        return self


class _Arm(Strict):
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


class _Hand(Strict):
    link: str
    wrist_link: str | None = None
    tool_frame: SpecPose = SpecPose()
    approach_axis: Literal["x", "y", "z", "-x", "-y", "-z"] = "z"
    closing_axis: Literal["x", "y", "z", "-x", "-y", "-z"] = "y"


class _Fingers(Strict):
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


class _Box(Strict):
    size: Vec3
    mass: float = Field(gt=0)


class _FingerBox(_Box):
    z: float


class _Gripper(Strict):
    kind: Literal["parallel"]
    prefix: str = "gripper_"
    attach_link: str
    attach: SpecPose = SpecPose()
    palm: _Box
    finger: _FingerBox
    stroke_m: float = Field(gt=0)
    force_n: float = Field(gt=0)
    speed_m_s: float = Field(default=0.1, gt=0)
    kp: float = Field(default=2000.0, gt=0)


class _Mount(Strict):
    base: Literal["wheelchair"] = "wheelchair"
    xyz: Vec3
    rpy: Vec3 = (0.0, 0.0, 0.0)


class _Workspace(Strict):
    lower_m: Vec3
    upper_m: Vec3

    @model_validator(mode="after")
    def _ordered(self) -> _Workspace:
        if any(h <= lo for lo, h in zip(self.lower_m, self.upper_m, strict=True)):
            raise ValueError("upper_m must exceed lower_m on every axis")
        return self


class _SpecFile(Strict):
    name: str
    description: str | None = None
    urdf: SpecUrdf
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
    """Read and validate an arm's spec file; errors name the file, line and column."""
    path = Path(path)
    data, marks = read_spec_file(path)
    if "floating_base" in data:
        raise RobotSpecError(f"robot {data.get('name', path.stem)!r} is a humanoid "
                             "(floating_base); an arm is needed here",
                             SourceLocation.of(path, *marks.get(("floating_base", "__key__"))))
    return _compile(validate_spec(_SpecFile, data, marks, path), path, marks)


def read_spec_file(path: Path) -> tuple[dict[str, Any], Marks]:
    """A spec file's YAML mapping and the positions of its keys (for messages)."""
    text = read_source(path, "robot spec", RobotSpecError, form="YAML text")
    data, marks = load_yaml(text, str(path), RobotSpecError)
    if not isinstance(data, dict):
        raise RobotSpecError("a robot spec is a YAML mapping (name, urdf, arm, ...)",
                             SourceLocation.of(path, 1, 1))
    return data, marks


def validate_spec(cls: type[_M], data: dict[str, Any], marks: Marks, path: Path) -> _M:
    """``cls.model_validate(data)``; the first error names the key, file, line and column
    (an unknown key lists the valid ones)."""
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        # A misspelt key shows as an unknown key and a missing one: name the misspelling.
        err = sorted(exc.errors(), key=lambda e: e["type"] != "extra_forbidden")[0]
        loc = tuple(x for x in err["loc"] if not (isinstance(x, str) and "[" in x))
        key = ".".join(str(x) for x in loc) or "(top level)"
        line, col = marks.get(loc)
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            line, col = marks.get((*loc, "__key__"))
            msg = f"unknown key {loc[-1]!r}; valid keys: {', '.join(_keys(cls, loc[:-1]))}"
        elif err["type"] == "missing":
            msg = "missing required key"
        raise RobotSpecError(f"{key}: {msg}", SourceLocation.of(path, line, col)) from None


def _keys(cls: Any, loc: tuple[Any, ...]) -> list[str]:
    """The valid keys of the mapping at ``loc`` in the spec format ``cls``."""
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


def urdf_source(u: SpecUrdf, path: Path, marks: Marks
                ) -> tuple[str, Literal["example-robot-data", "file"], str]:
    """(URDF, where it comes from, hash of a user file's bytes) of a spec's ``urdf:``; a user
    file is relative to the spec file and must exist."""
    if u.file is not None:
        urdf_path = (path.parent / u.file).resolve()
        if not urdf_path.is_file():
            raise RobotSpecError(f"urdf.file: no such file {str(urdf_path)!r}",
                                 SourceLocation.of(path, *marks.get(("urdf", "file"))))
        return str(urdf_path), "file", hashlib.sha256(urdf_path.read_bytes()).hexdigest()[:16]
    return u.example_robot_data or "", "example-robot-data", ""


def _compile(m: _SpecFile, path: Path, marks: Marks) -> RobotSpec:
    urdf, urdf_from, sha = urdf_source(m.urdf, path, marks)
    gripper = None
    if m.gripper is not None:
        g = m.gripper
        gripper = GripperSpec(g.prefix, g.attach_link, g.attach.xyz, g.attach.rpy, g.palm.size,
                              g.palm.mass, g.finger.size, g.finger.z, g.finger.mass,
                              g.stroke_m, g.speed_m_s)
        tool = m.hand.tool_frame if m.hand else SpecPose(xyz=(0.0, 0.0, g.finger.z))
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
