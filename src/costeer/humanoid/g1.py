"""The Unitree G1 (29 DoF, 33 kg) from example-robot-data, prepared once into the cache.

``prepare_g1()`` writes ``robot.urdf`` (meshes as .obj, Drake-loadable) and ``robot.xml``
(MuJoCo: a free-floating pelvis, one torque motor per joint at the URDF's effort limit, box
soles under the feet) under ``$COSTEER_CACHE/humanoids/g1-<key>``. The URDF's collision
geometry of a foot is four 5 mm spheres at the sole's corners; the MuJoCo model replaces
them with one box through the same corners, so a foot rests flat and its contact forces sit
at the corners the walking controller assumes (:data:`G1.sole_corners_m`).
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from costeer.errors import RobotError

__all__ = ["G1", "HUMANOID_PREP_VERSION", "HumanoidSpec", "PreparedHumanoid", "prepare_g1"]

HUMANOID_PREP_VERSION = 1
"""Bump when the prepared files change for the same inputs."""

ROBOT_GROUP = 2
"""Contact bit of the robot's geoms: they touch the terrain, never each other."""


@dataclass(frozen=True)
class HumanoidSpec:
    """A biped as data: where its model comes from and the facts the planners need."""

    name: str
    urdf: str
    """Path inside example-robot-data's ``robots/`` folder."""
    base_link: str
    feet: tuple[str, str]
    """Links of the (left, right) feet; their frames are the ankle-roll joints."""
    sole_corners_m: tuple[tuple[float, float], ...]
    """Sole corners (x, y) in a foot's frame [m], counter-clockwise."""
    sole_depth_m: float
    """Height of the sole plane below the foot frame [m]."""
    standing: tuple[tuple[str, float], ...]
    """Joint angles of the standing posture [rad] (others zero)."""
    stance_width_m: float
    """Nominal distance between the feet's frames, side to side [m]."""


G1 = HumanoidSpec(
    name="g1",
    urdf="g1_description/urdf/g1_29dof_rev_1_0.urdf",
    base_link="pelvis",
    feet=("left_ankle_roll_link", "right_ankle_roll_link"),
    sole_corners_m=((-0.05, -0.03), (0.125, -0.03), (0.125, 0.03), (-0.05, 0.03)),
    sole_depth_m=0.035,
    standing=(
        ("left_hip_pitch_joint", -0.35), ("left_knee_joint", 0.7),
        ("left_ankle_pitch_joint", -0.35),
        ("right_hip_pitch_joint", -0.35), ("right_knee_joint", 0.7),
        ("right_ankle_pitch_joint", -0.35),
        ("left_shoulder_roll_joint", 0.2), ("right_shoulder_roll_joint", -0.2),
        ("left_elbow_joint", 0.6), ("right_elbow_joint", 0.6),
    ),
    stance_width_m=0.24,
)


@dataclass(frozen=True)
class PreparedHumanoid:
    """Paths of a prepared humanoid model."""

    spec: HumanoidSpec
    directory: Path
    urdf_path: Path
    mjcf_path: Path


