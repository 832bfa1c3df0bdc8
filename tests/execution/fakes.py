"""Test doubles for execution: a kinematic point robot that implements the robot Protocol,
and helpers that build small SCTs by hand.

The robot's hand follows the commanded pose at a bounded speed (no dynamics). A wall (a
half-space) pushes back with a linear spring on the hand's fingertip point, which gives the
wrist force; objects can be attached to the hand (grasped) and dropped (slip).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from costeer.geometry import Pose
from costeer.robot.interface import RobotInfo, RobotState, Wrench
from costeer.sct.model import (
    SCT,
    ConstraintSpec,
    ForceCondition,
    FrameRef,
    MappingSpec,
    SCTBlock,
    SCTState,
    Target,
    TransitionSpec,
)
from costeer.world.facts import Atom, Literal

ROBOT = "bot"
HAND = f"{ROBOT}/hand"


class PointRobot:
    """A kinematic hand: moves towards its target at up to ``speed_mps``/``rate_rps``."""

    def __init__(self, hand: Pose | None = None, objects: dict[str, Pose] | None = None,
                 speed_mps: float = 0.5, rate_rps: float = 2.0,
                 wall: tuple[Sequence[float], Sequence[float], float] | None = None):
        self.hand = hand or Pose.from_xyz_rpy([0.3, 0.0, 0.5])
        self.objects = dict(objects or {})
        self.attached: dict[str, Pose] = {}
        self.speed_mps, self.rate_rps = speed_mps, rate_rps
        self.wall = wall  # (point, outward normal, stiffness N/m)
        self.target: Pose | None = None
        self.posture: np.ndarray | None = None
        """The posture given with the last pose target (None: home)."""
        self.fingers = np.array([0.04, 0.04])
        self.finger_target = self.fingers.copy()
        self.finger_stop: float | None = None  # fingers stop here (holding an object)
        self.t = 0.0
        self.mode = "hold"
        self.commands = 0
        self.joint_pose: Callable[[np.ndarray], Pose] | None = None
        self.joint_commands = 0
        self.q = np.zeros(1)  # the fake "arm"'s joint: where the last joint command put it
        self.q_set: np.ndarray | None = None
        self.joint_rate_rps: float | None = None  # a joint servo this slow lags its set-point
        self._info = RobotInfo(ROBOT, "point", ("j",), ("f1", "f2"), HAND, HAND, [-1], [1],
                               [1], [0, 0], [0.04, 0.04], 100.0)

    # -- Protocol ---------------------------------------------------------------------------
    @property
    def info(self) -> RobotInfo:
        return self._info

    @property
    def time_s(self) -> float:
        return self.t

    def frame_pose(self, name: str) -> Pose:
        if name in (HAND, ROBOT + "/hand"):
            return self.hand
        if name == "world":
            return Pose.identity()
        if name in self.attached:
            return self.hand @ self.attached[name]
        if name in self.objects:
            return self.objects[name]
        raise KeyError(name)

    def frame_names(self) -> tuple[str, ...]:
        return (HAND, "world", *self.objects)

    def _force_w(self) -> np.ndarray:
        if self.wall is None:
            return np.zeros(3)
        point, normal, k = self.wall
        n = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
        depth = float((np.asarray(point) - self.hand.translation_m) @ n)
        return n * k * depth if depth > 0 else np.zeros(3)

    def wrench(self, frame: str = "world") -> Wrench:
        return Wrench(self._force_w(), np.zeros(3), "world")

    def state(self, frames: Sequence[str] = ()) -> RobotState:
        return RobotState(self.t, ("j",), self.q.copy(), [0.0], self.fingers.copy(), self.wrench(),
                          {f: self.frame_pose(f) for f in frames}, self.mode)

    def command_pose(self, frame: str, T_world_target: Pose, *,
                     track_orientation: bool = True,
                     posture: Sequence[float] | np.ndarray | None = None) -> None:
        assert frame == HAND, frame
        self.target = T_world_target
        self.posture = None if posture is None else np.array(posture, dtype=float)
        self.mode = "pose"
        self.commands += 1

    def command_joints(self, q: Sequence[float] | np.ndarray) -> None:
        self.mode = "joints"
        self.q_set = np.asarray(q, dtype=float)
        if self.joint_rate_rps is None:
            self.q = self.q_set.copy()
        if self.joint_pose is not None:  # a fake "arm": the hand pose of a joint value
            self.target = self.joint_pose(self.q)
            self.joint_commands += 1

    def command_fingers(self, targets: Sequence[float] | np.ndarray) -> None:
        self.finger_target = np.asarray(targets, dtype=float)

    def hold(self) -> None:
        self.target = None
        self.mode = "hold"

    def step(self, duration_s: float) -> None:
        self.t = round(self.t + duration_s, 9)
        if self.joint_rate_rps is not None and self.q_set is not None and self.mode == "joints":
            limit = self.joint_rate_rps * duration_s
            self.q = self.q + np.clip(self.q_set - self.q, -limit, limit)
            if self.joint_pose is not None:
                self.target = self.joint_pose(self.q)
        if self.target is not None:
            d_m, d_rad = self.hand.distance_to(self.target)
            s = min(1.0, self.speed_mps * duration_s / d_m if d_m > 0 else 1.0,
                    self.rate_rps * duration_s / d_rad if d_rad > 0 else 1.0)
            self.hand = self.hand.interpolate(self.target, s)
        step = 0.1 * duration_s
        goal = self.finger_target
        if self.finger_stop is not None:
            goal = np.maximum(goal, self.finger_stop)
        self.fingers = self.fingers + np.clip(goal - self.fingers, -step, step)


# -- SCT helpers --------------------------------------------------------------------------
def hand_ref() -> FrameRef:
    return FrameRef(HAND, ROBOT, Pose.identity(), link="hand")


def frame(name: str, anchor: str, offset: Pose) -> FrameRef:
    return FrameRef(name, anchor, offset)


def state(index: int, operation: str, *, target: Target, mapping: MappingSpec,
          transition: TransitionSpec, constraint: ConstraintSpec | None = None,
          motion: FrameRef | None = None, block: str = "b", action: str = "_x.do",
          effect: tuple[Literal, ...] = ()) -> SCTState:
    return SCTState(index, 0, action, ("x", ROBOT), block, operation, ROBOT,
                    motion if motion is not None else (hand_ref() if operation != "move_fingers"
                                                        else None),
                    target, mapping, constraint or ConstraintSpec("none"), transition, effect)


def fingers(index: int, values: Sequence[float], **kw: object) -> SCTState:
    return state(index, "move_fingers", target=Target("fingers", fingers=tuple(values)),
                 mapping=MappingSpec("none"), transition=TransitionSpec("fingers_done"), **kw)


def reach_pose(index: int, target: FrameRef, **kw: object) -> SCTState:
    return state(index, "reach_full_pose", target=Target("frame", frame=target),
                 mapping=MappingSpec("path_start_stop", speed_mps=0.15),
                 transition=TransitionSpec("pose_reached", timeout_s=20.0), **kw)


def reach_position(index: int, target: FrameRef, constraint: ConstraintSpec | None = None,
                   force: ForceCondition | None = None, timeout_s: float = 20.0,
                   **kw: object) -> SCTState:
    return state(index, "reach_position", target=Target("frame", frame=target),
                 mapping=MappingSpec("translation_3d", speed_mps=0.1),
                 transition=TransitionSpec("position_reached", force=force, timeout_s=timeout_s),
                 constraint=constraint, **kw)


def axis_motion(index: int, target: FrameRef, axis: str, threshold_m: float,
                **kw: object) -> SCTState:
    return state(index, "local_axis_motion", target=Target("frame", frame=target),
                 mapping=MappingSpec("axis_1d", axis=axis, speed_mps=0.08),
                 transition=TransitionSpec("displacement", axis=axis, threshold=threshold_m,
                                           timeout_s=20.0),
                 constraint=ConstraintSpec("line", axis), **kw)


def sct_of(states: Sequence[SCTState], blocks: Sequence[tuple[str, int, int, tuple]],
           facts: Sequence[Atom] = (), goal=None) -> SCT:  # type: ignore[no-untyped-def]
    from dataclasses import replace

    states = list(states)
    out = []
    for name, first, last, effect in blocks:
        out.append(SCTBlock(0, name, first, last, tuple(effect)))
        states[last] = replace(states[last], block_effect=tuple(effect))
    return SCT(tuple(states), tuple(out), (), frozenset(facts), goal)


def atom(text: str) -> Atom:
    pred, *args = text.strip("()").split()
    return Atom(pred, tuple(args))


def lit(text: str, positive: bool = True) -> Literal:
    return Literal(atom(text), positive)
