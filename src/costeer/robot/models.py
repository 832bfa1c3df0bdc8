"""The robot models costeer ships, by name, and robot specs by name or path.

A robot model is a spec file in the library's ``robots/`` folder (``library/robots/NAME.yaml``);
a world file's ``robot:`` names one of them or gives the path of a user's spec file (the world
loader makes that path absolute). No Python is needed to add an arm;
a spec with ``floating_base`` is a humanoid (:mod:`costeer.robot.humanoid_spec`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from costeer.errors import RobotSpecError, format_choices
from costeer.robot.humanoid_spec import HumanoidSpec, is_humanoid_file, load_humanoid_spec
from costeer.robot.spec import RobotSpec
from costeer.robot.spec_load import load_robot_spec, read_spec_file

__all__ = [
    "DEFAULT_ROBOT",
    "any_robot_spec",
    "arm_names",
    "check_link_frames",
    "humanoid_spec",
    "is_spec_path",
    "robot_names",
    "robot_spec",
    "robots_dir",
    "world_robot_specs",
]

DEFAULT_ROBOT = "panda_wheelchair"

_MEMO: dict[tuple[str, float], RobotSpec | HumanoidSpec] = {}


def robots_dir() -> Path:
    """The library's folder of robot spec files."""
    from costeer.resources import library_dir

    return library_dir() / "robots"


def robot_names() -> list[str]:
    """The names of the shipped robot models (their spec files' stems), sorted."""
    return sorted(p.stem for p in robots_dir().glob("*.yaml"))


def is_spec_path(ref: str) -> bool:
    """True when a ``robot:`` value is a path to a spec file rather than a library name."""
    return ref.endswith((".yaml", ".yml")) or "/" in ref or "\\" in ref


def robot_spec(ref: str) -> RobotSpec:
    """The spec of a library arm (``panda_wheelchair``) or of an arm's spec file (a path).

    Raises :class:`RobotSpecError` (bad input, exit 2) for an unknown name, listing the valid
    ones, for a spec file that breaks the format, with its file:line:col, and for a humanoid.
    """
    spec = any_robot_spec(ref)
    if not isinstance(spec, RobotSpec):
        raise RobotSpecError(f"robot {ref!r} is a humanoid (floating_base); an arm is needed "
                             f"here: {format_choices(ref, arm_names(), 'arms')}")
    return spec


def humanoid_spec(ref: str) -> HumanoidSpec:
    """The spec of a library humanoid (``g1``) or of a humanoid's spec file (a path)."""
    spec = any_robot_spec(ref)
    if not isinstance(spec, HumanoidSpec):
        raise RobotSpecError(f"robot {ref!r} is not a humanoid (no floating_base)")
    return spec


def any_robot_spec(ref: str) -> RobotSpec | HumanoidSpec:
    """The spec of a library robot or a spec file: an arm's or a humanoid's (it has
    ``floating_base``). Errors as :func:`robot_spec`'s."""
    if is_spec_path(ref):
        path = Path(ref)
        if not path.is_file():
            raise RobotSpecError(f"robot spec file {ref!r} not found; give the path of a "
                                 "spec file (relative to the world file) or a robot name: "
                                 f"{format_choices(ref, robot_names(), 'robots')}")
    else:
        path = robots_dir() / f"{ref}.yaml"
        if not path.is_file():
            raise RobotSpecError(f"unknown robot {ref!r}; "
                                 f"{format_choices(ref, robot_names(), 'robots')}")
    key = (str(path.resolve()), path.stat().st_mtime)
    spec = _MEMO.get(key)
    if spec is None:
        data, _marks = read_spec_file(path)
        spec = load_humanoid_spec(path) if is_humanoid_file(data) else load_robot_spec(path)
        if not is_spec_path(ref) and spec.name != ref:
            raise RobotSpecError(f"library robot file {path.name} is named {spec.name!r}; "
                                 f"a library spec's name is its file name ({ref!r})")
        _MEMO[key] = spec
    return spec


def arm_names() -> list[str]:
    """The shipped robots that are arms (not humanoids), sorted."""
    return [n for n in robot_names()
            if not is_humanoid_file(read_spec_file(robots_dir() / f"{n}.yaml")[0])]


def world_robot_specs(world: Any) -> dict[str, RobotSpec | HumanoidSpec]:
    """The spec of every robot instance of a world, by instance name.

    An unknown name or a missing spec file is reported at the world file's ``robot:`` line;
    an error inside a spec file at its own file:line:col.
    """
    out = {}
    for inst in world.robots:
        try:
            out[inst.name] = any_robot_spec(inst.robot)
        except RobotSpecError as exc:
            if exc.location is not None:
                raise
            raise RobotSpecError(f"instances.{inst.name}.robot: {exc.message}",
                                 inst.robot_at) from None
    return out


def check_link_frames(world: Any, specs: dict[str, RobotSpec | HumanoidSpec]) -> None:
    """Every frame an arm instance fixes to a link (``link:``) names a link of its robot.

    A world written for one arm and run with another (``robot: jaco_wheelchair`` under a
    Panda's ``link: panda_hand``) is bad input, reported at the instance's ``robot:`` line
    with the robot's links, before any planning (the motion model would fail later, as a
    planner error). The robot is prepared for its link names (cached after the first time).
    """
    import xml.etree.ElementTree as ET

    from costeer.robot.description import prepare

    for inst in world.robots:
        spec = specs.get(inst.name)
        linked = {name: f.link for name, f in inst.frames.items() if f.link is not None}
        if not isinstance(spec, RobotSpec) or not linked:
            continue
        root = ET.parse(prepare(spec).urdf_path).getroot()
        links = {el.get("name") for el in root.iter("link")} | {"base", "world"}
        for name, link in sorted(linked.items()):
            if link not in links:
                valid = format_choices(link, sorted(x for x in links if x), "links")
                raise RobotSpecError(
                    f"instances.{inst.name}.frames.{name}.link: {link!r} is not a link of robot "
                    f"{inst.robot!r}; {valid}", inst.robot_at)
