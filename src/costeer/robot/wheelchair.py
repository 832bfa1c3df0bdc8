"""The wheelchair body that carries the arm (EDAN's base in the CATs paper, section V).

A passive rigid body built from primitives, so that it needs no mesh: seat, backrest,
armrests, two drive wheels, two casters, a footrest and the arm's mounting column on the
user's right. Its frame is the robot instance's frame: origin on the floor below the seat
centre, +X ahead of the user, +Z up (docs/conventions.md). The arm base is bolted on top of
the column.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

__all__ = ["WHEELCHAIR_LINK", "wheelchair_link"]

WHEELCHAIR_LINK = "wheelchair_base"
"""Root link of every prepared robot model."""

_FRAME_RGBA = "0.15 0.15 0.17 1"
_CUSHION_RGBA = "0.12 0.22 0.45 1"
_TYRE_RGBA = "0.05 0.05 0.05 1"

# (name, kind, size, xyz, rpy, rgba). Box sizes are full extents [m]; cylinders (radius, length).
_PARTS: list[tuple[str, str, tuple[float, ...], tuple[float, ...], tuple[float, ...], str]] = [
    ("seat", "box", (0.46, 0.46, 0.08), (0.0, 0.0, 0.48), (0, 0, 0), _CUSHION_RGBA),
    ("backrest", "box", (0.08, 0.46, 0.50), (-0.25, 0.0, 0.77), (0, -0.12, 0), _CUSHION_RGBA),
    ("armrest_left", "box", (0.36, 0.06, 0.04), (-0.02, 0.26, 0.68), (0, 0, 0), _FRAME_RGBA),
    ("armrest_right", "box", (0.36, 0.06, 0.04), (-0.02, -0.26, 0.68), (0, 0, 0), _FRAME_RGBA),
    ("frame", "box", (0.50, 0.40, 0.06), (0.0, 0.0, 0.36), (0, 0, 0), _FRAME_RGBA),
    ("wheel_left", "cylinder", (0.30, 0.04), (-0.12, 0.29, 0.30), (1.5708, 0, 0), _TYRE_RGBA),
    ("wheel_right", "cylinder", (0.30, 0.04), (-0.12, -0.29, 0.30), (1.5708, 0, 0), _TYRE_RGBA),
    ("caster_left", "cylinder", (0.07, 0.03), (0.26, 0.18, 0.07), (1.5708, 0, 0), _TYRE_RGBA),
    ("caster_right", "cylinder", (0.07, 0.03), (0.26, -0.18, 0.07), (1.5708, 0, 0), _TYRE_RGBA),
    ("footrest", "box", (0.14, 0.36, 0.03), (0.40, 0.0, 0.12), (0, 0, 0), _FRAME_RGBA),
    ("legrest", "box", (0.04, 0.30, 0.32), (0.30, 0.0, 0.28), (0, 0.35, 0), _FRAME_RGBA),
]


def _mount(mount_xyz: tuple[float, float, float]) -> list[tuple[str, str, tuple[float, ...],
                                                           tuple[float, ...], tuple[float, ...],
                                                           str]]:
    """A column under the arm base and a bracket from the seat frame over the wheel."""
    x, y, z = mount_xyz
    bottom = 0.50
    height = z - bottom
    reach = abs(y) - 0.15
    return [("arm_column", "box", (0.12, 0.12, height), (x, y, bottom + height / 2), (0, 0, 0),
             _FRAME_RGBA),
            ("arm_bracket", "box", (0.08, reach, 0.04), (x, y + np.sign(-y) * reach / 2,
                                                         bottom + 0.02), (0, 0, 0), _FRAME_RGBA),
            ("arm_strut", "box", (0.04, 0.04, bottom - 0.36), (x, -0.17 if y < 0 else 0.17,
                                                               (bottom + 0.36) / 2), (0, 0, 0),
             _FRAME_RGBA)]


def _fmt(values: tuple[float, ...]) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def wheelchair_link(mount_xyz: tuple[float, float, float], mass_kg: float = 40.0) -> ET.Element:
    """The URDF ``<link>`` of the wheelchair, with a mounting column ending at ``mount_xyz``."""
    link = ET.Element("link", name=WHEELCHAIR_LINK)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz="0 0 0.4", rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=f"{mass_kg:g}")
    ET.SubElement(inertial, "inertia", ixx="2.0", iyy="2.0", izz="1.5", ixy="0", ixz="0",
                  iyz="0")
    for name, kind, size, xyz, rpy, rgba in [*_PARTS, *_mount(mount_xyz)]:
        for tag in ("visual", "collision"):
            element = ET.SubElement(link, tag, name=f"wheelchair_{name}_{tag}")
            ET.SubElement(element, "origin", xyz=_fmt(xyz), rpy=_fmt(rpy))
            geometry = ET.SubElement(element, "geometry")
            if kind == "box":
                ET.SubElement(geometry, "box", size=_fmt(size))
            else:
                ET.SubElement(geometry, "cylinder", radius=f"{size[0]:g}", length=f"{size[1]:g}")
            if tag == "visual":
                material = ET.SubElement(element, "material", name=f"wheelchair_{name}")
                ET.SubElement(material, "color", rgba=rgba)
    return link
