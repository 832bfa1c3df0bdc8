"""Safety limits and monitors: what stops the robot, and the fault it reports.

- *stale commands*: a person's source that has produced nothing for ``stale_after_s``
  (200 ms) makes the executor hold still until commands are fresh again;
- *force*: a wrist force above ``max_force_n`` stops the robot and reports a fault;
- *workspace*: set-points are clamped into a box (the reachable, obstacle-free region), the
  robot spec's workspace box placed with the robot (:meth:`SafetyLimits.for_robot`);
- *timeouts*: a state that is not left within its ``timeout_s`` fails;
- *held objects*: an object the symbolic state says is grasped must stay rigidly in the
  hand; if it moves more than ``slip_m`` relative to the hand, the state fails (the mug
  slipped), which recovery can act on.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from costeer.geometry import Box, Pose
from costeer.world.facts import Atom

__all__ = ["Fault", "GraspWatch", "SafetyLimits"]


@dataclass(frozen=True)
class SafetyLimits:
    """The executor's safety configuration."""

    stale_after_s: float = 0.2
    """A person's last command older than this means hold still [s]."""
    max_force_n: float = 60.0
    """Wrist force magnitude that stops the robot [N]."""
    workspace: Box | None = None
    """Set-points of the commanded link are clamped into this box (world frame)."""
    max_lead_m: float = 0.05
    """Largest gap kept between the set-point and the measured actuated frame [m]."""
    path_lead_rad: float = 0.05
    """On a planned joint path, the largest joint gap between the set-point and the measured
    arm at full speed [rad]: beyond it the path's progress slows, and stops at twice it, so
    the arm stays on the path the check cleared instead of cutting its own with the joints
    that lag (a saturated Jaco elbow 0.2 rad behind swept the fingertips into the mug on
    the way to the pre-grasp: demo 1 wide seed 13)."""
    slip_m: float = 0.03
    """A held object that moves this far in the hand has slipped [m]."""
    not_tracking_m: float = 0.01
    """A commanded link whose set-point stays this far ahead of it [m] ..."""
    not_tracking_s: float = 2.0
    """... for this long [s] ..."""
    not_tracking_progress_m: float = 0.005
    """... while moving less than this [m] is not tracking: fault ``not_tracking`` (a blocked
    arm, or one stopped at a joint limit, stops early instead of at the state's timeout)."""
    held_predicate: str = "grasped"
    """The predicate ``(P object robot)`` that says an object is held."""

    @classmethod
    def for_robot(cls, spec: Any, T_world_robot: Pose | None = None) -> SafetyLimits:
        """The defaults with a robot's workspace box: its spec's box (robot frame) placed at
        the robot instance's pose ``T_world_robot``. ``spec``: a
        :class:`~costeer.robot.RobotSpec`. ``costeer run`` and the operator station use it."""
        return cls(workspace=spec.workspace_in_world(T_world_robot))


@dataclass(frozen=True)
class Fault:
    """Why execution stopped (or, with recovery, why it replanned)."""

    kind: str
    """``force_limit``, ``timeout``, ``slipped``, ``robot_error``, ``no_plan`` ..."""
    message: str
    state_index: int | None = None
    time_s: float = 0.0
    recoverable: bool = False
    """True when replanning from the current symbolic state may continue the task."""

    def __str__(self) -> str:
        where = f" in state {self.state_index}" if self.state_index is not None else ""
        return f"{self.kind}{where} at t={self.time_s:.2f}s: {self.message}"


@dataclass
class GraspWatch:
    """Watches objects that the world state says are held: each must stay in the hand."""

    limits: SafetyLimits
    grips: dict[str, Pose] = field(default_factory=dict)
    """Held object -> ``T_hand_object`` when the hold began."""

    def held_objects(self, facts: frozenset[Atom], robot: str) -> list[str]:
        p = self.limits.held_predicate
        return sorted(a.args[0] for a in facts
                      if a.predicate == p and len(a.args) == 2 and a.args[1] == robot)

    def update(self, held: list[str], T_w_hand: Pose, poses: dict[str, Pose]) -> str | None:
        """Record new holds, forget released ones; the name of a slipped object, or None."""
        for name in list(self.grips):
            if name not in held:
                del self.grips[name]
        for name in held:
            if name not in poses:
                continue
            T_hand_obj = T_w_hand.inverse() @ poses[name]
            if name not in self.grips:
                self.grips[name] = T_hand_obj
                continue
            drift = float(np.linalg.norm(T_hand_obj.translation_m
                                         - self.grips[name].translation_m))
            if drift > self.limits.slip_m:
                return name
        return None
