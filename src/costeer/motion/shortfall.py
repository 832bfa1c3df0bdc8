"""Stop a straight insertion short of its target when the arm cannot reach that deep.

A place set authored in the object's frame puts a mug deep in a microwave's cavity; with the
microwave 10 cm further away or turned 25 degrees, that point can lie beyond the arm's reach
while most of the cavity does not (the Panda stretched its elbow straight and stopped 3-5 cm
behind the set-point: ``not_tracking``). A ``reach_position`` whose CAT gives ``shortfall = d``
(metres, usually a value of the set: ``pset.place_shortfall``) may stop up to ``d`` short of
its target, back along the line towards the previous pose target of the same set (the
pre-place): the author says how much of the approach still counts as placed.
:func:`choose_shortfalls` keeps the authored target when the arm reaches it, and otherwise
moves it back by the smallest reachable step plus a margin (off the stretched arm,
whose line motion jumps or drops an elbow into the table), never beyond ``d``: the stop is
:data:`MARGIN_M` behind the deepest point of the line (extended past the target) that the arm
reaches, the authored target when that point lies beyond it. It runs inside
:func:`costeer.pipeline.plan_task` like the symmetric grasp, so ``plan --check``, execution and
every replan read the same moved frame. How deep the arm gets is the line followed as the check
follows it (:func:`costeer.motion.cartesian.advance`), from the best of a few postures at the
line's start (the posture library's), with the world's static scene and its jointed parts as
the states before leave them (the door the set opened): a waypoint where an arm link meets
them (the forearm on the table, as a stretched Panda lowers its elbow into a microwave 10 cm
further away; the elbow on the open door of a microwave turned 20 degrees) ends the depth as a
waypoint out of reach does. The target's own object counts too (its walls and its open door:
the depth is followed clear of them, although the check lets the state touch it). The check
then judges the motions themselves, with the whole scene (the loose objects, the held
one).
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.attached import detach, rest
from costeer.motion.cartesian import TRACK_M, TRACK_RAD, advance
from costeer.motion.constraints import PoseConstraint
from costeer.motion.ik import solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.online import LIMIT_MARGIN_RAD, limit_margin
from costeer.motion.parts import MovingParts
from costeer.motion.program import SolverOptions
from costeer.motion.scene import obstacles_from_world
from costeer.motion.seeds import ranked_seeds
from costeer.motion.targets import actuated_frame, planning_tolerances
from costeer.robot.models import any_robot_spec
from costeer.robot.spec import RobotSpec
from costeer.sct.model import SCT, FrameRef, SCTState

__all__ = ["GOAL_POSTURE", "MARGIN_M", "STEP_M", "STOPPED_SHORT", "choose_shortfalls",
           "goal_posture", "seed_line_posture", "shortfall_of", "stopped_short"]

STEP_M = 0.01
"""Spacing of the candidate stops along the line [m]."""
MARGIN_M = 0.02
"""How much further back than the first reachable stop the target goes [m]: at the first
one the arm is stretched, and the line into it flips a joint or lowers the elbow."""
_SCREEN = SolverOptions(restarts=0)
_POSTURES = 12
"""Posture-library configurations at the line's start whose lines are followed."""


STOPPED_SHORT = "stopped_short_m"
"""The keyword :func:`choose_shortfalls` adds to a moved state: how far short it stops [m]."""


GOAL_POSTURE = "goal_posture"
"""The keyword :func:`choose_shortfalls` adds to the pose state before a line it judged:
((joint, position [rad]), ...) of the arm posture the line is followed from. The check and
execution seed that state's goal with it (:func:`goal_posture`): the answer nearest the
previous configuration can be another arm posture, whose forearm the line lowers onto the
table (Panda, a mug carried from a grasp in the shoulder's other branch)."""


def goal_posture(state: SCTState) -> dict[str, float]:
    """The state's :data:`GOAL_POSTURE` as {joint: position [rad]} (empty when absent)."""
    value = state.keywords.get(GOAL_POSTURE, ())
    return {str(n): float(v) for n, v in value} if isinstance(value, tuple) else {}


def stopped_short(state: SCTState) -> float:
    """How far short of its authored target the state stops [m] (0: it does not)."""
    value = state.keywords.get(STOPPED_SHORT, 0.0)
    return float(value) if isinstance(value, int | float) else 0.0


def shortfall_of(state: SCTState) -> float:
    """The state's ``shortfall`` keyword [m] (0 when absent or not a number)."""
    value = state.keywords.get("shortfall", 0.0)
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) else 0.0


_ARMS: dict[tuple[str, Pose], tuple[Any, KinematicModel]] = {}
"""Per robot and mount: the last world's arm model (one scene is planned again and again)."""


