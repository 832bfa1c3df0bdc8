"""Posture changes of the standing humanoid: lower or raise the pelvis, lean the trunk, shift
the centre of mass between the feet (the DRC's quasi-static posture planner class).

The shared standing program (:class:`~costeer.humanoid.standing.StandingProgram`: both soles
fixed, the CoM ``margin_m`` inside their hull, joint limits, posture cost to the start) plus
the goal's constraints: the pelvis height within 5 mm of start + ``pelvis_dz_m``, the
torso's up axis within 0.02 rad of ``lean_rad`` forward (about the feet's heading), and the
CoM's ground projection within 5 mm of the point ``com_side`` of the way from the feet's
midpoint to a sole's centre (+1 the left sole, -1 the right). SNOPT solves it; the posture
is executed by :func:`~costeer.humanoid.walking.move_to_posture` in double support.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.errors import InputError
from costeer.humanoid.g1 import G1, HumanoidSpec
from costeer.humanoid.standing import StandingProgram, WholeBodyPosture, positions_from_mujoco

__all__ = ["LIMITS", "PostureGoal", "PosturePlan", "plan_posture", "posture_program"]

TORSO = "torso_link"
COM_BOX_M = 0.005
LIMITS = {"pelvis_dz_m": (-0.3, 0.1), "lean_rad": (-0.5, 0.8), "com_side": (-1.0, 1.0)}
"""The goal values accepted (outside them the question is not a posture change)."""


@dataclass(frozen=True)
class PostureGoal:
    """A posture change from the current stance (the default: upright, the CoM midway)."""

    pelvis_dz_m: float = 0.0
    """Pelvis height change [m] (negative: crouch)."""
    lean_rad: float | None = 0.0
    """Trunk pitch forward from upright [rad]; None: free."""
    com_side: float | None = 0.0
    """Where the CoM goes between the feet: 0 midway, +1 over the left sole's centre, -1 over
    the right's; None: anywhere inside the support polygon."""

    def __post_init__(self) -> None:
        for key, (lo, hi) in LIMITS.items():
            value = getattr(self, key)
            if value is not None and not (lo <= value <= hi):
                raise InputError(f"posture {key} = {value} is outside {lo}..{hi}")


@dataclass(frozen=True)
class PosturePlan:
    """A solved posture change."""

    goal: PostureGoal
    posture: WholeBodyPosture
    pelvis_z_m: float
    """Pelvis height of the plan [m] (world)."""
    lean_rad: float
    """Torso pitch forward of the plan [rad]."""

    @property
    def ok(self) -> bool:
        return self.posture.ok


def posture_program(q_start: np.ndarray, goal: PostureGoal, spec: HumanoidSpec = G1,
                    margin_m: float = 0.03) -> StandingProgram:
    """The standing program with ``goal``'s constraints (see the module)."""
    program = StandingProgram(q_start, spec, margin_m)
    ik, W, plant = program.ik, program.W, program.plant
    inf = np.inf
    z = program.point_m(spec.base_link, np.zeros(3))[2] + goal.pelvis_dz_m
    ik.AddPositionConstraint(plant.GetFrameByName(spec.base_link), np.zeros(3), W,
                             np.array([-inf, -inf, z - 0.005]), np.array([inf, inf, z + 0.005]))
    yaw = program.feet_yaw_rad()
    if goal.lean_rad is not None:
        up = np.array([np.sin(goal.lean_rad) * np.cos(yaw), np.sin(goal.lean_rad) * np.sin(yaw),
                       np.cos(goal.lean_rad)])
        ik.AddAngleBetweenVectorsConstraint(W, up, plant.GetFrameByName(TORSO),
                                            np.array([0.0, 0.0, 1.0]), 0.0, 0.02)
    if goal.com_side is not None:
        left, right = (c[:2] for c in program.sole_centres_m)
        mid = 0.5 * (left + right)
        side = left if goal.com_side >= 0 else right
        xy = mid + abs(goal.com_side) * (side - mid)
        A = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0], [0, -1.0, 0]])
        b = np.array([xy[0], -xy[0], xy[1], -xy[1]]) + COM_BOX_M
        program.com_in_box_inequalities(A, b)
    return program


def _lean(program: StandingProgram) -> float:
    R = program.plant.CalcRelativeTransform(program.ctx, program.W,
                                            program.plant.GetFrameByName(TORSO)).rotation()
    up = R.matrix()[:, 2]
    yaw = program.feet_yaw_rad()
    forward = np.array([np.cos(yaw), np.sin(yaw)])
    return float(np.arctan2(up[:2] @ forward, up[2]))


def plan_posture(model: Any, qpos: np.ndarray, goal: PostureGoal, spec: HumanoidSpec = G1,
                 margin_m: float = 0.03, solver: Any = None) -> PosturePlan:
    """Plan the posture change ``goal`` from the MuJoCo state ``qpos`` (of ``model``);
    ``solver`` as :meth:`StandingProgram.solve` (default SNOPT)."""
    program = posture_program(positions_from_mujoco(model, qpos, spec), goal, spec, margin_m)
    _, posture = program.solve(solver)
    return PosturePlan(goal, posture, float(posture.base_pos_m[2]), _lean(program))
