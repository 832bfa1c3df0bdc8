"""One SCT state's tick: read, choose a command, map, constrain, command, monitor, check.

:class:`Tick` is created when the executor enters a state and called once per tick until the
state is left (a transition fired) or failed (a fault). It keeps the set-point of the
actuated frame; the robot is always commanded with the set-point of the link it is fixed to.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from costeer.errors import CosteerError
from costeer.execution.active import ActiveState
from costeer.execution.command import Command
from costeer.execution.follow import PathFollower
from costeer.execution.grip import corrects
from costeer.execution.mappings import PathStartStop
from costeer.execution.monitors import Fault
from costeer.execution.observation import Observation
from costeer.execution.precheck import cartesian_request
from costeer.execution.transitions import (
    FINGER_TOLERANCE,
    PressWatch,
    TransitionInputs,
    check_transition,
)
from costeer.geometry import Pose
from costeer.motion.online import MotionPlan, MotionRequest
from costeer.motion.path_posture import PostureGuide
from costeer.motion.shortfall import goal_posture
from costeer.motion.targets import planning_tolerances
from costeer.robot.interface import RobotState
from costeer.sct.model import SCTState

if TYPE_CHECKING:
    from costeer.execution.executor import Executor

__all__ = ["Tick", "TickOutcome"]

VIOLATION_M = 0.005
"""A measured actuated frame this far outside the active constraint counts as a violation."""
ACTIVE_M = 1e-4
"""A projection that moves the set-point more than this makes the constraint "active" [m]."""
STOP_AT_THRESHOLD = ("displacement", "angle_reached")
"""Transitions on a measured 1-D threshold: the motion stops where the transition fired
(the set-point goes to the measured pose), as the force transitions' do and as ``plan
--check`` predicts it: a door swung to ``threshold`` is left at ``threshold``, not where the
set-point leading the arm was (1.255 rad for the cupboard's 1.2)."""
FOLLOW_SETTLE_S = 1.0
"""After a planned path ends, the transition has this long [s] before the state goes on
with a straight Cartesian motion to the target (the target moved, or tracking fell short)."""


@dataclass(frozen=True)
class TickOutcome:
    """How a state ended: a transition ``cause`` or a ``fault``."""

    cause: str | None = None
    fault: Fault | None = None
    duration_s: float = 0.0


class Tick:
    """The per-tick work of one running state (see the module docstring)."""

    def __init__(self, ex: Executor, state: SCTState, T_w_link_set: Pose, press: bool = False):
        """``press``: the state is a press, which ends with the button home
        (:mod:`costeer.execution.transitions`)."""
        self.ex = ex
        self.state = state
        self.press = PressWatch() if press and state.transition.force is not None else None
        robot = ex.robot
        held = ex.grasps.held_objects(ex.world_state.facts, state.robot)
        needed = ActiveState.frames_needed(state, ex.hand_frame)
        self.frames = tuple(dict.fromkeys((*needed, ex.wrist_frame, *held)))
        self.held = held
        snap = robot.state(self.frames)
        ex.grips.update(held, ex.sct.states, state.index)
        grip = (ex.grips.correction(held, snap.frames[ex.hand_frame], snap.frames)
                if corrects(state, held) else None)
        self.active = ActiveState.enter(state, ex.hand_frame, snap.frames, T_w_link_set,
                                        self._force_w(snap), snap.time_s, ex.config.shaping,
                                        ex.config.path, ex.config.limits.workspace, grip)
        self.T_w_set = self.active.T_w_entry_set
        self.T_w_link_set = self.active.link_for(self.T_w_set)
        self.follow: PathFollower | None = None
        self.q_set: np.ndarray = snap.q
        self.posture: PostureGuide | None = None
        """The configurations the state's Cartesian path was checked with at its entry: the
        controller's posture targets along it (None: see :meth:`_posture`)."""
        self._q_still = snap.q.copy() if state.target.kind != "frame" else None
        """The arm at the entry of a state that moves no frame (the fingers close): the
        check leaves it there, and so does the controller's posture task."""
        self._entry_fault: Fault | None = None
        if ex.motion is not None:
            self.follow = self._plan_motion(snap)
            if self.follow is None and self._entry_fault is None:
                self._check_cartesian(snap)
        if self.active.finger_target is not None:
            robot.command_fingers(self.active.finger_target)
        self._fingers_rest = snap.fingers
        """Where the fingers last came to rest (the stall rule, see :meth:`_inputs`)."""
        self._finger_still_s = 0.0
        self._stale = False
        self._constrained = False
        self._clamped = False
        self._lagging_since: float | None = None
        self._lagging_at = np.zeros(3)
        self.ticks = 0
        ex.arbiter.state_entered(self._observe(snap)[0])

    @property
    def T_w_hand_set(self) -> Pose:
        return self.T_w_link_set

    def _force_w(self, snap: RobotState) -> np.ndarray:
        """The wrist force in world axes, low-pass filtered (see :meth:`Executor.filter_force`)."""
        R = snap.frames[self.ex.wrist_frame].rotation if snap.wrench.frame != "world" else None
        f = snap.wrench.force_n
        return self.ex.filter_force(f if R is None else R @ f, snap.time_s)

    def _observe(self, snap: RobotState) -> tuple[Observation, Pose, np.ndarray]:
        a = self.active
        measured = a.actuated(snap.frames[a.command_frame])
        target = a.target_pose(snap.frames, self.T_w_set)
        force_w = self._force_w(snap)
        force_n = None
        cond = self.state.transition.force
        if cond is not None:
            force_n = float((force_w - a.force_tare_w) @ target.axis(cond.axis))
        obs = self.ex.observation(
            time_s=snap.time_s, tick=self.ex.tick, state=self.state,
            state_time_s=snap.time_s - a.entered_s, mapping=a.mapping,
            T_w_actuated=self.T_w_set, T_w_measured=measured, T_w_target=target,
            T_w_entry=a.T_w_entry_set, force_n=force_n, T_w_entry_measured=a.T_w_entry_measured)
        return obs, measured, force_w

    def _log(self, event: str, t_s: float, **fields: object) -> None:
        self.ex.log.write(event, t_s, self.ex.tick, state=self.state.index, **fields)

    def once(self) -> TickOutcome | None:
        """One tick; an outcome when the state is left or failed, else None."""
        t0 = time.perf_counter()
        ex, a, robot = self.ex, self.active, self.ex.robot
        ex.tick += 1
        self.ticks += 1
        if self._entry_fault is not None:
            return TickOutcome(fault=self._entry_fault)
        snap = robot.state(self.frames)
        now = snap.time_s
        obs, measured, force_w = self._observe(snap)

        choice = ex.arbiter.choose(obs)
        if choice.switched_from is not None:
            self._log("source_switched", now, source=choice.source.name,
                      previous=choice.switched_from, reason=choice.reason)
        command = choice.command
        if choice.source.is_person and not ex.command_is_fresh(command, now):
            if not self._stale:
                self._stale = True
                self._log("stale_command", now, source=choice.source.name,
                          age_s=None if command is None else now - command.time_s)
            command = None
        else:
            if self._stale:
                self._stale = False
                self._log("command_fresh", now, source=choice.source.name)
            if command is None:
                command = Command.zero(now)
        if command is not None and not command.pressed("stop"):
            if self.follow is not None:
                self._follow(command, obs, snap, now)
            else:
                self._move(command, obs, snap, now)
        if self.follow is not None:
            robot.command_joints(self.q_set)
        else:
            robot.command_pose(a.command_frame, self.T_w_link_set, posture=self._posture())

        fault = self._monitor(snap, obs, measured, force_w, now)
        cause = None
        if fault is None:
            cause = check_transition(self.state.transition, self._inputs(snap, obs, measured),
                                     press=self.press is not None)
            if cause is None and obs.state_time_s > self.state.transition.timeout_s:
                fault = Fault("timeout", f"{self.state.operation} not done after "
                              f"{self.state.transition.timeout_s:g} s "
                              f"({self.state.grounded_action}, block {self.state.block})",
                              self.state.index, now, recoverable=True)
        ex.tick_s.append(time.perf_counter() - t0)
        if fault is not None:
            return TickOutcome(fault=fault)
        if cause is not None:
            if self.state.transition.force is not None or cause in STOP_AT_THRESHOLD:
                # Contact reached: stop pushing. In contact the set-point leads the measured
                # pose (up to max_lead_m); handing it on would press on, and a latch that
                # gives way then spikes the force. Continue from where the link really is;
                # hold first, so that a controller which eases its own set-point towards a
                # new target does not keep pressing while it eases back (a person's key
                # push, 5 cm ahead, took 0.5 s to retract and hit the 60 N stop).
                # A 1-D motion's threshold stops there too (STOP_AT_THRESHOLD): the
                # set-point that leads the arm would carry a swung door 3 degrees past the
                # angle the check predicts.
                self.T_w_link_set = snap.frames[a.command_frame]
                robot.hold()
                robot.command_pose(a.command_frame, self.T_w_link_set, posture=self._posture())
            return TickOutcome(cause=cause, duration_s=obs.state_time_s)
        robot.step(ex.dt_s)
        return None

    # -- planned motions ---------------------------------------------------------------------
    def _plan_motion(self, snap: RobotState) -> PathFollower | None:
        """A planned joint path into a point-to-point state, or None (Cartesian instead)."""
        ex, a, state = self.ex, self.active, self.state
        if not (isinstance(a.mapping, PathStartStop) and state.target.kind == "frame"
                and state.constraint.kind == "none"):
            return None
        robot_prefix = f"{ex.robot.info.instance}/"
        if not a.command_frame.startswith(robot_prefix):
            return None
        assert ex.motion is not None
        tol = planning_tolerances(state.transition)  # the same rule as the check's
        goal = a.link_for(a.target_pose(snap.frames, self.T_w_set))
        info = ex.robot.info
        request = MotionRequest(
            info.instance, a.command_frame[len(robot_prefix):], info.joint_names, snap.q, goal,
            position_tol_m=tol.position_tol_m, angle_tol_rad=tol.angle_tol_rad,
            relax_position_m=tol.relax_position_m, relax_angle_rad=tol.relax_angle_rad,
            finger_names=info.finger_joints,
            fingers=snap.fingers, held=tuple(self.held), workspace=ex.config.limits.workspace,
            max_speed_m_s=a.mapping.shaping.max_speed_m_s,
            max_rate_rad_s=a.mapping.shaping.max_rate_rad_s,
            seed=state.index, state_index=state.index,
            goal_posture=tuple(goal_posture(state).items()))
        try:
            plan = ex.motion.plan(request)
        except CosteerError as exc:  # no model of this arm: go on with the Cartesian controller
            plan = MotionPlan(False, f"{type(exc).__name__}: {exc}", unsupported=True)
        ex.plan_s.append(plan.plan_time_s)
        path = plan.path
        if path is None:
            # The check plans this motion the same way; a motion that cannot be planned from
            # where the arm is fails the state now (recovery starts), not at its timeout.
            self._log("motion_not_planned", snap.time_s, reason=plan.reason,
                      plan_ms=round(plan.plan_time_s * 1e3, 1), blocked=plan.blocked)
            if plan.unsupported:
                return None
            kind = "target_blocked" if plan.blocked else "motion_not_planned"
            self._entry_fault = Fault(
                kind, f"{state.operation} cannot start: {plan.reason} "
                f"({state.grounded_action}, block {state.block})",
                state.index, snap.time_s, recoverable=True)
            return None
        self._log("motion_planned", snap.time_s, method=path.method,
                  plan_ms=round(plan.plan_time_s * 1e3, 1), duration_s=round(path.duration_s, 3),
                  samples=len(path.time_s), min_distance_m=path.min_distance_m,
                  clearance_m=path.clearance_m, relaxed=plan.relaxed)
        return PathFollower(path, a.mapping.ramp_s)

    def _check_cartesian(self, snap: RobotState) -> None:
        """Check a Cartesian state's path from the measured arm, as the whole-SCT check does;
        one that cannot be followed fails now (recovery starts), not at its timeout."""
        ex, state = self.ex, self.state
        check = getattr(ex.motion, "check_cartesian", None)
        request = cartesian_request(state, self.active, snap, ex.robot.info, tuple(self.held),
                                    ex.config.limits.workspace)
        if check is None or request is None:
            return
        plan = check(request)
        ex.plan_s.append(plan.plan_time_s)
        if plan.ok:
            if plan.path is not None and plan.path.joint_names == ex.robot.info.joint_names:
                self.posture = PostureGuide(plan.path)  # the arm moves through these postures
            self._log("path_checked", snap.time_s, plan_ms=round(plan.plan_time_s * 1e3, 1),
                      relaxed=plan.relaxed,
                      postures=0 if self.posture is None else len(self.posture.path.time_s))
            return
        self._log("motion_not_planned", snap.time_s, reason=plan.reason,
                  plan_ms=round(plan.plan_time_s * 1e3, 1), blocked=False)
        if not plan.unsupported:
            self._entry_fault = Fault(
                "motion_not_planned", f"{state.operation} cannot be followed: {plan.reason} "
                f"({state.grounded_action}, block {state.block})", state.index, snap.time_s,
                recoverable=True)

    def _posture(self) -> np.ndarray | None:
        """The controller's posture target: the checked posture at the link's set-point;
        in a state that moves no frame, the arm as it entered (the check keeps it there:
        towards home, the elbow drifted 0.3 rad while the fingers closed on demo 2's mug,
        and the lift then started where no checked motion did); else None (home)."""
        if self.posture is not None:
            return self.posture.at(self.T_w_link_set)
        return self._q_still

    def _follow(self, command: Command, obs: Observation, snap: RobotState, now: float) -> None:
        """Advance along the planned path at the rate the command asks for."""
        a, f = self.active, self.follow
        assert f is not None and isinstance(a.mapping, PathStartStop)
        rate = a.mapping.ramped_rate(command, obs.context())
        measured = snap.frames[a.command_frame]
        lag = float(np.linalg.norm(self.T_w_link_set.translation_m - measured.translation_m))
        if lag > self.ex.config.limits.max_lead_m:
            rate = 0.0  # the arm lags (contact, a limit): do not wind the set-point up
        rate *= self._path_pace(snap)
        q, T = f.advance(rate, self.ex.dt_s)
        self.q_set, self.T_w_link_set, self.T_w_set = q, T, a.actuated(T)
        if not f.at_end:
            f.done_s = None
            return
        if f.done_s is None:
            f.done_s = now
        elif now - f.done_s > FOLLOW_SETTLE_S:  # not there yet: finish in a straight line
            self._log("motion_finished_cartesian", now, reason="transition not met "
                      f"{FOLLOW_SETTLE_S:g} s after the planned path ended")
            a.mapping.straight()
            self.follow = None

    def _path_pace(self, snap: RobotState) -> float:
        """The fraction of the asked rate the path may progress at: 1 while every arm joint
        is within ``path_lead_rad`` of the set-point, falling to 0 at twice that (see
        :attr:`~costeer.execution.monitors.SafetyLimits.path_lead_rad`)."""
        f, limit = self.follow, self.ex.config.limits.path_lead_rad
        assert f is not None
        names = f.path.joint_names
        pairs = [(names.index(n), i) for i, n in enumerate(snap.joint_names) if n in names]
        if not pairs or limit <= 0 or len(self.q_set) != len(names):
            return 1.0  # no path set-point yet (the entry tick)
        path_i, arm_i = (list(v) for v in zip(*pairs, strict=True))
        gap = float(np.max(np.abs(np.asarray(self.q_set)[path_i] - np.asarray(snap.q)[arm_i])))
        return float(np.clip(2.0 - gap / limit, 0.0, 1.0))

    def _move(self, command: Command, obs: Observation, snap: RobotState, now: float) -> None:
        a, limits = self.active, self.ex.config.limits
        proposed = a.mapping.propose(command, obs.context())
        if proposed is obs.T_w_actuated and not self._constrained:
            return
        constraint = a.constraint(obs.T_w_target, proposed)
        gap = constraint.distance(proposed)
        projected = constraint.project(proposed) if gap > 0 else proposed
        if gap > 0 and constraint.unit == "m":
            # entering a constraint from outside (a state left within its tolerance): glide
            # onto it at the mapping's top speed instead of jumping
            step = projected.translation_m - obs.T_w_actuated.translation_m
            max_step = a.mapping.shaping.max_speed_m_s * self.ex.dt_s
            n = float(np.linalg.norm(step))
            if n > max_step:
                projected = Pose(projected.rotation,
                                 obs.T_w_actuated.translation_m + step * (max_step / n))
        active = gap > (ACTIVE_M if constraint.unit == "m" else 1e-3)
        if active != self._constrained:
            self._constrained = active
            self._log("constraint_active" if self._constrained else "constraint_released", now,
                      constraint=constraint.kind, distance=gap)
        link = a.link_for(projected)
        if limits.workspace is not None:
            clamped = limits.workspace.project(link)
            if (clamped is not link) != self._clamped:
                self._clamped = clamped is not link
                self._log("workspace_limit" if self._clamped else "workspace_released", now,
                          distance=limits.workspace.distance(link))
            link = clamped
        T_w_link_meas = snap.frames[a.command_frame]
        lead = float(np.linalg.norm(link.translation_m - T_w_link_meas.translation_m))
        if lead > limits.max_lead_m:
            current = float(np.linalg.norm(self.T_w_link_set.translation_m
                                           - T_w_link_meas.translation_m))
            if lead >= current:  # the robot lags (contact): do not wind the set-point up
                return
        self.T_w_link_set = link
        self.T_w_set = a.actuated(link)

    def _monitor(self, snap: RobotState, obs: Observation, measured: Pose,
                 force_w: np.ndarray, now: float) -> Fault | None:
        ex, limits = self.ex, self.ex.config.limits
        f = float(np.linalg.norm(force_w))
        if f > limits.max_force_n:
            return Fault("force_limit", f"wrist force {f:.1f} N exceeds {limits.max_force_n:g} N",
                         self.state.index, now)
        if self.state.constraint.kind != "none":
            c = self.active.constraint(obs.T_w_target, measured)
            if c.unit == "m" and c.distance(measured) > VIOLATION_M:
                ex.violation_ticks += 1
        p_link = snap.frames[self.active.command_frame].translation_m
        lag = float(np.linalg.norm(self.T_w_link_set.translation_m - p_link))
        if lag <= limits.not_tracking_m:
            self._lagging_since = None
        elif (self._lagging_since is None or float(np.linalg.norm(p_link - self._lagging_at))
              > limits.not_tracking_progress_m):  # lagging but moving: restart the clock
            self._lagging_since, self._lagging_at = now, p_link
        elif now - self._lagging_since >= limits.not_tracking_s:
            return Fault("not_tracking", f"{self.active.command_frame} stayed {lag * 100:.1f} cm "
                         f"behind its set-point without moving for {limits.not_tracking_s:g} s "
                         "(blocked, or at a joint limit)", self.state.index, now,
                         recoverable=True)
        if self.held and self.state.target.kind != "fingers":
            # A state that moves the fingers while holding opens them to release: the object
            # settling in the opening hand is what it does, not a slip (a mug set down tilted
            # in the microwave moved 3 cm in the hand as the fingers let go).
            poses = {n: snap.frames[n] for n in self.held if n in snap.frames}
            slipped = ex.grasps.update(self.held, snap.frames[ex.hand_frame], poses)
            if slipped is not None:
                return Fault("slipped", f"{slipped} moved more than {limits.slip_m:g} m in the "
                             "hand", self.state.index, now, recoverable=True)
        return None

    def _inputs(self, snap: RobotState, obs: Observation, measured: Pose) -> TransitionInputs:
        # Still: within FINGER_TOLERANCE of where they last stopped (not "moved less than a
        # speed in this tick"): fingers squeezing a handle's bar that turns slowly in the pads
        # creep at 0.002 rad/s with contact chatter, and the per-tick rule never saw them
        # stop (Jaco demo 1, wide seed 4: 10 s finger timeout holding the mug by its handle).
        fingers = snap.fingers
        moved = float(np.max(np.abs(fingers - self._fingers_rest))) if fingers.size else 0.0
        if moved <= FINGER_TOLERANCE:
            self._finger_still_s += self.ex.dt_s
        else:
            self._finger_still_s = 0.0
            self._fingers_rest = fingers
        advance = None
        force = self.state.transition.force
        if self.press is not None and force is not None:
            push_w = -obs.T_w_target.axis(force.axis)  # the reaction is along +axis
            advance = self.press.advance_mps(snap.time_s, measured.translation_m, push_w)
        return TransitionInputs(measured, obs.T_w_target, self.active.T_w_entry_measured,
                                fingers, self.active.finger_target, self._finger_still_s,
                                obs.state_time_s, obs.force_n, advance)
