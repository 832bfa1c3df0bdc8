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
may be relaxed up to the state's own tolerance (reported).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from costeer.geometry import Box, Pose, rotation_exp
from costeer.motion.constraints import PoseConstraint
from costeer.motion.ik import IkResult, solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.motion_check import (
    MotionVerdict,
    closest,
    closest_riding,
    closest_self,
    miss_text,
    riding_with,
)
from costeer.motion.program import SolverOptions
from costeer.robot.controllers import DEFAULT_LIMITS

if TYPE_CHECKING:
    from costeer.sct.model import SCTState

__all__ = ["CONTACT_ALLOWANCE_M", "SELF_CLEARANCE_M", "TRACK_M", "TRACK_RAD", "advance",
           "check_cartesian", "waypoints"]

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

_STEP_M = 0.01
_STEP_RAD = 0.05
_MAX_JUMP_RAD = 0.35
"""Largest joint change between neighbouring waypoints a controller would follow [rad]."""
TRACK_M = 0.002
TRACK_RAD = 0.03
"""Tolerance of the intermediate waypoints (the controller's tracking, not the target)."""
_NEAR = SolverOptions(restarts=4, local_restarts=4, local_spread_rad=0.05)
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
    n = max(2, math.ceil(max(d_m / _STEP_M, d_rad / _STEP_RAD)) + 1)
    return [T_start.interpolate(T_goal, float(s)) for s in np.linspace(0.0, 1.0, n)[1:-1]] + [
        T_goal]


def _jump(model: KinematicModel, a: np.ndarray, b: np.ndarray) -> tuple[float, str]:
    d = np.abs(np.asarray(b) - np.asarray(a)) * model.active
    i = int(np.argmax(d))
    return float(d[i]), model.position_names[i]


def _unwrapped(model: KinematicModel, q_prev: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``q`` with each joint whose range spans more than a turn (the Jaco's) taken by whole
    turns nearest ``q_prev``: the same posture, not a jump of 2 pi."""
    q = np.array(q, dtype=float)
    turn = 2.0 * math.pi
    wide = model.active & (model.upper - model.lower > turn)
    k = np.round((q_prev - q) / turn) * wide
    moved = q + k * turn
    inside = (moved >= model.lower) & (moved <= model.upper)
    return np.where(inside, moved, q)


def _solve(model: KinematicModel, q: np.ndarray, c: PoseConstraint,
           relax: tuple[float, float]) -> tuple[IkResult, bool]:
    """IK of one waypoint seeded with and staying near ``q``, else relaxed by at most
    ``relax``: (answer with its turns unwrapped, whether it was relaxed)."""
    ik = solve_ik(model, [c], nominal_q=q, seed_q=q, options=_NEAR)
    wide = False
    if not ik.ok and any(r > 0 for r in relax):  # a fraction beyond: relax, at most
        ik_wide = solve_ik(model, [c.relaxed(*relax)], nominal_q=q, seed_q=ik.q,
                           options=_NEAR)       # by the state's own tolerance
        if ik_wide.ok:
            ik, wide = ik_wide, True
    return replace(ik, q=_unwrapped(model, q, np.asarray(ik.q))), wide


def advance(model: KinematicModel, q: np.ndarray, T_from: Pose, c: PoseConstraint,
             relax: tuple[float, float], depth: int = _HALVINGS
             ) -> tuple[IkResult, list[np.ndarray], bool]:
    """Move from ``q`` (the frame at ``T_from``) to the waypoint ``c``: (answer, the
    configurations on the way, relaxed). A miss or a jump is tried again in two half steps
    (``depth`` times), as a controller moves continuously: a joint that moves fast near a
    singularity passes, a change of arm posture stays a jump at any step. On failure the
    answer is the first attempt's (its miss or jump is the reason)."""
    ik, wide = _solve(model, q, c, relax)
    if ik.ok and _jump(model, q, np.asarray(ik.q))[0] <= _MAX_JUMP_RAD:
        return ik, [np.asarray(ik.q)], wide
    if depth <= 0:
        return ik, [], wide
    T_mid = T_from.interpolate(c.target, 0.5)
    c_mid = replace(c, target=T_mid, position_tol_m=TRACK_M, angle_tol_rad=TRACK_RAD)
    _, on_way, _ = advance(model, q, T_from, c_mid, relax, depth - 1)
    if not on_way:
        return ik, [], wide
    end, rest, wide_end = advance(model, on_way[-1], T_mid, c, relax, depth - 1)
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
                    workspace: Box | None = None, relax: tuple[float, float] = (0.0, 0.0)
                    ) -> MotionVerdict:
    """Follow ``path`` (poses of ``c_goal.frame``, the goal last) from ``q_prev``."""
    q = np.array(q_prev, dtype=float)
    qs = [q]
    relaxed = None
    T_from = model.fk(q, c_goal.frame)
    for k, T in enumerate(path):
        last = k == len(path) - 1
        c = c_goal if last else replace(c_goal, target=T, position_tol_m=TRACK_M,
                                         angle_tol_rad=TRACK_RAD)
        ik, on_way, wide = advance(model, q, T_from, c, relax)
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
            touch, pair = closest_riding(model, qs[1:], riding_with(model, c_goal.frame.link),
                                         within_m=0.0)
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