def _arm(robot: str, T_world_robot: Pose, world: Any) -> KinematicModel:
    """The arm's kinematics in the world's static scene, kept per process for the last world
    (its seed library is built once; every plan and replan of one scene asks again)."""
    cached = _ARMS.get((robot, T_world_robot))
    if cached is not None and cached[0] is world:
        return cached[1]
    model = KinematicModel.for_robot(robot, T_world_robot=T_world_robot,
                                     obstacles=obstacles_from_world(world))
    _ARMS[(robot, T_world_robot)] = (world, model)
    return model


def _previous_index(sct: SCT, i: int) -> int | None:
    """The index of the last ``reach_full_pose`` of the same grounded CAT before state
    ``i`` (with a world frame as its target)."""
    state = sct.states[i]
    before = [j for j, s in enumerate(sct.states[:i])
              if s.action_index == state.action_index and s.operation == "reach_full_pose"
              and s.target.kind == "frame" and s.target.frame is not None
              and s.target.frame.pose_world is not None]
    return before[-1] if before else None


def _previous_pose(sct: SCT, i: int) -> FrameRef | None:
    """The target of the last ``reach_full_pose`` of the same grounded CAT before state
    ``i``."""
    j = _previous_index(sct, i)
    return None if j is None else sct.states[j].target.frame


def _moved(ref: FrameRef, d_world_m: np.ndarray) -> FrameRef:
    """``ref`` moved by ``d_world_m`` in the world (its offset moves in its anchor's frame)."""
    assert ref.pose_world is not None
    T_world_anchor = ref.pose_world @ ref.offset.inverse()
    pose = Pose(ref.pose_world.rotation, ref.pose_world.translation_m + d_world_m)
    return replace(ref, offset=T_world_anchor.inverse() @ pose, pose_world=pose)


def _depth(model: KinematicModel, state: SCTState, start: Pose, back: np.ndarray,
           target_m: np.ndarray, length_m: float) -> tuple[float, np.ndarray | None]:
    """How far along the line from ``start`` (extended :data:`MARGIN_M` past the target) the
    arm follows it from its best posture at ``start`` [m]: waypoints every :data:`STEP_M`,
    each from the last, no jumps, no arm link in the model's scene (static, and the jointed
    parts where the states before leave them), as the check follows them: (depth, the
    posture at ``start`` it is followed from; None when no posture there is clear)."""
    frame = actuated_frame(state)
    if frame is None:
        return math.inf, None
    tol = planning_tolerances(state.transition)
    c0 = PoseConstraint(frame, start, position_tol_m=tol.position_tol_m,
                        angle_tol_rad=tol.angle_tol_rad, name="target")
    n = int(np.floor((length_m + MARGIN_M) / STEP_M + 1e-9))
    line = [Pose(start.rotation, target_m + (length_m - k * STEP_M) * back)
            for k in range(1, n + 1)]
    best, best_q = 0.0, None
    for q in _postures(model, c0):
        if model.in_collision(q):
            continue
        q_start, reached = q, 0.0
        T_from = start
        for k, T in enumerate(line, start=1):
            c = replace(c0, target=T, position_tol_m=min(c0.position_tol_m, TRACK_M),
                        angle_tol_rad=min(c0.angle_tol_rad, TRACK_RAD))  # as the check
            _, on_way, _ = advance(model, q, T_from, c, (0.0, 0.0))
            if not on_way or model.in_collision(on_way[-1]):
                break
            q, T_from, reached = on_way[-1], T, k * STEP_M
        if best_q is None or reached > best:
            best, best_q = reached, q_start
        if best >= n * STEP_M - 1e-9:
            break
    return best, best_q


def _postures(model: KinematicModel, c: PoseConstraint) -> list[np.ndarray]:
    """Distinct arm postures at ``c`` from the posture library's nearest: those that keep
    the margin from the joint limits a planned goal keeps (:data:`LIMIT_MARGIN_RAD`; the
    pre-place ends in one) first, each group home's nearest first (the Cartesian
    controller's posture task pulls the arm's redundancy towards home on the line)."""
    out: list[np.ndarray] = []
    for seed in ranked_seeds(model, [c], _SCREEN.seed_library_size, _POSTURES):
        ik = solve_ik(model, [c], nominal_q=seed, seed_q=seed, options=_SCREEN)
        q = np.asarray(ik.q)
        if ik.ok and all(np.max(np.abs((q - p) * model.active)) > 0.3 for p in out):
            out.append(q)
    arm = [n for n, a in zip(model.position_names, model.active, strict=True) if a]
    margin = limit_margin(model, arm, LIMIT_MARGIN_RAD)

    def key(q: np.ndarray) -> tuple[bool, float]:
        inside = all(not any(v > 1e-9 for v in m.violations(model, q).values())
                     for m in margin)
        return (not inside, float(np.abs((q - model.nominal_q) * model.active).sum()))

    return sorted(out, key=key)


