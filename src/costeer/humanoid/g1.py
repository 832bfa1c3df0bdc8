"""The Unitree G1 (29 DoF, 33 kg), compiled from its robot spec into the cache.

The robot is data: ``library/robots/g1.yaml`` (a humanoid spec, ``docs/robot-format.md``),
read into a :class:`~costeer.robot.humanoid_spec.HumanoidSpec`. ``prepare_g1()`` compiles a
spec into ``robot.urdf`` (meshes as .obj, Drake-loadable) and ``robot.xml`` (MuJoCo: a
free-floating base, one torque motor per joint at the URDF's effort limit, box soles under
the feet) under ``$COSTEER_CACHE/humanoids/<name>-<key>``: one description for both engines.
The URDF's collision geometry of a foot is four 5 mm spheres at the sole's corners; the
MuJoCo model replaces them with one box through the spec's corners, so a foot rests flat and
its contact forces sit at the corners the walking controller assumes
(:data:`G1.sole_corners_m`). The cache key covers the spec, the library versions and the
source of the preparation code, so changed code rebuilds the files.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from costeer.errors import RobotError, format_choices
from costeer.robot.humanoid_spec import HandSpec, HumanoidSpec
from costeer.robot.models import humanoid_spec

__all__ = ["G1", "HandSpec", "HumanoidSpec", "PreparedHumanoid", "prepare_g1",
           "prepare_humanoid"]

ROBOT_GROUP = 2
"""Contact bit of the robot's geoms: they touch the terrain, never each other."""

G1 = humanoid_spec("g1")
"""The shipped G1, from ``library/robots/g1.yaml``."""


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
    """The cache key: the spec (not where it was read from), the versions of the libraries
    that shape the files, and the source of the modules that write them."""
    versions = []
    for dist in ("example-robot-data", "mujoco", "trimesh"):
        try:
            versions.append(importlib.metadata.version(dist))
        except importlib.metadata.PackageNotFoundError:
            versions.append("missing")
    code = hashlib.sha256()
    import costeer.robot.meshes
    import costeer.robot.mjcf
    import costeer.robot.urdf
    for module in (costeer.robot.urdf, costeer.robot.mjcf, costeer.robot.meshes):
        code.update(Path(str(module.__file__)).read_bytes())
    code.update(Path(__file__).read_bytes())
    text = json.dumps([repr(replace(spec, source="", description="")), versions,
                       code.hexdigest()])
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _write_urdf(spec: HumanoidSpec, out_dir: Path) -> ET.ElementTree[ET.Element]:
    from costeer.robot.urdf import load_source_urdf, rewrite_meshes

    source, tree = load_source_urdf(spec.urdf, spec.urdf_from, spec.name)
    robot = tree.getroot()
    assert robot is not None
    links = {link.get("name", ""): link for link in robot.findall("link")}
    for needed in (spec.base_link, *spec.feet, *(h.link for _, h in spec.hands)):
        if needed not in links:
            raise RobotError(f"robot {spec.name!r} ({spec.source or spec.urdf}): the URDF has "
                             f"no link {needed!r}; {format_choices(needed, links, 'links')}")
    joints = {j.get("name", "") for j in robot.findall("joint")}
    for name, _value in spec.standing:
        if name not in joints:
            raise RobotError(f"robot {spec.name!r}: standing_rad names {name!r}, not a joint; "
                             f"{format_choices(name, joints, 'joints')}")
    rewrite_meshes(robot, source, out_dir)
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
        joint.armature = spec.joint_armature
        joint.damping = [spec.joint_damping, 0.0, 0.0]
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


def prepare_humanoid(spec: HumanoidSpec = G1) -> PreparedHumanoid:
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


prepare_g1 = prepare_humanoid
"""The name the humanoid package used before humanoids were robot specs."""
