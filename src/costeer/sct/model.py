"""The Shared Control Template (SCT): a linear state machine generated from a plan.

Each state comes from one CAT operation: the actuated frame, a grounded target, the input
mapping, the active constraint and the transition. The SCT is a plain frozen value: it can be
printed, saved as JSON (``costeer.sct.export``) and executed by ``costeer.execution``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any
from typing import Literal as Kind

from costeer.errors import SourceLocation
from costeer.geometry import Pose
from costeer.world.facts import Atom, Formula, Literal

__all__ = [
    "SCT",
    "ConstraintSpec",
    "ForceCondition",
    "FrameRef",
    "MappingSpec",
    "SCTBlock",
    "SCTState",
    "Target",
    "TransitionSpec",
]

AXES = ("x", "y", "z", "-x", "-y", "-z")


def _frozen(d: Mapping[str, Any] | None) -> Mapping[str, Any]:
    return MappingProxyType(dict(d or {}))


@dataclass(frozen=True)
class FrameRef:
    """A grounded frame that moves with its anchor: ``T_world_frame = T_world_anchor @ offset``.

    For a frame fixed to a robot link, ``anchor`` is the robot instance, ``link`` the link and
    ``offset`` is ``T_link_frame``; its world pose needs the robot's kinematics.
    """

    name: str
    """The frame's name in the robot interface's scheme (``costeer.robot.interface``):
    ``lab_microwave/button_contact``, ``lab_microwave/open/edan_arm/start_button``."""
    anchor: str
    """The instance the frame moves with, or ``"world"``."""
    offset: Pose
    """``T_anchor_frame`` (or ``T_link_frame``) [m, rad]."""
    link: str | None = None
    pose_world: Pose | None = None
    """``T_world_frame`` in the world state the SCT was generated from; None for link frames."""
    holder: str | None = None
    """The instance whose frames or set hold the frame, when it is not ``anchor`` (a table's
    place authored ``relative_to`` the microwave beside it); None: the anchor holds it."""

    @property
    def owner(self) -> str:
        """The instance the frame belongs to: the object a state that targets it addresses
        (and may touch), whatever the frame is authored relative to."""
        return self.holder or self.anchor


@dataclass(frozen=True)
class Target:
    """A grounded operation target: a frame, a finger configuration, or a plain value."""

    kind: Kind["frame", "fingers", "value"]
    frame: FrameRef | None = None
    fingers: tuple[float, ...] | None = None
    value: Any = None


@dataclass(frozen=True)
class MappingSpec:
    """How a normalised command (3 axes in [-1, 1], buttons) moves the actuated frame.

    kinds: ``translation_3d`` (steer in 3-D), ``axis_1d`` (along one target axis),
    ``path_start_stop`` (a button starts/stops a point-to-point motion to the target),
    ``coupled_rotation`` (translation input drives a rotation about a target axis),
    ``none`` (the robot acts alone, the person waits), ``walk_goal`` (a humanoid walks to the
    target stance: the person steers the walking goal, forward/sideways/turn, at
    ``speed_mps``; the Automaton sends the target's).
    """

    kind: Kind["translation_3d", "axis_1d", "path_start_stop", "coupled_rotation", "none",
               "walk_goal"]
    axis: str | None = None
    """Target-frame axis for ``axis_1d`` and ``coupled_rotation``."""
    speed_mps: float = 0.10
    """Linear speed at full deflection [m/s]."""
    angular_speed_radps: float = 0.5
    """Angular speed at full deflection [rad/s] (orientation follows the target meanwhile)."""


@dataclass(frozen=True)
class ConstraintSpec:
    """The active constraint of a state, defined by the target frame's axes.

    kinds and params: ``cone`` (half_angle_rad), ``line``, ``plane`` (the plane through the
    target normal to ``axis``), ``box`` (half_extents_m), ``sphere`` (radius_m),
    ``orientation_limit`` (max_angle_rad between ``axis`` of the actuated frame and of the
    target), ``none``.
    """

    kind: Kind["none", "cone", "line", "plane", "box", "sphere", "orientation_limit"]
    axis: str = "z"
    params: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", _frozen(self.params))


@dataclass(frozen=True)
class ForceCondition:
    """``end_effector_force``: leave only once the sensed force along ``axis`` of the target
    frame (the wrist sensor, tared when the state is entered) reaches ``value_n``."""

    axis: str
    value_n: float


@dataclass(frozen=True)
class TransitionSpec:
    """When the state is left.

    kinds: ``pose_reached`` (position and orientation within tolerances), ``position_reached``
    (position within ``tolerance_m``; the orientation is steered towards the target's but is
    not part of the transition, because an actuated frame and its target may differ by design,
    e.g. the fingertip's Z points into the button whose Z points out), ``fingers_done`` (the
    finger motion finished), ``displacement`` (moved ``threshold`` m along ``axis``),
    ``angle_reached`` (rotated ``threshold`` rad), ``stance_reached`` (a humanoid's feet stand
    within ``tolerance_m``/``angle_tolerance_rad`` of the target stance; ``threshold``: the
    most footsteps one plan may take). A ``force`` condition overrides the kind.
    ``timeout_s`` fails the state.
    """

    kind: Kind["pose_reached", "position_reached", "fingers_done", "displacement",
               "angle_reached", "stance_reached"]
    tolerance_m: float = 0.005
    angle_tolerance_rad: float = 0.05
    threshold: float | None = None
    axis: str | None = None
    force: ForceCondition | None = None
    timeout_s: float = 60.0


@dataclass(frozen=True)
class SCTState:
    """One state of the SCT: one grounded CAT operation."""

    index: int
    action_index: int
    """Index of the grounded CAT in the plan."""
    action: str
    args: tuple[str, ...]
    block: str
    operation: str
    """The primitive: ``reach_full_pose``, ``reach_position``, ``move_fingers``, ..."""
    robot: str
    """The robot instance that executes the state."""
    motion_ref: FrameRef | None
    """The actuated frame (None when the robot's fingers are the actuated item)."""
    target: Target
    mapping: MappingSpec
    constraint: ConstraintSpec
    transition: TransitionSpec
    block_effect: tuple[Literal, ...] = ()
    """Grounded effect of the block, set only on the block's last state: apply it when that
    state is left."""
    keywords: Mapping[str, Any] = field(default_factory=dict)
    """The operation's grounded keyword arguments, as written."""
    location: SourceLocation | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "keywords", _frozen(self.keywords))

    @property
    def grounded_action(self) -> str:
        return f"{self.action}({', '.join(self.args)})"


@dataclass(frozen=True)
class SCTBlock:
    """A block boundary: states ``first..last`` (inclusive) and the block's grounded effect."""

    action_index: int
    name: str
    first: int
    last: int
    effect: tuple[Literal, ...]


@dataclass(frozen=True)
class SCT:
    """A generated SCT: linear states with forward transitions only, and block boundaries."""

    states: tuple[SCTState, ...]
    blocks: tuple[SCTBlock, ...]
    plan: tuple[Any, ...]
    """The grounded CATs (``costeer.symbolic.GroundedAction``) the SCT was generated from."""
    initial_facts: frozenset[Atom]
    goal: Formula | None = None

    def __len__(self) -> int:
        return len(self.states)

    def block_of(self, index: int) -> SCTBlock:
        for b in self.blocks:
            if b.first <= index <= b.last:
                return b
        raise IndexError(index)