def _stop(model: KinematicModel, state: SCTState, start: Pose, limit_m: float
          ) -> tuple[np.ndarray | None, np.ndarray | None]:
    """(the world offset of the chosen stop, None: keep the authored target; the posture at
    the line's start it is followed from, None: none follows any of it)."""
    ref = state.target.frame
    assert ref is not None and ref.pose_world is not None
    line = start.translation_m - ref.pose_world.translation_m
    length = float(np.linalg.norm(line))
    if length < 1e-6:
        return None, None
    back = line / length
    reached, q = _depth(model, state, start, back, ref.pose_world.translation_m, length)
    if reached <= 0.0:
        return None, None  # nothing of the line is followed: the check names why
    stop = min(length + MARGIN_M - reached, limit_m, length)
    return (None if stop < STEP_M / 2 else stop * back), q


def choose_shortfalls(sct: SCT, world: Any) -> SCT:
    """``sct`` with each ``reach_position`` that allows a ``shortfall`` stopped where the arm
    reaches (the authored target when it does; see the module docstring)."""
    states = list(sct.states)
    moving = MovingParts(world)
    for i, state in enumerate(sct.states):
        if i > 0:  # the jointed parts as the states before leave them (the door opened)
            moving.apply(sct.states[i - 1].block_effect)
        limit = shortfall_of(state)
        ref = state.target.frame if state.target.kind == "frame" else None
        if (limit <= 0 or state.operation != "reach_position" or ref is None
                or ref.pose_world is None):
            continue
        start = _previous_pose(sct, i)
        inst = world.instance(state.robot)
        if start is None or start.pose_world is None or inst.robot is None:
            continue
        if not isinstance(any_robot_spec(inst.robot), RobotSpec):
            continue  # a humanoid's reach is judged by its own standing check
        model = _arm(inst.robot, inst.pose or Pose.identity(), world)
        parts = [rest(model, name, shapes) for name, shapes in moving.shapes().items()]
        try:
            d, q = _stop(model, state, start.pose_world, limit)
        finally:
            for part in parts:
                detach(model, part)
        j = _previous_index(sct, i)
        if q is not None and j is not None:  # the pre-place ends in the posture followed
            states[j] = _seeded(states[j], model, q)
        if d is not None:
            keywords = {**state.keywords, STOPPED_SHORT: round(float(np.linalg.norm(d)), 4)}
            states[i] = replace(state, target=replace(state.target, frame=_moved(ref, d)),
                                keywords=keywords)
    return replace(sct, states=tuple(states))


def seed_line_posture(sct: SCT, world: Any, index: int) -> SCT | None:
    """``sct`` with the pose state before line state ``index`` (its CAT's last
    ``reach_full_pose``: the pre-grasp, the pre-place) seeded with an arm posture from which
    the arm follows the whole line (:data:`GOAL_POSTURE`, found as :func:`choose_shortfalls`
    finds one: the posture library's at the line's start, each line followed as the check
    follows it, clear of the static scene and the jointed parts as the states before leave
    them); None when the state is no line after a pose state, that state has a posture
    already, or no posture follows the whole line.

    Why: the pose state's goal is the IK answer nearest the previous configuration, and a
    straight line can leave that posture's range part way (the Panda's wrist, joint 7,
    turning past its limit 7 cm into the microwave: a jump of 3.2 rad) where another posture
    at the same pose follows it. :func:`~costeer.motion.feasibility.check_and_repair` asks
    for one when a line fails and checks the plan again with it; execution plans the pose
    state's goal from the same seed."""
    state = sct.states[index]
    ref = state.target.frame if state.target.kind == "frame" else None
    if (state.operation != "reach_position" or state.constraint.kind != "line" or ref is None
            or ref.pose_world is None):
        return None
    j = _previous_index(sct, index)
    start = _previous_pose(sct, index)
    inst = world.instance(state.robot)
    if (j is None or start is None or start.pose_world is None or inst.robot is None
            or GOAL_POSTURE in sct.states[j].keywords
            or not isinstance(any_robot_spec(inst.robot), RobotSpec)):
        return None
    line = start.pose_world.translation_m - ref.pose_world.translation_m
    length = float(np.linalg.norm(line))
    if length < STEP_M:
        return None
    moving = MovingParts(world)
    for s in sct.states[:index]:  # the jointed parts as the states before leave them
        moving.apply(s.block_effect)
    model = _arm(inst.robot, inst.pose or Pose.identity(), world)
    parts = [rest(model, name, shapes) for name, shapes in moving.shapes().items()]
    try:
        reached, q = _depth(model, state, start.pose_world, line / length,
                            ref.pose_world.translation_m, length)
    finally:
        for part in parts:
            detach(model, part)
    if q is None or reached < length - STEP_M:
        return None
    states = list(sct.states)
    states[j] = _seeded(states[j], model, q)
    return replace(sct, states=tuple(states))


def _seeded(state: SCTState, model: KinematicModel, q: np.ndarray) -> SCTState:
    """``state`` with its goal seeded with the arm posture ``q`` (:data:`GOAL_POSTURE`)."""
    arm = tuple((n, round(float(v), 4)) for n, v, a
                in zip(model.position_names, q, model.active, strict=True) if a)
    return replace(state, keywords={**state.keywords, GOAL_POSTURE: arm})
