"""A parallel two-finger gripper from its spec (:class:`~costeer.robot.spec.GripperSpec`).

For an arm whose URDF ends at a flange (a UR5's ``tool0``): a box palm fixed to the flange
and two box fingers on prismatic joints, the right one mimicking the left, so that MuJoCo
and Drake load the same gripper from the prepared URDF as from any other.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from costeer.robot.spec import GripperSpec

__all__ = ["add_gripper"]

_PALM_RGBA = "0.25 0.25 0.28 1"
_FINGER_RGBA = "0.55 0.55 0.6 1"


def _fmt(values: tuple[float, ...]) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def _box_link(name: str, size: tuple[float, float, float], xyz: tuple[float, float, float],
              mass: float, rgba: str) -> ET.Element:
    link = ET.Element("link", name=name)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_fmt(xyz), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=f"{mass:g}")
    x, y, z = size
    ET.SubElement(inertial, "inertia", ixx=f"{mass * (y * y + z * z) / 12:.6g}",
                  iyy=f"{mass * (x * x + z * z) / 12:.6g}",
                  izz=f"{mass * (x * x + y * y) / 12:.6g}", ixy="0", ixz="0", iyz="0")
    for tag in ("visual", "collision"):
        element = ET.SubElement(link, tag, name=f"{name}_{tag}")
        ET.SubElement(element, "origin", xyz=_fmt(xyz), rpy="0 0 0")
        ET.SubElement(ET.SubElement(element, "geometry"), "box", size=_fmt(size))
        if tag == "visual":
            material = ET.SubElement(element, "material", name=f"{name}_material")
            ET.SubElement(material, "color", rgba=rgba)
    return link


def _joint(name: str, kind: str, parent: str, child: str, xyz: tuple[float, ...],
           rpy: tuple[float, ...]) -> ET.Element:
    joint = ET.Element("joint", name=name, type=kind)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_fmt(xyz), rpy=_fmt(rpy))
    return joint


def add_gripper(robot: ET.Element, g: GripperSpec, force_n: float) -> None:
    """Append the gripper's links and joints to a URDF ``<robot>``."""
    pz = g.palm_size_m[2]
    robot.append(_box_link(g.palm_link, g.palm_size_m, (0.0, 0.0, pz / 2), g.palm_mass_kg,
                           _PALM_RGBA))
    robot.append(_joint(f"{g.prefix}palm_joint", "fixed", g.attach_link, g.palm_link,
                        g.attach_xyz, g.attach_rpy))
    fy = g.finger_size_m[1]
    for side, sign in (("left", 1.0), ("right", -1.0)):
        link = f"{g.prefix}finger_{side}"
        # The finger's inner face is at palm y = sign * q: touching at q = 0.
        robot.append(_box_link(link, g.finger_size_m, (0.0, sign * fy / 2, g.finger_z_m),
                               g.finger_mass_kg, _FINGER_RGBA))
        joint = _joint(f"{link}_joint", "prismatic", g.palm_link, link, (0, 0, 0), (0, 0, 0))
        ET.SubElement(joint, "axis", xyz=_fmt((0.0, sign, 0.0)))
        ET.SubElement(joint, "limit", lower="0", upper=f"{g.stroke_m:.9g}",
                      effort=f"{force_n:g}", velocity=f"{g.speed_m_s:g}")
        if side == "right":
            ET.SubElement(joint, "mimic", joint=g.finger_joints[0], multiplier="1", offset="0")
        robot.append(joint)
