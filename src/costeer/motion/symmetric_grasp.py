"""Choose the symmetric copy of a grasp the arm can reach (a turned mug).

An object-robot set is authored in its object's frame, so it turns with the object: a mug
turned half round asks the hand to come from behind it, out of reach. When the object's
template declares a symmetry (:mod:`costeer.objects.symmetry`), every turn of the set about
the axis that keeps the excepted shapes (the handle) behind the body grasps the same body.
:func:`choose_symmetric_grasps` keeps the authored set when the arm reaches its targets, and
otherwise takes the reachable copy with the smallest turn. It runs inside
:func:`costeer.pipeline.plan_task`, so ``plan --check``, execution and every replan read the
same, turned frames (one rule, one place). Reachability is IK from the arm's nominal posture
at each target of the set (the pose, or for a ``reach_position`` the position with the rotation
the hand brings from the set's previous pose target), within the state's tolerances; no
collisions (the check judges the motions themselves).
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.constraints import PoseConstraint
from costeer.motion.ik import solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.program import SolverOptions
from costeer.motion.targets import actuated_frame
from costeer.objects.symmetry import Symmetry, clear_turns, symmetry_of
from costeer.robot.models import any_robot_spec
from costeer.robot.spec import RobotSpec
from costeer.sct.model import SCT, SCTState
from costeer.sct.turn import set_frame_prefix, turn_set_frames

__all__ = ["choose_symmetric_grasps", "symmetric_sets"]

_SCREEN = SolverOptions(restarts=3)
"""IK for the screen: a few restarts (a copy it misses is judged by the check's own IK when
no copy passes; each failed solve with the default 10 restarts took ~2 s)."""
_MIN_RADIUS_M = 1e-3
"""A target closer than this to the axis says nothing about the hand's side."""


def symmetric_sets(sct: SCT, world: Any) -> list[tuple[int, str, Symmetry]]:
    """(grounded CAT index, set prefix, symmetry) of each set a state targets whose object's
    template declares a symmetry."""
    found: dict[tuple[int, str], Symmetry] = {}
    cache: dict[str, Symmetry | None] = {}
    for s in sct.states:
        ref = s.target.frame if s.target.kind == "frame" else None
        prefix = set_frame_prefix(ref)
        if ref is None or prefix is None or (s.action_index, prefix) in found:
            continue
        if ref.anchor not in cache:
            cache[ref.anchor] = symmetry_of(world, ref.anchor)
        sym = cache[ref.anchor]
        if sym is not None:
            found[(s.action_index, prefix)] = sym
    return [(i, p, sym) for (i, p), sym in found.items()]


def _group(sct: SCT, index: int, prefix: str) -> list[SCTState]:
    return [s for s in sct.states if s.action_index == index and s.target.kind == "frame"
            and set_frame_prefix(s.target.frame) == prefix]


def _hand_side(states: list[SCTState], sym: Symmetry) -> np.ndarray | None:
    """The set's target nearest the axis, off it (the grasp: where the hand meets the body)."""
    best = None
    for s in states:
        assert s.target.frame is not None
        p = np.asarray(s.target.frame.offset.translation_m, dtype=float)
        axis = np.zeros(3)
        axis["xyz".index(sym.axis)] = 1.0
        radial = float(np.linalg.norm(p - (p @ axis) * axis))
        if radial > _MIN_RADIUS_M and (best is None or radial < best[0]):
            best = (radial, p)
    return None if best is None else best[1]


@lru_cache(maxsize=8)
def _arm(robot: str, T_world_robot: Pose) -> KinematicModel:
    """The arm's kinematics without obstacles, kept per process: a model builds its IK seed
    library once, and every plan (each replan too) asks again."""
    return KinematicModel.for_robot(robot, T_world_robot=T_world_robot, obstacles=[])


def _reachable(model: KinematicModel, states: list[SCTState]) -> bool:
    rotation = None
    for s in states:
        frame = actuated_frame(s)
        ref = s.target.frame
        if frame is None or ref is None or ref.pose_world is None:
            continue
        if s.operation == "reach_full_pose":
            goal = ref.pose_world
        elif s.operation == "reach_position" and rotation is not None:
            goal = Pose(rotation, ref.pose_world.translation_m)
        else:
            continue
        rotation = goal.rotation
        c = PoseConstraint(frame, goal, position_tol_m=s.transition.tolerance_m / np.sqrt(3.0),
                           angle_tol_rad=s.transition.angle_tolerance_rad, name="target")
        if not solve_ik(model, [c], nominal_q=model.nominal_q, options=_SCREEN).ok:
            return False
    return True


def choose_symmetric_grasps(sct: SCT, world: Any,
                            models: Mapping[str, KinematicModel] | None = None) -> SCT:
    """``sct`` with each symmetric object's set turned to the copy the arm reaches (the
    authored one when it does, else the smallest reachable turn; the authored one when none
    does, so the check names the target out of reach)."""
    chosen = sct
    built: dict[str, KinematicModel] = dict(models or {})
    for index, prefix, sym in symmetric_sets(sct, world):
        states = _group(sct, index, prefix)
        side = _hand_side(states, sym)
        robot = states[0].robot
        if side is None:
            continue
        if robot not in built:
            r = world.instance(robot)
            if r.robot is None or not isinstance(any_robot_spec(r.robot), RobotSpec):
                continue  # a humanoid's reach is judged by its own standing check
            built[robot] = _arm(r.robot, r.pose or Pose.identity())
        for turn in clear_turns(sym, side):
            candidate = turn_set_frames(chosen, index, prefix, sym.turn(turn)) if turn else chosen
            if _reachable(built[robot], _group(candidate, index, prefix)):
                chosen = candidate
                break
    return chosen
