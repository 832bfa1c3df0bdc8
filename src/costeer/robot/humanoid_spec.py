"""A humanoid's robot spec: a floating base, two feet with sole frames, two hands.

The same spec-file format as the arms (``docs/robot-format.md``, ``library/robots/g1.yaml``):
a file with ``floating_base:`` describes a biped, read by :func:`load_humanoid_spec` into a
:class:`HumanoidSpec`. :mod:`costeer.humanoid.g1` compiles it once into the URDF Drake loads
and the MJCF MuJoCo loads (one description for both), and the footstep planner, the walking
controller and the whole-body reach read their facts (soles, stance width, hands) from it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator

from costeer.errors import RobotSpecError, SourceLocation, format_choices
from costeer.robot.spec import Vec3
from costeer.robot.spec_load import SpecUrdf, Strict, read_spec_file, urdf_source, validate_spec

__all__ = ["HandSpec", "HumanoidSpec", "is_humanoid_file", "load_humanoid_spec"]


@dataclass(frozen=True)
class HandSpec:
    """One hand: the link it ends in and the palm point that reaches targets."""

    link: str
    palm_point_m: Vec3
    """The point in the link's frame [m] that a reach puts on its target."""


@dataclass(frozen=True)
class HumanoidSpec:
    """A biped as data: where its model comes from and the facts the planners need."""

    name: str
    urdf: str
    """Path inside example-robot-data's ``robots/`` folder, or an absolute path."""
    base_link: str
    """The floating base (a free joint in MuJoCo, a free body in Drake)."""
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
    hands: tuple[tuple[str, HandSpec], ...] = ()
    """``(("left", HandSpec), ("right", HandSpec))``."""
    urdf_from: Literal["example-robot-data", "file"] = "example-robot-data"
    joint_armature: float = 0.01
    """Rotor inertia added to every joint in MuJoCo [kg m^2]."""
    joint_damping: float = 0.1
    """Viscous damping of every joint in MuJoCo [N m s/rad]."""
    description: str = ""
    source: str = ""
    """The spec file (for messages; not part of the robot)."""
    urdf_sha256: str = ""

    def hand(self, name: str) -> HandSpec:
        """The hand called ``name`` (``left``/``right``); unknown names list the valid ones."""
        for key, hand in self.hands:
            if key == name:
                return hand
        raise RobotSpecError(f"robot {self.name!r} has no hand {name!r}; "
                             f"{format_choices(name, [k for k, _ in self.hands], 'hands')}")

    def hand_of_link(self, link: str) -> str | None:
        """The hand whose link is ``link`` (a world file's robot frame), or None."""
        return next((key for key, hand in self.hands if hand.link == link), None)


# -- the file format -------------------------------------------------------------------------

class _Base(Strict):
    link: str


class _Sole(Strict):
    corners_m: list[tuple[float, float]] = Field(min_length=3)
    depth_m: float = Field(ge=0)


class _Feet(Strict):
    left: str
    right: str
    sole: _Sole
    stance_width_m: float = Field(gt=0)


class _HandFile(Strict):
    link: str
    palm_point_m: Vec3 = (0.0, 0.0, 0.0)


class _Hands(Strict):
    left: _HandFile
    right: _HandFile


class _Joints(Strict):
    armature: float = Field(default=0.01, ge=0)
    damping: float = Field(default=0.1, ge=0)


class _HumanoidFile(Strict):
    name: str
    description: str | None = None
    urdf: SpecUrdf
    floating_base: _Base
    feet: _Feet
    hands: _Hands
    standing_rad: dict[str, float] = Field(default_factory=dict)
    joints: _Joints = _Joints()

    @model_validator(mode="after")
    def _two_feet(self) -> _HumanoidFile:
        if self.feet.left == self.feet.right:
            raise ValueError("feet.left and feet.right name the same link")
        return self


def is_humanoid_file(data: dict) -> bool:
    """True for a spec file's mapping that describes a humanoid (it has ``floating_base``)."""
    return "floating_base" in data


def load_humanoid_spec(path: str | Path) -> HumanoidSpec:
    """Read and validate a humanoid spec file; errors name the file, line and column."""
    path = Path(path)
    data, marks = read_spec_file(path)
    if not is_humanoid_file(data):
        raise RobotSpecError(f"robot {data.get('name', path.stem)!r} is not a humanoid: "
                             "a humanoid spec has floating_base, feet and hands",
                             SourceLocation.of(path, 1, 1))
    m = validate_spec(_HumanoidFile, data, marks, path)
    urdf, urdf_from, sha = urdf_source(m.urdf, path, marks)
    return HumanoidSpec(
        name=m.name, urdf=urdf, urdf_from=urdf_from, base_link=m.floating_base.link,
        feet=(m.feet.left, m.feet.right),
        sole_corners_m=tuple((float(x), float(y)) for x, y in m.feet.sole.corners_m),
        sole_depth_m=m.feet.sole.depth_m, standing=tuple(m.standing_rad.items()),
        stance_width_m=m.feet.stance_width_m,
        hands=(("left", HandSpec(m.hands.left.link, m.hands.left.palm_point_m)),
               ("right", HandSpec(m.hands.right.link, m.hands.right.palm_point_m))),
        joint_armature=m.joints.armature, joint_damping=m.joints.damping,
        description=m.description or "", source=str(path), urdf_sha256=sha)
