"""Rewrite a robot's URDF into a self-contained, Drake- and MuJoCo-loadable one.

The URDF is an example-robot-data file or a user's (:class:`~costeer.robot.spec.RobotSpec`).
``package://example-robot-data/...`` mesh paths are resolved against the installed wheel,
other relative paths against the URDF's folder, and every mesh is converted to .obj next to
the new URDF (relative paths ``meshes/NAME.obj``). The wheelchair link becomes the root and
the arm is bolted to it with a fixed joint (links the URDF puts above the arm base, such as a
``world`` link, are dropped); a spec's gripper is added as links (:mod:`.gripper`).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from costeer.errors import RobotError, format_choices
from costeer.robot.meshes import MeshPart, check_same_extent, convert_mesh, mesh_bounds
from costeer.robot.spec import RobotSpec
from costeer.robot.wheelchair import WHEELCHAIR_LINK, wheelchair_link

__all__ = ["MOUNT_JOINT", "example_robot_data_dir", "load_source_urdf", "prepare_urdf",
           "rewrite_meshes"]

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


def _resolve(filename: str, share: Path, urdf_dir: Path) -> Path:
    if filename.startswith(_PACKAGE):
        path = share / filename[len(_PACKAGE):]
    elif filename.startswith("file://"):
        path = Path(filename[len("file://"):])
    else:
        path = urdf_dir / filename
    if not path.is_file():
        raise RobotError(f"mesh {filename!r} not found (looked at {path})")
    return path


class _Converter:
    """Converts each source mesh once, whatever number of links use it."""

    def __init__(self, share: Path, mesh_dir: Path, urdf_dir: Path):
        self.share = share
        self.mesh_dir = mesh_dir
        self.urdf_dir = urdf_dir
        self.done: dict[tuple[Path, bool], list[MeshPart]] = {}

    def __call__(self, filename: str, split: bool) -> tuple[Path, list[MeshPart]]:
        source = _resolve(filename, self.share, self.urdf_dir)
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


def load_source_urdf(urdf: str, from_: str, robot_name: str
                     ) -> tuple[Path, ET.ElementTree[ET.Element]]:
    """Parse a spec's source URDF (``from_``: ``example-robot-data`` or ``file``); the robot
    element is renamed ``robot_name``. A missing or broken file is a :class:`RobotError`."""
    source = example_robot_data_dir() / "robots" / urdf if from_ == "example-robot-data" \
        else Path(urdf)
    try:
        tree = ET.parse(source)
    except (OSError, ET.ParseError) as exc:
        raise RobotError(f"cannot read the URDF {str(source)!r} of robot {robot_name!r}: "
                         f"{exc}") from None
    root = tree.getroot()
    assert root is not None
    root.set("name", robot_name)
    return source, tree


def rewrite_meshes(robot: ET.Element, source: Path, out_dir: Path) -> None:
    """Drop the elements neither backend uses and convert every link's meshes to .obj files
    in ``out_dir/meshes`` (each source mesh once), pointing the URDF at them."""
    mesh_dir = out_dir / "meshes"
    mesh_dir.mkdir(parents=True, exist_ok=True)
    for tag in _DROPPED:
        for element in robot.iter():
            for child in list(element.findall(tag)):
                element.remove(child)
    convert = _Converter(example_robot_data_dir(), mesh_dir, source.parent)
    for link in robot.findall("link"):
        _rewrite_link(link, convert, mesh_dir)


def prepare_urdf(spec: RobotSpec, out_dir: Path) -> ET.ElementTree[ET.Element]:
    """Write ``out_dir/robot.urdf`` and ``out_dir/meshes/*.obj``; return the URDF tree."""
    from costeer.robot.gripper import add_gripper

    source, tree = load_source_urdf(spec.urdf, spec.urdf_from, spec.name)
    robot = tree.getroot()
    links = {link.get("name", ""): link for link in robot.findall("link")}
    if spec.arm_base_link not in links:
        raise RobotError(f"{spec.urdf} has no link {spec.arm_base_link!r}; "
                         f"{format_choices(spec.arm_base_link, links, 'links')}")
    _drop_above(robot, spec.arm_base_link)
    rewrite_meshes(robot, source, out_dir)
    links = {link.get("name", ""): link for link in robot.findall("link")}
    if spec.gripper is not None:
        if spec.gripper.attach_link not in links:
            raise RobotError(f"gripper.attach_link: {spec.urdf} has no link "
                             f"{spec.gripper.attach_link!r}; "
                             f"{format_choices(spec.gripper.attach_link, links, 'links')}")
        add_gripper(robot, spec.gripper, spec.finger_force)
    links = {link.get("name", ""): link for link in robot.findall("link")}
    for name in {spec.hand_link, spec.wrist_link}:
        if name not in links:
            raise RobotError(f"{spec.urdf} has no link {name!r} (hand); "
                             f"{format_choices(name, links, 'links')}")
    joints = {j.get("name", ""): j for j in robot.findall("joint")}
    for name in (*spec.arm_joints, *spec.finger_joints):
        if name not in joints:
            raise RobotError(f"{spec.urdf} has no joint {name!r}; "
                             f"{format_choices(name, joints, 'joints')}")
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


def _drop_above(robot: ET.Element, arm_base_link: str) -> None:
    """Remove what the URDF puts above the arm base (a ``world`` link and its joint)."""
    while True:
        parents = {_end(j, "child"): j for j in robot.findall("joint")}
        joint = parents.get(arm_base_link)
        if joint is None:
            return
        parent = _end(joint, "parent")
        robot.remove(joint)
        used = {e.get("link") for j in robot.findall("joint") for e in j
                if e.tag in ("parent", "child")}
        for link in robot.findall("link"):
            if link.get("name") == parent and parent not in used:
                robot.remove(link)


def _end(joint: ET.Element, tag: str) -> str:
    """The link a joint's ``parent`` or ``child`` element names."""
    element = joint.find(tag)
    if element is None:
        raise RobotError(f"URDF joint {joint.get('name')!r} has no <{tag}> element")
    return element.get("link", "")
