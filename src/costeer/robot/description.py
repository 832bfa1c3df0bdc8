"""Prepared robot descriptions: the files and facts every backend builds a robot from.

``prepare(ref)`` turns a robot spec (a library name or a spec file, see
:mod:`costeer.robot.models` and ``docs/robot-format.md``) into a folder under the cache,
once: ``robot.urdf`` (Drake-loadable: no ``package://`` paths, .obj meshes, the wheelchair
as root link), ``robot.xml`` (MuJoCo: the same links plus servos, sensors and
self-collision exclusions), ``meshes/*.obj`` and ``description.json``. MuJoCo and Drake load
the same kinematics, so their forward kinematics agree.

The cache lives in ``$COSTEER_CACHE`` (default ``~/.cache/costeer``) under
``robots/<name>-<key>``; the key hashes the preparation code version, the spec and the
versions of example-robot-data, mujoco and trimesh. A first use builds in a temporary folder
and renames it into place, so concurrent first uses are safe (the loser drops its copy).
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import os
import shutil
import tempfile
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

from costeer.errors import RobotError
from costeer.geometry import Pose
from costeer.robot.models import robot_spec
from costeer.robot.spec import RobotSpec

__all__ = ["PREP_VERSION", "JointLimit", "RobotDescription", "cache_dir", "prepare"]

PREP_VERSION = 6
"""Bump when the prepared files change for the same inputs (6: the finger servos' control
range reaches past the closing end, `costeer.robot.mjcf.squeeze_range`)."""


@dataclass(frozen=True)
class JointLimit:
    """Limits of one joint, from the URDF."""

    name: str
    lower: float
    """Lower position limit [rad or m]; -inf for a continuous joint."""
    upper: float
    """Upper position limit [rad or m]; +inf for a continuous joint."""
    velocity: float
    """Speed limit [rad/s or m/s]."""
    effort: float
    """Force or torque limit [N m or N]."""


@dataclass(frozen=True)
class RobotDescription:
    """A prepared robot model: file paths and the names a backend needs."""

    name: str
    directory: Path
    urdf_path: Path
    """Drake-loadable URDF; its root link is ``base_link`` (free in Drake: weld it)."""
    mjcf_path: Path
    """MuJoCo model of the robot alone (fixed base), with actuators and sensors."""
    base_link: str
    """Root link: the wheelchair, whose frame is the robot instance's frame."""
    arm_base_link: str
    arm_joints: tuple[str, ...]
    hand_link: str
    finger_joints: tuple[str, ...]
    finger_mimic: bool
    """True when the second finger joint mirrors the first (one finger motor)."""
    finger_open: tuple[float, ...]
    finger_closed: tuple[float, ...]
    T_base_arm: Pose
    """Pose of ``arm_base_link`` in the robot instance's (wheelchair's) frame."""
    arm_limits: tuple[JointLimit, ...]
    finger_limits: tuple[JointLimit, ...]
    home: tuple[float, ...]
    """A safe arm configuration [rad], used as the initial state of a simulation."""
    collision_exclusions: tuple[tuple[str, str], ...]
    """Link pairs never checked for contact (adjacent or always overlapping)."""
    wrist_link: str
    """The link whose origin carries the wrist force/torque sensor."""
    spec: RobotSpec = field(compare=False, repr=False)
    """The spec the description was compiled from."""

    @property
    def T_hand_tool(self) -> Pose:
        """The tool frame (fingertip centre) in the hand link's frame."""
        return self.spec.T_hand_tool


