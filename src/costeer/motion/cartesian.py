"""Check a Cartesian state as the executor drives it: the actuated frame along its path.

States that are not planned in joint space (``reach_position`` along a line, axis motions,
``rotate_about`` for pouring) move the actuated frame's set-point along a straight line (or
an arc about the target's axis), and the robot's Cartesian controller follows it from the
configuration it is in. The check does the same: waypoints every 1 cm / 0.05 rad along the
path, each solved by IK seeded with (and staying near) the previous answer, as a
differential controller would move. A joint that would have to jump (a joint limit or a
branch change on the way), a waypoint out of reach, a target outside the workspace box (the
set-point is clamped into it), a waypoint in collision deeper than
:data:`CONTACT_ALLOWANCE_M`, or the arm's own links closer than the controller keeps them
(:data:`SELF_CLEARANCE_M`) fails the state; the final waypoint is the state's target, which
may be relaxed up to the state's own tolerance (reported). A redundant arm's posture at a
waypoint is chosen clear of the scene where it can be (:data:`ARM_CLEARANCE_M`): the
controller follows the check's postures (:mod:`costeer.motion.path_posture`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from costeer.geometry import Box, Pose, rotation_exp
from costeer.motion.constraints import MinimumDistanceConstraint, PoseConstraint
from costeer.motion.ik import IkResult, solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.motion_check import (
    MotionVerdict,
    closest,
    closest_riding,
    closest_self,
    hand_bodies,
    miss_text,
    riding_with,
)
from costeer.motion.program import SolverOptions
from costeer.robot.controllers import DEFAULT_LIMITS

if TYPE_CHECKING:
    from costeer.sct.model import SCTState

__all__ = ["ARM_CLEARANCE_M", "CONTACT_ALLOWANCE_M", "HELD_GRAZE_M", "NEAR_IK",
           "SELF_CLEARANCE_M", "STEP_M", "TRACK_M", "TRACK_RAD", "advance", "arm_clearance",
           "check_cartesian", "place_contact", "unwrap_turns", "waypoints"]

CONTACT_ALLOWANCE_M = 0.01
"""How deep the check's arm posture along a Cartesian path may graze the scene before the
state fails [m]: the one rule of ``plan --check`` (:func:`costeer.motion.feasibility
.check_sct`) and of execution's check at the state's entry (:mod:`costeer.execution
.precheck`). The check solves one posture per waypoint; the controller moves the same hand
path with its own redundancy resolution, so a graze of a few millimetres by an elbow link
is not a prediction (demo 2 with ``--perceive``: link 5 0.3 cm into the table in the check,
no contact in the run), while a collision of centimetres is (the microwave turned -20 deg:
1.8 cm, then ``not_tracking``). Contact that does happen is the force and tracking
monitors'. The arm's links only: the hand, its fingers and what it holds are where the path
puts them whatever the redundancy, and may not touch what the state may not touch (the
drawer unit moved (+3 cm, -3 cm, +0.05 rad): the hand into the open drawer's side within
1 cm in the check, ``force_limit`` at 62 N in the run). Planned (point-to-point) motions
allow none: their path is the one the arm follows."""

SELF_CLEARANCE_M = DEFAULT_LIMITS.self_clearance_m
"""How close the Cartesian controller lets two of the arm's own links come [m]
(:class:`~costeer.robot.controllers.ControllerLimits`): it stops the arm there, so a path
whose postures bring two links closer than this (and closer than they start) is blocked in
execution (the Jaco backing off from the button with joint 3 near its limit: links 2 and 4
3.8 mm apart in the check, ``not_tracking`` 5 cm short in the run). For arms of at most 6
joints, whose posture along a full-pose path is the check's; no graze allowance."""

ARM_CLEARANCE_M = 0.01
"""How far the check keeps the arm's links (all but the hand, its fingers and what they
hold) from the scene along a Cartesian path [m], where the arm's redundancy allows it: a
waypoint whose IK answer brings a link closer is solved again with a minimum-distance
constraint on the arm's links, seeded with that answer and staying near the previous
waypoint's configuration (the controller follows the check's postures,
:mod:`costeer.motion.path_posture`). The hand's pose is the path's whatever the posture;
while something is held the target is part of the scene the arm's links are kept from
(:func:`place_contact`: the cupboard's open door, which link 5 pushed 0.08 rad in the run
when the check's posture had it 2.4 cm into the door)."""