def _cache_root() -> Path:
    env = os.environ.get("COSTEER_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "costeer"


def _key(spec: HumanoidSpec) -> str:
    versions = []
    for dist in ("example-robot-data", "mujoco", "trimesh"):
        try:
            versions.append(importlib.metadata.version(dist))
        except importlib.metadata.PackageNotFoundError:
            versions.append("missing")
    text = json.dumps([HUMANOID_PREP_VERSION, repr(spec), versions])
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _write_urdf(spec: HumanoidSpec, out_dir: Path) -> ET.ElementTree[ET.Element]:
    from costeer.robot.urdf import _DROPPED, _Converter, _rewrite_link, example_robot_data_dir

    share = example_robot_data_dir()
    tree = ET.parse(share / "robots" / spec.urdf)
    robot = tree.getroot()
    assert robot is not None
    robot.set("name", spec.name)
    mesh_dir = out_dir / "meshes"
    mesh_dir.mkdir(parents=True, exist_ok=True)
    for tag in _DROPPED:
        for element in robot.iter():
            for child in list(element.findall(tag)):
                element.remove(child)
    convert = _Converter(share, mesh_dir, (share / "robots" / spec.urdf).parent)
    links = {link.get("name"): link for link in robot.findall("link")}
    for needed in (spec.base_link, *spec.feet):
        if needed not in links:
            raise RobotError(f"{spec.urdf} has no link {needed!r}")
    for link in links.values():
        _rewrite_link(link, convert, mesh_dir)
    ET.indent(tree)
    tree.write(out_dir / "robot.urdf", encoding="unicode", xml_declaration=True)
    return tree


def _write_mjcf(spec: HumanoidSpec, urdf: ET.ElementTree[ET.Element], out_dir: Path) -> None:
    import mujoco

    from costeer.robot.mjcf import spec_from_urdf

    mj = spec_from_urdf(urdf, out_dir, spec.name)
    base = mj.body(spec.base_link)
    base.add_freejoint(name="floating_base")
    for geom in list(mj.geoms):
        if geom.contype == 0 and geom.conaffinity == 0:
            geom.group = 2
            continue
        geom.group = 3
        geom.contype, geom.conaffinity = ROBOT_GROUP, 0
        if geom.parent.name in spec.feet:
            mj.delete(geom)
    corners = np.asarray(spec.sole_corners_m)
    centre = corners.mean(axis=0)
    half = (corners.max(axis=0) - corners.min(axis=0)) / 2
    for foot in spec.feet:
        body = mj.body(foot)
        body.add_geom(name=f"{foot}_sole", type=mujoco.mjtGeom.mjGEOM_BOX, group=3,
                      size=[half[0], half[1], 0.005],
                      pos=[centre[0], centre[1], -spec.sole_depth_m + 0.005],
                      contype=ROBOT_GROUP, conaffinity=0, condim=3, friction=[1.0, 0.01, 1e-4],
                      rgba=[0.2, 0.2, 0.2, 1])
        body.add_site(name=f"{foot}_sole", pos=[0, 0, -spec.sole_depth_m], group=4)
    for joint in mj.joints:
        if joint.type != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        joint.armature = 0.01
        joint.damping = [0.1, 0.0, 0.0]
        limit = _effort(urdf, joint.name)
        act = mj.add_actuator(name=f"{joint.name}_motor", target=joint.name,
                              trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.ctrllimited = True
        act.ctrlrange = [-limit, limit]
    model = mj.compile()
    qpos = np.zeros(model.nq)
    qpos[2] = 0.75
    qpos[3] = 1.0
    for name, value in spec.standing:
        qpos[model.joint(name).qposadr[0]] = value
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    qpos[2] -= min(float(data.site(f"{foot}_sole").xpos[2]) for foot in spec.feet) - 1e-4
    mj.add_key(name="standing", qpos=qpos.tolist())
    mj.compile()
    (out_dir / "robot.xml").write_text(mj.to_xml())


def _effort(urdf: ET.ElementTree[ET.Element], joint_name: str) -> float:
    root = urdf.getroot()
    assert root is not None
    for joint in root.findall("joint"):
        if joint.get("name") == joint_name:
            limit = joint.find("limit")
            effort = float(limit.get("effort", "0")) if limit is not None else 0.0
            if effort > 0:
                return effort
    raise RobotError(f"joint {joint_name!r} has no effort limit in the URDF")


def prepare_g1(spec: HumanoidSpec = G1) -> PreparedHumanoid:
    """The prepared humanoid, built into the cache on first use (concurrent uses are safe)."""
    folder = _cache_root() / "humanoids" / f"{spec.name}-{_key(spec)}"
    if not (folder / "robot.xml").is_file():
        folder.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{spec.name}-", dir=folder.parent))
        try:
            _write_mjcf(spec, _write_urdf(spec, tmp), tmp)
            try:
                os.rename(tmp, folder)
            except OSError:
                if not (folder / "robot.xml").is_file():
                    raise
        except RobotError:
            raise
        except Exception as exc:
            raise RobotError(f"preparing humanoid {spec.name!r} failed: {exc}") from exc
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    return PreparedHumanoid(spec, folder, folder / "robot.urdf", folder / "robot.xml")