def cache_dir() -> Path:
    """``$COSTEER_CACHE`` or ``~/.cache/costeer``."""
    env = os.environ.get("COSTEER_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "costeer"


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "missing"


def _key(spec: RobotSpec) -> str:
    text = json.dumps([PREP_VERSION, repr(replace(spec, source="", description="")),
                       _version("example-robot-data"),
                       _version("mujoco"), _version("trimesh")])
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _limits(urdf_root, names: tuple[str, ...]) -> tuple[JointLimit, ...]:
    joints = {j.get("name"): j for j in urdf_root.findall("joint")}
    out = []
    for name in names:
        joint = joints[name]
        attrs = dict(joint.find("limit").attrib) if joint.find("limit") is not None else {}

        def get(key: str, default: float, attrs: dict = attrs) -> float:
            return float(attrs.get(key, default))

        if joint.get("type") == "continuous":
            lower, upper = float("-inf"), float("inf")
        else:
            lower, upper = get("lower", 0.0), get("upper", 0.0)
        out.append(JointLimit(name, lower, upper, get("velocity", 1.0), get("effort", 0.0)))
    return tuple(out)


def _build(spec: RobotSpec, folder: Path) -> None:
    from costeer.robot.mjcf import build_mjcf
    from costeer.robot.urdf import prepare_urdf
    from costeer.robot.wheelchair import WHEELCHAIR_LINK

    tree = prepare_urdf(spec, folder)
    exclusions = build_mjcf(spec, tree, folder)
    root = tree.getroot()
    record = {
        "name": spec.name,
        "base_link": WHEELCHAIR_LINK,
        "arm_base_link": spec.arm_base_link,
        "arm_joints": list(spec.arm_joints),
        "hand_link": spec.hand_link,
        "finger_joints": list(spec.finger_joints),
        "finger_mimic": spec.finger_mimic,
        "finger_open": list(spec.finger_open),
        "finger_closed": list(spec.finger_closed),
        "wrist_link": spec.wrist_link,
        "arm_mount": {"xyz": list(spec.arm_mount_xyz), "rpy": list(spec.arm_mount_rpy)},
        "arm_limits": [asdict(j) for j in _limits(root, spec.arm_joints)],
        "finger_limits": [asdict(j) for j in _limits(root, spec.finger_joints)],
        "home": list(spec.home),
        "collision_exclusions": [list(p) for p in exclusions],
    }
    (folder / "description.json").write_text(json.dumps(record, indent=1))


def _load(folder: Path, spec: RobotSpec) -> RobotDescription:
    r = json.loads((folder / "description.json").read_text())
    mount = r["arm_mount"]
    return RobotDescription(
        name=r["name"], directory=folder, urdf_path=folder / "robot.urdf",
        mjcf_path=folder / "robot.xml", base_link=r["base_link"],
        arm_base_link=r["arm_base_link"], arm_joints=tuple(r["arm_joints"]),
        hand_link=r["hand_link"], finger_joints=tuple(r["finger_joints"]),
        finger_mimic=bool(r["finger_mimic"]), finger_open=tuple(r["finger_open"]),
        finger_closed=tuple(r["finger_closed"]), wrist_link=r["wrist_link"], spec=spec,
        T_base_arm=Pose.from_xyz_rpy(mount["xyz"], mount["rpy"]),
        arm_limits=tuple(JointLimit(**j) for j in r["arm_limits"]),
        finger_limits=tuple(JointLimit(**j) for j in r["finger_limits"]),
        home=tuple(r["home"]),
        collision_exclusions=tuple((a, b) for a, b in r["collision_exclusions"]),
    )


_MEMO: dict[str, RobotDescription] = {}


def prepare(robot: str | RobotSpec) -> RobotDescription:
    """The prepared description of a robot (a library name, a spec file or a loaded spec),
    building it into the cache on first use.

    Raises :class:`~costeer.errors.RobotSpecError` for an unknown name (listing the valid
    ones) or a bad spec file, :class:`RobotError` for a failed preparation (missing wheel, a
    URDF without the spec's links, a mesh that converts rotated).
    """
    spec = robot if isinstance(robot, RobotSpec) else robot_spec(robot)
    folder = cache_dir() / "robots" / f"{spec.name}-{_key(spec)}"
    memo = _MEMO.get(str(folder))
    if memo is not None:
        return memo
    if not (folder / "description.json").is_file():
        folder.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{spec.name}-", dir=folder.parent))
        try:
            _build(spec, tmp)
            try:
                os.rename(tmp, folder)
            except OSError:
                if not (folder / "description.json").is_file():
                    raise
        except Exception as exc:
            if isinstance(exc, RobotError):
                raise
            raise RobotError(f"preparing robot {spec.name!r} failed: {exc}") from exc
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    description = _load(folder, spec)
    _MEMO[str(folder)] = description
    return description