HELD_GRAZE_M = 0.001
"""How deep execution's check at a state's entry lets a held object graze what the state
may not touch along a Cartesian path [m] (``plan --check`` lets it graze nothing): the
check plans with the grip the grasp target gives, execution moves the hand so that the
object follows the checked path (:mod:`costeer.execution.grip`), and what it still cannot
resolve (the object turning in the fingers during a state, the arm lagging its set-point)
is about a tenth of a millimetre on demo 2's place. A place line the check accepted with
the mug's handle 0.07 mm from the microwave's base (wide seed 24) then failed at its entry,
the handle 0.04 mm in it on the measured line: a difference the measurements do not
resolve, not a collision the check missed."""

STEP_M = 0.01
"""Waypoint spacing along a line [m] (and :data:`_STEP_RAD` in angle)."""
_STEP_RAD = 0.05
_MAX_JUMP_RAD = 0.35
"""Largest joint change between neighbouring waypoints a controller would follow [rad]."""
TRACK_M = 0.002
TRACK_RAD = 0.03
"""Tolerance of the intermediate waypoints (the controller's tracking, not the target)."""
NEAR_IK = SolverOptions(restarts=4, local_restarts=4, local_spread_rad=0.05)
"""IK options for a configuration near a known one (the next waypoint, a moved end)."""
_CLEAR = SolverOptions(restarts=4, local_restarts=4, local_spread_rad=0.2)
_HALVINGS = 2
"""How often a waypoint that is missed or jumps to is tried again in two half steps."""


def waypoints(state: SCTState, T_start: Pose, T_goal: Pose, T_target: Pose) -> list[Pose]:
    """Poses of the actuated frame along the state's Cartesian path, ``T_goal`` last."""
    op, tr = state.operation, state.transition
    if op == "rotate_about" and tr.threshold is not None:
        axis = T_target.axis(tr.axis or state.mapping.axis or "z")
        n = max(2, math.ceil(abs(tr.threshold) / _STEP_RAD) + 1)
        p_t = T_target.translation_m
        out = []
        for s in np.linspace(0.0, 1.0, n)[1:]:
            R = rotation_exp(s * tr.threshold * axis)
            out.append(Pose(R @ T_start.rotation,
                            p_t + R @ (T_start.translation_m - p_t)))
        return [*out[:-1], T_goal]
    d_m, d_rad = T_start.distance_to(T_goal)
    n = max(2, math.ceil(max(d_m / STEP_M, d_rad / _STEP_RAD)) + 1)
    return [T_start.interpolate(T_goal, float(s)) for s in np.linspace(0.0, 1.0, n)[1:-1]] + [
        T_goal]


def _jump(model: KinematicModel, a: np.ndarray, b: np.ndarray) -> tuple[float, str]:
    d = np.abs(np.asarray(b) - np.asarray(a)) * model.active
    i = int(np.argmax(d))
    return float(d[i]), model.position_names[i]


