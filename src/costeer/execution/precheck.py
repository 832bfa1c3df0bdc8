"""Check a Cartesian state at its entry, as the whole-SCT check does, from the measured arm.

States that the Cartesian controller drives (a push along a line, an axis motion, a turn
about a hinge; the point-to-point ones are planned at their entry instead) used to run
until their timeout when their target could not be reached: the set-point went on, the
arm stayed behind, ``not_tracking`` or the timeout ended the state a minute later.
:func:`cartesian_request` builds the question the check asks
(:func:`costeer.motion.cartesian.waypoints` along the set-point's path, the goal by
:func:`costeer.motion.targets.goal_pose`, the same tolerances, allowed contacts
and allowance for grazing the scene, :data:`~costeer.motion.cartesian.CONTACT_ALLOWANCE_M`),
so that the planner (``OnlinePlanner.check_cartesian``) can answer it with the scene as
measured now, and a state that cannot be followed fails at once (reason logged,
recovery starts).

The path is the set-point's, as the executor commands it: from the set-point the state
begins at (the previous state's, continuous; on the active constraint, which the first tick
projects it onto), keeping its rotation where the state holds it, with the arm's measured
pose before it when the arm lags the set-point (it catches up, then follows). A path from
the measured pose with the measured rotation is not the one the controller follows: demo
2's wide seed 24, the arm 1 cm and 1.5 deg behind the set-point at the end of the place's
approach, the mug on that line 2 mm in the microwave's base, on the set-point's line clear.
"""

from __future__ import annotations

from typing import Any

from costeer.execution.active import ActiveState
from costeer.motion.cartesian import CONTACT_ALLOWANCE_M, TRACK_M, TRACK_RAD, waypoints
from costeer.motion.online import CartesianRequest
from costeer.motion.targets import goal_pose, is_planned, may_touch, planning_tolerances
from costeer.robot.interface import RobotState
from costeer.sct.model import SCTState

__all__ = ["cartesian_request", "prechecked"]



def prechecked(state: SCTState) -> bool:
    """Whether execution checks this state's Cartesian path at its entry."""
    return (state.target.kind == "frame" and state.motion_ref is not None
            and not is_planned(state)
            and state.operation in ("reach_position", "local_axis_motion", "rotate_about",
                                    "reach_full_pose"))


def cartesian_request(state: SCTState, active: ActiveState, snap: RobotState, info: Any,
                      held: tuple[str, ...], workspace: Any) -> CartesianRequest | None:
    """The check's question for ``state`` from the robot snapshot at its entry (None: the
    state moves no frame of this robot, or its goal is not defined)."""
    prefix = f"{info.instance}/"
    if not prechecked(state) or not active.command_frame.startswith(prefix):
        return None
    T_target = active.target_pose(snap.frames, active.T_w_entry_set)
    T_start = active.constraint(T_target, active.T_w_entry_set).project(active.T_w_entry_set)
    goal = goal_pose(state, T_start, T_target)
    if goal is None:
        return None
    path = waypoints(state, T_start, goal, T_target)
    d_m, d_rad = active.T_w_entry_measured.distance_to(T_start)
    if d_m > TRACK_M or d_rad > TRACK_RAD:  # the arm lags its set-point: it catches up first
        path = [T_start, *path]
    tol = planning_tolerances(state.transition)
    return CartesianRequest(
        info.instance, active.command_frame[len(prefix):], active.T_link_actuated,
        info.joint_names, snap.q, tuple(path),
        tol.position_tol_m, tol.angle_tol_rad, tol.relax_position_m, tol.relax_angle_rad,
        info.finger_joints, snap.fingers, held, may_touch(state), workspace,
        CONTACT_ALLOWANCE_M)
