"""Build the MuJoCo model (MJCF) of a prepared robot from its prepared URDF.

MuJoCo's own URDF importer gives the kinematics, inertias and meshes (static bodies are not
fused, so every URDF link stays a body and link frames keep their names); this module adds
what a URDF cannot say: position servos on the arm and finger joints with the joint's effort
limit, gravity compensation routed through the actuators (so it counts against their force
limit, as on a torque-controlled arm), grippy finger pads, the wrist force/torque sensor,
joint sensors, self-collision exclusions and a ``home`` keyframe.

Geom groups: 2 = visual (rendered, no contact), 3 = collision (contact, hidden).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np

from costeer.robot.self_collision import self_collision_exclusions
from costeer.robot.spec import RobotSpec
from costeer.robot.wheelchair import WHEELCHAIR_LINK

__all__ = [
    "COLLISION_GROUP",
    "FINGER_FRICTION",
    "VISUAL_GROUP",
    "WRIST_SITE",
    "build_mjcf",
    "finger_actuator_names",
    "spec_from_urdf",
    "squeeze_m",
    "squeeze_range",
]

VISUAL_GROUP = 2
COLLISION_GROUP = 3
WRIST_SITE = "wrist_ft"
"""The site of the wrist F/T sensor, at the wrist link's origin (the spec's ``wrist_link``)."""
FINGER_FRICTION = (1.5, 0.02, 0.0002)
"""Sliding, torsional, rolling friction of finger pads (rubber on ceramic or plastic)."""
ARM_ARMATURE = 0.1
"""Reflected rotor inertia per arm joint [kg m^2]; steadies the servos at a 2 ms step."""


def finger_actuator_names(spec: RobotSpec) -> tuple[str, ...]:
    """Actuator names of the fingers: one for coupled fingers, else one per finger joint."""
    joints = spec.finger_joints[:1] if spec.finger_mimic else spec.finger_joints
    return tuple(f"{j}_servo" for j in joints)


def squeeze_m(spec: RobotSpec, index: int) -> float:
    """How far past the end of its travel finger ``index``'s servo aims when commanded to
    that end on the closing side (m or rad, signed in the closing direction): ``force / kp``,
    so a finger that an object stops pushes with the spec's grasp force whatever the object's
    width, as a force-controlled hand (the Franka hand's ``grasp``) does; a position servo
    aimed at the Panda's 0 m squeezed a 1 cm mug handle with only kp x 5 mm = 10 N, and the
    handle turned in the fingers."""
    sign = 1.0 if spec.finger_closed[index] >= spec.finger_open[index] else -1.0
    return sign * spec.finger_force / spec.finger_kp


def squeeze_range(spec: RobotSpec, index: int, joint_range: Any) -> list[float]:
    """The finger servo's control range: the joint's, widened by :func:`squeeze_m` on the
    closing side."""
    lo, hi = float(joint_range[0]), float(joint_range[1])
    past = squeeze_m(spec, index)
    return [lo + min(past, 0.0), hi + max(past, 0.0)]


def _subtree(spec_body) -> list:
    out = [spec_body]
    for child in spec_body.bodies:
        out += _subtree(child)
    return out


def spec_from_urdf(urdf: ET.ElementTree[ET.Element], out_dir: Path, name: str) -> Any:
    """A ``mujoco.MjSpec`` of a prepared URDF whose meshes sit in ``out_dir`` (radians)."""
    import mujoco

    urdf_root = urdf.getroot()
    assert urdf_root is not None
    root = ET.fromstring(ET.tostring(urdf_root))
    extension = ET.SubElement(root, "mujoco")
    ET.SubElement(extension, "compiler", meshdir=".", strippath="false", discardvisual="false",
                  fusestatic="false", balanceinertia="true", angle="radian")
    source = out_dir / "_mujoco_source.urdf"
    source.write_text(ET.tostring(root, encoding="unicode"))
    try:
        mj = mujoco.MjSpec.from_file(str(source))
    finally:
        source.unlink()
    mj.modelname = name
    mj.compiler.degree = False
    mj.meshdir = "."
    return mj


def build_mjcf(spec: RobotSpec, urdf: ET.ElementTree[ET.Element],
               out_dir: Path) -> list[tuple[str, str]]:
    """Write ``out_dir/robot.xml``; return the self-collision exclusions (body-name pairs)."""
    import mujoco

    mj = spec_from_urdf(urdf, out_dir, spec.name)

    finger_bodies: set[str] = set()
    for joint_name in spec.finger_joints:
        finger_bodies.update(b.name for b in _subtree(mj.joint(joint_name).parent))
    arm_bodies = set(b.name for b in _subtree(mj.body(spec.arm_base_link)))
    for geom in mj.geoms:
        if geom.contype == 0 and geom.conaffinity == 0:
            geom.group = VISUAL_GROUP
        else:
            geom.group = COLLISION_GROUP
            geom.contype, geom.conaffinity = 1, 1
            geom.friction = [1.0, 0.005, 0.0001]
            if geom.parent.name in finger_bodies:
                geom.friction = list(FINGER_FRICTION)
                geom.condim = 4
                # Hard rubber pads: a stiff contact that wins over the other geom's settings,
                # so a 70 N squeeze indents the pad by a fraction of a millimetre.
                geom.priority = 1
                geom.solref = [0.004, 1.0]
                geom.solimp = [0.95, 0.99, 0.001, 0.5, 2.0]
    for name in arm_bodies:
        mj.body(name).gravcomp = 1.0

    for j, joint_name in enumerate(spec.arm_joints):
        joint = mj.joint(joint_name)
        joint.armature = ARM_ARMATURE
        joint.damping = [0.5, 0.0, 0.0]
        joint.actgravcomp = True
        effort = _effort(urdf, joint_name)
        joint.actfrclimited = True
        joint.actfrcrange = [-effort, effort]
        act = mj.add_actuator(name=f"{joint_name}_servo", target=joint_name,
                              trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=spec.kp[j], kv=spec.kv[j])
        act.ctrllimited = True
        act.ctrlrange = joint.range if joint.range[0] < joint.range[1] else [-2 * np.pi, 2 * np.pi]
        act.forcelimited = True
        act.forcerange = [-effort, effort]
    for joint_name in spec.finger_joints:
        joint = mj.joint(joint_name)
        floor = 0.5 if joint.type == mujoco.mjtJoint.mjJNT_SLIDE else 0.02
        joint.damping = [max(float(joint.damping[0]), floor), 0.0, 0.0]
        joint.armature = 0.001
        joint.actgravcomp = True
    for act_name in finger_actuator_names(spec):
        joint_name = act_name.removesuffix("_servo")
        joint = mj.joint(joint_name)
        act = mj.add_actuator(name=act_name, target=joint_name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=spec.finger_kp, kv=0.1 * spec.finger_kp ** 0.5)
        act.ctrllimited = True
        act.ctrlrange = squeeze_range(spec, spec.finger_joints.index(joint_name), joint.range)
        act.forcelimited = True
        act.forcerange = [-spec.finger_force, spec.finger_force]

    for equality in mj.equalities:  # URDF mimic joints: a stiff coupling, as a gear train
        equality.solref = [0.004, 1.0]
        equality.solimp = [0.95, 0.99, 0.001, 0.5, 2.0]

    wrist = mj.body(spec.wrist_link)
    wrist.add_site(name=WRIST_SITE, size=[0.01, 0.01, 0.01], group=4)
    mj.add_sensor(name="wrist_force", type=mujoco.mjtSensor.mjSENS_FORCE,
                  objtype=mujoco.mjtObj.mjOBJ_SITE, objname=WRIST_SITE)
    mj.add_sensor(name="wrist_torque", type=mujoco.mjtSensor.mjSENS_TORQUE,
                  objtype=mujoco.mjtObj.mjOBJ_SITE, objname=WRIST_SITE)
    for joint_name in (*spec.arm_joints, *spec.finger_joints):
        mj.add_sensor(name=f"{joint_name}_pos", type=mujoco.mjtSensor.mjSENS_JOINTPOS,
                      objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=joint_name)
        mj.add_sensor(name=f"{joint_name}_vel", type=mujoco.mjtSensor.mjSENS_JOINTVEL,
                      objtype=mujoco.mjtObj.mjOBJ_JOINT, objname=joint_name)

    model = mj.compile()
    exclusions = self_collision_exclusions(model)
    for body1, body2 in exclusions:
        mj.add_exclude(bodyname1=body1, bodyname2=body2)

    home = np.zeros(model.nq)
    for joint_name, value in zip(spec.arm_joints, spec.home, strict=True):
        home[model.joint(joint_name).qposadr[0]] = value
    for joint_name, value in zip(spec.finger_joints, spec.finger_open, strict=True):
        home[model.joint(joint_name).qposadr[0]] = value
    ctrl = [*spec.home, *spec.finger_open[: len(finger_actuator_names(spec))]]
    mj.add_key(name="home", qpos=home.tolist(), ctrl=ctrl)
    assert mj.body(WHEELCHAIR_LINK) is not None
    mj.compile()
    (out_dir / "robot.xml").write_text(_full_precision_bodies(mj, mj.to_xml()))
    return exclusions


def _full_precision_bodies(mj, xml: str) -> str:
    """MJCF text with body poses at full double precision.

    ``MjSpec.to_xml`` prints 6 significant digits (``0.707107``), which moves a Panda's hand
    by about 1e-6 m; Drake reads the URDF's exact values, and the two must agree closely.
    """
    root = ET.fromstring(xml)
    tree = ET.ElementTree(root)
    for element in tree.iter("body"):
        name = element.get("name")
        if not name:
            continue
        body = mj.body(name)
        pos, quat = np.asarray(body.pos, float), np.asarray(body.quat, float)
        if np.any(pos != 0):
            element.set("pos", " ".join(repr(float(v)) for v in pos))
        if np.any(quat != np.array([1.0, 0.0, 0.0, 0.0])):
            element.set("quat", " ".join(repr(float(v)) for v in quat))
    ET.indent(tree)
    return ET.tostring(root, encoding="unicode")


def _effort(urdf: ET.ElementTree[ET.Element], joint_name: str) -> float:
    for joint in urdf.getroot().findall("joint"):
        if joint.get("name") == joint_name:
            limit = joint.find("limit")
            effort = float(limit.get("effort", 0)) if limit is not None else 0.0
            if effort > 0:
                return effort
    return 50.0