def unwrap_turns(model: KinematicModel, q_prev: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``q`` with each joint whose range spans more than a turn (the Jaco's) taken by whole
    turns nearest ``q_prev``: the same posture, not a jump of 2 pi."""
    q = np.array(q, dtype=float)
    turn = 2.0 * math.pi
    wide = model.active & (model.upper - model.lower > turn)
    k = np.round((q_prev - q) / turn) * wide
    moved = q + k * turn
    inside = (moved >= model.lower) & (moved <= model.upper)
    return np.where(inside, moved, q)


def arm_clearance(model: KinematicModel, q: np.ndarray, hand: frozenset[str],
                  within_m: float = ARM_CLEARANCE_M) -> float:
    """The smallest distance [m] within ``within_m`` (``inf`` beyond) between the scene and
    the robot's links other than the ``hand`` bodies (and not a held object) at ``q``."""
    best = math.inf
    for d, a, b in model.distances(model.clip(q), within_m):
        robot = [n for n in (a, b) if not n.startswith("world:")]
        if len(robot) == 1 and ":held/" not in robot[0] and \
                robot[0].split(":", 1)[0] not in hand:
            best = min(best, d)
    return best


def place_contact(model: KinematicModel, link: str, held: Sequence[str]) -> frozenset[str]:
    """The robot bodies that may touch a Cartesian state's target while its postures are
    chosen (``allow_contact``'s ``bodies``): while ``held`` is not empty (a place, an
    insertion, a pour), the hand the path moves (``link`` and what rides with it, the held
    objects on it) makes the contact the state is meant to make, and the arm's other links
    are kept from the target too (the cupboard's open door); empty (every robot part may)
    otherwise. The verdict lets every part touch it (docs/motion.md: with this rule in
    the verdict the Panda's demo 2 wide seeds 12 and 13 were rejected, link 5 in the table
    where no posture clears it)."""
    return hand_bodies(model, link) if held else frozenset()


def _clear_posture(model: KinematicModel, q: np.ndarray, ik: IkResult, c: PoseConstraint,
                   hand: frozenset[str]) -> IkResult:
    """``ik`` (an answer near ``q``), or the same waypoint solved with the arm's links at
    least :data:`ARM_CLEARANCE_M` from the scene when ``ik`` brings one closer and the
    redundancy allows it: seeded with ``ik``, staying near ``q``, within a step the
    controller follows. A clear posture further than a step is approached: the answer
    nearest the part of the way a step allows, when it is clearer than ``ik`` (the next
    waypoints go on from there)."""
    near = arm_clearance(model, np.asarray(ik.q), hand)
    if near >= ARM_CLEARANCE_M:
        return ik
    with model.ignore_bodies(hand):
        for min_m in (ARM_CLEARANCE_M, 0.0):
            clear = solve_ik(model, [c, MinimumDistanceConstraint(min_m=min_m)],
                             nominal_q=q, seed_q=ik.q, options=_CLEAR)
            if clear.ok:
                break
    if not clear.ok:
        return ik
    q_clear = unwrap_turns(model, q, np.asarray(clear.q))
    jump = _jump(model, q, q_clear)[0]
    if jump > _MAX_JUMP_RAD:  # too far for one step: the part of the way a step allows,
        q_part = q + (q_clear - q) * (0.8 * _MAX_JUMP_RAD / jump)  # back on the path
        clear = solve_ik(model, [c], nominal_q=q_part, seed_q=q_part, options=NEAR_IK)
        q_clear = unwrap_turns(model, q, np.asarray(clear.q))
        if not clear.ok or _jump(model, q, q_clear)[0] > _MAX_JUMP_RAD:
            return ik
    if arm_clearance(model, q_clear, hand) <= near:
        return ik
    return replace(clear, q=q_clear)


def _solve(model: KinematicModel, q: np.ndarray, c: PoseConstraint,
           relax: tuple[float, float], hand: frozenset[str] | None = None
           ) -> tuple[IkResult, bool]:
    """IK of one waypoint seeded with and staying near ``q``, else relaxed by at most
    ``relax``: (answer with its turns unwrapped, whether it was relaxed). ``hand``: the
    bodies the path fixes; the arm's other links are kept clear of the scene where they
    can be (:data:`ARM_CLEARANCE_M`); None: no collision geometry is consulted."""
    ik = solve_ik(model, [c], nominal_q=q, seed_q=q, options=NEAR_IK)
    wide = False
    used = c
    if not ik.ok and any(r > 0 for r in relax):  # a fraction beyond: relax, at most
        wider = c.relaxed(*relax)
        ik_wide = solve_ik(model, [wider], nominal_q=q, seed_q=ik.q,
                           options=NEAR_IK)       # by the state's own tolerance
        if ik_wide.ok:
            ik, wide, used = ik_wide, True, wider
    ik = replace(ik, q=unwrap_turns(model, q, np.asarray(ik.q)))
    if ik.ok and hand is not None:
        ik = _clear_posture(model, q, ik, used, hand)
    return ik, wide


def advance(model: KinematicModel, q: np.ndarray, T_from: Pose, c: PoseConstraint,
             relax: tuple[float, float], depth: int = _HALVINGS,
             hand: frozenset[str] | None = None
             ) -> tuple[IkResult, list[np.ndarray], bool]:
    """Move from ``q`` (the frame at ``T_from``) to the waypoint ``c``: (answer, the
    configurations on the way, relaxed). A miss or a jump is tried again in two half steps
    (``depth`` times), as a controller moves continuously: a joint that moves fast near a
    singularity passes, a change of arm posture stays a jump at any step. On failure the
    answer is the first attempt's (its miss or jump is the reason). ``hand``: see
    :func:`_solve`."""
    ik, wide = _solve(model, q, c, relax, hand)
    if ik.ok and _jump(model, q, np.asarray(ik.q))[0] <= _MAX_JUMP_RAD:
        return ik, [np.asarray(ik.q)], wide
    if depth <= 0:
        return ik, [], wide
    T_mid = T_from.interpolate(c.target, 0.5)
    c_mid = replace(c, target=T_mid, position_tol_m=TRACK_M, angle_tol_rad=TRACK_RAD)
    _, on_way, _ = advance(model, q, T_from, c_mid, relax, depth - 1, hand)
    if not on_way:
        return ik, [], wide
    end, rest, wide_end = advance(model, on_way[-1], T_mid, c, relax, depth - 1, hand)
    if not rest:
        return ik, [], wide
    return end, on_way + rest, wide_end


def _self_blocked(model: KinematicModel, qs: Sequence[np.ndarray]) -> tuple[float, str]:
    """(distance [m], pair) of the arm's own links where the controller would stop a path
    through ``qs`` (``inf`` when it would not): they come closer than
    :data:`SELF_CLEARANCE_M` and closer than they start. Only for an arm without redundancy
    (at most 6 joints): its posture along a full-pose path is the check's; a redundant arm's
    controller moves the links apart its own way (the Panda backing off from the cupboard's
    swung door: link 5 2 mm from the hand in the check, the run passes)."""
    if int(np.count_nonzero(model.active)) > 6:
        return math.inf, ""
    reach = SELF_CLEARANCE_M + 0.01
    start, _ = closest_self(model, qs[:1], reach)
    near, pair = closest_self(model, qs[1:], reach)
    return (near, pair) if near < start - 1e-3 else (math.inf, "")


def check_cartesian(model: KinematicModel, q_prev: np.ndarray, c_goal: PoseConstraint,
                    path: Sequence[Pose], *, collisions: bool, min_distance_m: float = 0.0,
                    workspace: Box | None = None, relax: tuple[float, float] = (0.0, 0.0),
                    may_touch: Sequence[str] = (), held: Sequence[str] = (),
                    held_graze_m: float = 0.0) -> MotionVerdict:
    """Follow ``path`` (poses of ``c_goal.frame``, the goal last) from ``q_prev``.

    ``held_graze_m``: how deep the held objects may graze what the state may not touch
    (``plan --check``: 0; execution: :data:`HELD_GRAZE_M`).
    ``may_touch``: the instances the state may touch (:func:`costeer.motion.targets
    .may_touch`), ``held``: the objects on the hand. The postures are chosen clear of
    the scene with the target visible to the arm's links whenever something is held
    (:func:`place_contact`: a place's contact is the hand's and the held object's); the
    verdict lets every robot part touch the target, as before."""
    choose = collisions and bool(held)
    with model.allow_contact(may_touch, bodies=place_contact(model, c_goal.frame.link, held)):
        follow = _follow(model, q_prev, c_goal, path, choose, relax)
        if choose and not isinstance(follow, MotionVerdict) and min(
                (arm_clearance(model, q, hand_bodies(model, c_goal.frame.link))
                 for q in follow[0][1:]), default=math.inf) < -CONTACT_ALLOWANCE_M:
            follow = _follow(model, q_prev, c_goal, path, False, relax)  # no clear posture:
    if isinstance(follow, MotionVerdict):  # the nearest ones (demo 2's place, seed 13: link
        return follow                      # 5 in the table either way; chosen, it stuck)
    with model.allow_contact(may_touch):
        return _judge(model, follow, c_goal, collisions, min_distance_m, workspace,
                      held_graze_m)


def _follow(model: KinematicModel, q_prev: np.ndarray, c_goal: PoseConstraint,
            path: Sequence[Pose], choose: bool, relax: tuple[float, float]
            ) -> MotionVerdict | tuple[list[np.ndarray], tuple[float, float] | None]:
    """The configurations along ``path`` and the goal's relaxation, or why it fails.
    ``choose``: the postures are chosen clear of the scene (while something is held: on
    demo 2's grasp approach into the microwave, wide seed 13, the chosen postures ended in
    ``force_limit`` at 80 N where main's run succeeds; not understood yet)."""
    q = np.array(q_prev, dtype=float)
    qs = [q]
    relaxed = None
    T_from = model.fk(q, c_goal.frame)
    redundant = int(np.count_nonzero(model.active)) > 6  # a posture to choose at a pose
    hand = hand_bodies(model, c_goal.frame.link) if choose and redundant else None
    for k, T in enumerate(path):
        last = k == len(path) - 1
        c = c_goal if last else replace(c_goal, target=T, position_tol_m=TRACK_M,
                                         angle_tol_rad=TRACK_RAD)
        ik, on_way, wide = advance(model, q, T_from, c, relax, hand=hand)
        if on_way and wide and last:
            v = c.violations(model, np.array(ik.q))
            relaxed = (v.get("position_m", 0.0), v.get("angle_rad", 0.0))
        if not ik.ok:
            where = "the target" if last else f"waypoint {k + 1} of {len(path)}"
            text = miss_text(model, c, ik).replace("the target", where, 1)
            if any(r > 0 for r in relax):  # the rule was applied: say that it did not do
                text += (f" (relaxed by up to {relax[0] * 100:.1f} cm and "
                         f"{math.degrees(relax[1]):.1f} deg, the state's own tolerance, "
                         "it is still out of reach)")
            return MotionVerdict(False, f"on the straight path: {text}",
                                 max(ik.violations["target"].values()), None, None, "-",
                                 np.array(ik.q))
        if not on_way:
            jump, joint = _jump(model, q, np.array(ik.q))
            return MotionVerdict(False, f"on the straight path: {joint} would jump "
                                 f"{jump:.2f} rad at waypoint {k + 1} of {len(path)} (a joint "
                                 "limit or a change of arm posture on the way)", 0.0, None,
                                 None, "-", q)
        q = on_way[-1]
        qs.extend(on_way)
        T_from = T
    return qs, relaxed


def _judge(model: KinematicModel, follow: tuple[list[np.ndarray], tuple[float, float] | None],
           c_goal: PoseConstraint, collisions: bool, min_distance_m: float,
           workspace: Box | None, held_graze_m: float = 0.0) -> MotionVerdict:
    """The verdict on the configurations :func:`_follow` found."""
    qs, relaxed = follow
    q = qs[-1]
    if workspace is not None:  # the set-point is clamped into the box: the goal must be in it
        outside = workspace.distance(model.fk(q, c_goal.frame.link))
        if outside > 1e-6:
            return MotionVerdict(False, f"the target puts {c_goal.frame.link} "
                                 f"{outside * 100:.1f} cm outside the workspace box", 0.0,
                                 None, None, "-", q)
    distance = math.inf
    if collisions:
        distance, pair = closest(model, qs[1:])
        if distance < min_distance_m:
            return MotionVerdict(False, f"collision on the straight path: {pair} "
                                 f"({distance * 100:.1f} cm)", 0.0, None, distance, "-", q)
        if distance < 0.0:  # the allowance is the arm's: the hand's path is the path itself
            riding = riding_with(model, c_goal.frame.link)
            touch, pair = closest_riding(model, qs[1:], riding, within_m=0.0, held=False)
            if touch >= 0.0:  # the hand clear: what it holds, within what is not resolved
                touch, pair = closest_riding(model, qs[1:], riding, within_m=0.0)
                touch = 0.0 if touch >= -held_graze_m else touch
            if touch < 0.0:
                return MotionVerdict(False, f"collision on the straight path: {pair} "
                                     f"({touch * 100:.1f} cm; the hand's own path)", 0.0,
                                     None, touch, "-", q)
        near, pair = _self_blocked(model, qs)
        if near < SELF_CLEARANCE_M:
            return MotionVerdict(False, f"on the straight path the arm's links {pair} come "
                                 f"{near * 100:.1f} cm apart; the controller keeps them "
                                 f"{SELF_CLEARANCE_M * 100:.0f} cm apart and stops there",
                                 0.0, None, near, "-", q)
    residual = max(c_goal.violations(model, q).values())
    return MotionVerdict(True, "ok", residual, None,
                         None if math.isinf(distance) else distance, "cartesian", q,
                         relaxed=relaxed, path_q=np.array(qs))
