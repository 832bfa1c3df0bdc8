"""Rewrite an example-robot-data URDF into a self-contained, Drake- and MuJoCo-loadable one.

``package://example-robot-data/...`` mesh paths are resolved against the installed wheel and
every mesh is converted to .obj next to the new URDF (relative paths ``meshes/NAME.obj``).
The wheelchair link becomes the root and the arm is bolted to it with a fixed joint.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from costeer.errors import RobotError
from costeer.robot.meshes import MeshPart, check_same_extent, convert_mesh, mesh_bounds
from costeer.robot.models import RobotSpec
from costeer.robot.wheelchair import WHEELCHAIR_LINK, wheelchair_link

__all__ = ["MOUNT_JOINT", "example_robot_data_dir", "prepare_urdf"]

MOUNT_JOINT = "wheelchair_to_arm"
_PACKAGE = "package://example-robot-data/"
_DROPPED = ("transmission", "gazebo", "safety_controller")
"""Elements neither backend uses (actuation is defined by the simulator and the controllers)."""


def example_robot_data_dir() -> Path:
    """The ``share/example-robot-data`` folder of the installed wheel (a cmeel wheel)."""
    import importlib.metadata

    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        raise RobotError("the example-robot-data wheel is not installed "
                         "(pip install example-robot-data)") from None
    share = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data")))
    if not (share / "robots").is_dir():
        raise RobotError(f"example-robot-data is installed but {share}/robots is missing")
    return share


def _resolve(filename: str, share: Path) -> Path:
    if filename.startswith(_PACKAGE):
        path = share / filename[len(_PACKAGE):]
    else:
        path = Path(filename)
    if not path.is_file():
        raise RobotError(f"mesh {filename!r} not found (looked at {path})")
    return path


class _Converter:
    """Converts each source mesh once, whatever number of links use it."""

    def __init__(self, share: Path, mesh_dir: Path):
        self.share = share
        self.mesh_dir = mesh_dir
        self.done: dict[tuple[Path, bool], list[MeshPart]] = {}

    def __call__(self, filename: str, split: bool) -> tuple[Path, list[MeshPart]]:
        source = _resolve(filename, self.share)
        key = (source, split)
        if key not in self.done:
            kind = "visual" if split else "collision"
            stem = f"{source.stem}_{kind}"
            parts = convert_mesh(source, self.mesh_dir, stem, split_colours=split)
            converted = mesh_bounds([self.mesh_dir / p.filename for p in parts])
            check_same_extent(converted, mesh_bounds([source]), f"{source.name} -> {stem}",
                              tol_m=1e-4)
            self.done[key] = parts
        return source, self.done[key]


def _mesh_of(element: ET.Element) -> ET.Element | None:
    geometry = element.find("geometry")
    return None if geometry is None else geometry.find("mesh")


def _rewrite_link(link: ET.Element, convert: _Converter, mesh_dir: Path) -> None:
    converted: dict[str, dict[Path, list[Path]]] = {"visual": {}, "collision": {}}
    for tag, split in (("visual", True), ("collision", False)):
        for element in list(link.findall(tag)):
            mesh = _mesh_of(element)
            if mesh is None:
                continue
            source, parts = convert(mesh.get("filename", ""), split)
            converted[tag][source] = [mesh_dir / p.filename for p in parts]
            index = list(link).index(element)
            link.remove(element)
            for i, part in enumerate(parts):
                copy = ET.fromstring(ET.tostring(element))
                copy.set("name", f"{link.get('name')}_{tag}_{part.filename[:-4]}")
                copy_mesh = _mesh_of(copy)
                assert copy_mesh is not None
                copy_mesh.set("filename", f"meshes/{part.filename}")
                if tag == "visual":
                    for old in copy.findall("material"):
                        copy.remove(old)
                    material = ET.SubElement(copy, "material", name=part.filename[:-4])
                    ET.SubElement(material, "color", rgba=" ".join(f"{c:.4g}" for c in part.rgba))
                link.insert(index + i, copy)
    for tag in ("visual", "collision"):
        for i, element in enumerate(link.findall(tag)):
            if not element.get("name"):
                element.set("name", f"{link.get('name')}_{tag}_{i}")
    # A visual mesh rotated against the collision mesh of the same part (same file stem,
    # another file: Panda's visual/link1.dae and collision/link1.stl) is the Collada up-axis
    # mistake. Parts whose visual and collision come from one file prove nothing.
    for v_source, v_files in converted["visual"].items():
        for c_source, c_files in converted["collision"].items():
            if v_source.stem == c_source.stem and v_source != c_source:
                check_same_extent(mesh_bounds(v_files), mesh_bounds(c_files),
                                  f"{v_source.name} of link {link.get('name')!r}", tol_m=0.01)


def prepare_urdf(spec: RobotSpec, out_dir: Path) -> ET.ElementTree[ET.Element]:
    """Write ``out_dir/robot.urdf`` and ``out_dir/meshes/*.obj``; return the URDF tree."""
    share = example_robot_data_dir()
    source = share / "robots" / spec.urdf
    tree = ET.parse(source)
    robot = tree.getroot()
    robot.set("name", spec.name)
    mesh_dir = out_dir / "meshes"
    mesh_dir.mkdir(parents=True, exist_ok=True)
    convert = _Converter(share, mesh_dir)
    for tag in _DROPPED:
        for element in robot.iter():
            for child in list(element.findall(tag)):
                element.remove(child)
    links = {link.get("name"): link for link in robot.findall("link")}
    if spec.arm_base_link not in links:
        raise RobotError(f"{spec.urdf} has no link {spec.arm_base_link!r}")
    for link in links.values():
        _rewrite_link(link, convert, mesh_dir)
    joints = {j.get("name"): j for j in robot.findall("joint")}
    for name in (*spec.arm_joints, *spec.finger_joints):
        if name not in joints:
            raise RobotError(f"{spec.urdf} has no joint {name!r}")
    for name in spec.revolute_fingers:
        joint = joints[name]
        joint.set("type", "revolute")
        limit = joint.find("limit")
        if limit is None:
            limit = ET.SubElement(joint, "limit")
        limit.set("lower", "0")
        limit.set("upper", f"{spec.finger_limit:g}")
    robot.insert(0, wheelchair_link(spec.arm_mount_xyz))
    mount = ET.Element("joint", name=MOUNT_JOINT, type="fixed")
    ET.SubElement(mount, "parent", link=WHEELCHAIR_LINK)
    ET.SubElement(mount, "child", link=spec.arm_base_link)
    ET.SubElement(mount, "origin", xyz=" ".join(f"{v:g}" for v in spec.arm_mount_xyz),
                  rpy=" ".join(f"{v:g}" for v in spec.arm_mount_rpy))
    robot.insert(1, mount)
    ET.indent(tree)
    tree.write(out_dir / "robot.urdf", encoding="unicode", xml_declaration=True)
    return tree
