"""The executor: runs an SCT on a robot, tick by tick, whoever is steering.

Every tick (default 100 Hz) it reads a robot snapshot, builds the :class:`Observation` the
sources see, lets the :class:`~costeer.execution.sources.Arbiter` pick the active command,
applies the state's input mapping, active constraint and the workspace limit to the
set-point, sends it to the robot, checks the safety monitors and the state's transition, and
advances. Leaving a block's last state applies the block's effect to the world state. Every
event goes to the :class:`~costeer.execution.log.EventLog`.

The executor knows the robot only through :class:`costeer.robot.Robot`; it never imports
the simulator. Its own compute time per tick (everything but ``robot.step``) is recorded.
"""

from __future__ import annotations

import gc
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from costeer.errors import CosteerError, Interrupted
from costeer.execution.active import PathShape
from costeer.execution.command import Command, Shaping
from costeer.execution.effects import (
    EFFECT_POLL_S,
    EFFECT_WAIT_S,
    PRESS_RETRIES,
    harder,
    missing,
    pressed_effect,
)
from costeer.execution.grasp_check import asserted_holds, grasp_fault, opening_of
from costeer.execution.grip import Grips
from costeer.execution.log import EventLog
from costeer.execution.monitors import Fault, GraspWatch, SafetyLimits
from costeer.execution.observation import Observation
from costeer.execution.recovery import MOTION_FAULTS, Recovery
from costeer.execution.sources.arbiter import Arbiter
from costeer.execution.ticks import Tick, TickOutcome
from costeer.execution.transitions import FINGER_TOLERANCE
from costeer.geometry import Pose
from costeer.motion.online import MotionPlanner, StartRequest
from costeer.robot.interface import Robot, RobotState
from costeer.sct.alternatives import VARIANT_ATTEMPTS, groundings_tried
from costeer.sct.model import SCT, SCTBlock, SCTState
from costeer.world.facts import Atom, Literal
from costeer.world.state import WorldState

__all__ = ["RELEASE_MAX_S", "START_ALLOWANCE_M", "ExecutionResult", "Executor", "ExecutorConfig",
           "Failure"]

START_ALLOWANCE_M = 0.002
"""How deep the measured start may penetrate the scene as measured before execution refuses
to start [m]: touching (fingertips resting on a surface, within the models' and the
measurement's error) is allowed, being inside an object is not. ``plan --check`` allows none
at home (``docs/execution.md``, "Safety")."""

RELEASE_MAX_S = 3.0
"""How long the fingers may take to open after a missed grasp [s] (the Jaco's: about 1.5 s
from closed)."""


@dataclass(frozen=True)
class ExecutorConfig:
    """Rates, limits and input settings of a run."""

    rate_hz: float = 100.0
    limits: SafetyLimits = field(default_factory=SafetyLimits)
    shaping: Shaping = field(default_factory=Shaping)
    R_w_input: np.ndarray = field(default_factory=lambda: np.eye(3))
    """Rotation from the input device's frame to the world (identity: the user's frame)."""
    max_time_s: float | None = None
    """Stop with a fault after this much robot time [s] (None: only state timeouts)."""
    realtime: bool = False
    """Pace ticks to the wall clock (for a person at a real device)."""
    max_recoveries: int = 3
    recovery_settle_s: float = 1.0
    """After a failed state the robot holds still this long before the state is estimated."""
    path: PathShape | None = field(default_factory=PathShape)
    """Retreat/approach via-points of point-to-point motions (None: straight geodesics)."""
    force_filter_s: float = 0.05
    """Time constant of the wrist-force low-pass filter [s] (0: no filtering)."""
    freeze_gc: bool = True
    """Move the objects that exist at the start of a run out of the garbage collector's
    reach (``gc.freeze``) for the run: a full collection of the heap that Drake, MuJoCo and
    the planner leave behind took 100-400 ms inside single ticks (the p99/max tick time)."""


@dataclass(frozen=True)
class ExecutionResult:
    """The outcome of a run."""

    success: bool
    """Every state was executed (after any recoveries) without a fault."""
    goal_satisfied: bool | None
    """Whether the final symbolic state satisfies the goal (None without a goal)."""
    final_facts: tuple[str, ...]
    sim_time_s: float
    """Robot time spent [s]."""
    states: int
    """States left through their transitions."""
    switches: int
    """Hand-overs between sources."""
    fault: Fault | None = None
    recoveries: int = 0
    violation_ticks: int = 0
    """Ticks where the measured actuated frame was outside the active constraint by > 5 mm."""
    tick_s: tuple[float, ...] = ()
    """Executor compute time of each tick [s], without the robot's step."""
    plan_s: tuple[float, ...] = ()
    """Wall time of each motion planned at a state's entry [s]."""
    world_state: WorldState | None = None
    failures: tuple[Failure, ...] = ()
    """Every failed state of the run, first first (with recovery, one per attempt)."""

    def to_dict(self) -> dict[str, object]:
        return {"success": self.success, "goal_satisfied": self.goal_satisfied,
                "final_facts": list(self.final_facts), "sim_time_s": round(self.sim_time_s, 4),
                "states": self.states, "switches": self.switches,
                "recoveries": self.recoveries,
                "fault": str(self.fault) if self.fault else None,
                "failures": [f.to_dict() for f in self.failures]}


@dataclass(frozen=True)
class Failure:
    """One failed state: which SCT (0: the first, n: the n-th replan), state, CAT, why."""

    attempt: int
    state_index: int | None
    action: str
    """The grounded CAT of the state (empty when the fault is not a state's)."""
    plan: tuple[str, ...]
    fault: Fault
    excluded: bool = False
    """Whether replanning avoided this grounding afterwards."""

    def __str__(self) -> str:
        where = (f"state {self.state_index} ({self.action})" if self.state_index is not None
                 else "the run")
        return f"{where}: {self.fault.kind}: {self.fault.message}"

    def to_dict(self) -> dict[str, object]:
        return {"attempt": self.attempt, "state": self.state_index, "action": self.action,
                "plan": list(self.plan), "kind": self.fault.kind, "message": self.fault.message,
                "excluded": self.excluded}


class Executor:
    """Runs one SCT (and, with a :class:`Recovery`, the replanned ones that follow it)."""

    def __init__(self, sct: SCT, robot: Robot, arbiter: Arbiter, *,
                 world_state: WorldState | None = None, log: EventLog | None = None,
                 config: ExecutorConfig | None = None, recovery: Recovery | None = None,
                 motion: MotionPlanner | None = None,
                 estimate: Callable[[WorldState], frozenset[Atom]] | None = None):
        self.sct = sct
        self.robot = robot
        self.arbiter = arbiter
        self.world_state = world_state or WorldState(frozenset(sct.initial_facts))
        self.log = log or EventLog()
        self.config = config or ExecutorConfig()
        self.recovery = recovery
        self.motion = motion
        self.estimate = estimate or (recovery.estimate if recovery is not None else None)
        """What holds now, measured (the recovery's estimator by default); it verifies a
        press's effect (:mod:`costeer.execution.effects`). None: effects are not verified."""
        """Plans point-to-point motions from the measured configuration (None: Cartesian)."""
        self.plan_s: list[float] = []
        """Wall time of each motion planned at a state's entry [s] (not in ``tick_s``)."""
        self.dt_s = 1.0 / self.config.rate_hz
        self.hand_frame = robot.info.hand_frame
        self.wrist_frame = robot.info.wrist_frame
        self.grasps = GraspWatch(self.config.limits)
        self.grips = Grips()
        """The planned grip of each held object: states after a grasp put the object where
        the plan has it (:mod:`costeer.execution.grip`)."""
        self.tick = 0
        self.states_done = 0
        self.recoveries = 0
        self.tick_s: list[float] = []
        self.violation_ticks = 0
        self._force_w = np.zeros(3)
        self._force_t: float | None = None
        self.traceback = ""
        """The traceback of a bug caught mid-run (also in the ``internal_error`` event)."""
        self.failures: list[Failure] = []
        self.excluded: list[object] = []
        """Grounded CATs replanning avoids (their motion failed, or they failed twice)."""
        self._grounding: object | None = None

    # -- the loop ---------------------------------------------------------------------------
    def run(self) -> ExecutionResult:
        """Execute until the SCT ends or a fault stops the robot; never raises for faults.

        A ``KeyboardInterrupt`` (Ctrl-C, or SIGTERM as :class:`costeer.errors.Interrupted`)
        holds the robot, logs ``stopped`` and ``finished`` and is raised again. A bug holds the
        robot and logs ``internal_error`` with the traceback; the result's fault says so.
        """
        fault: Fault | None = None
        interrupt: KeyboardInterrupt | None = None
        t_start = self.robot.time_s
        if self.config.freeze_gc:
            gc.collect()
            gc.freeze()
        try:
            fault = self._run_all(t_start)
        except CosteerError as exc:  # a robot or model error mid-run: stop and report
            kind = "log_error" if self.log.error else "robot_error"  # e.g. a full disk
            fault = Fault(kind, str(exc), None, self.robot.time_s)
        except KeyboardInterrupt as exc:  # Ctrl-C or SIGTERM (costeer.errors.Interrupted)
            interrupt = exc
            name = getattr(exc, "name", "SIGINT")
            fault = Fault("stopped", f"{name} received: the robot holds", None,
                          self.robot.time_s)
        except Exception as exc:  # a bug: still stop the robot and keep the log
            fault = Fault("internal_error", f"{type(exc).__name__}: {exc}", None,
                          self.robot.time_s)
            self.traceback = traceback.format_exc()
        finally:
            if self.config.freeze_gc:
                gc.unfreeze()
        if fault is not None:
            self._stop(fault)
        goal = self.sct.goal
        satisfied = None if goal is None else self.world_state.satisfies(goal)
        result = ExecutionResult(
            success=fault is None, goal_satisfied=satisfied,
            final_facts=tuple(self.world_state.sorted_facts()),
            sim_time_s=self.robot.time_s - t_start, states=self.states_done,
            switches=self.arbiter.switches, fault=fault, recoveries=self.recoveries,
            violation_ticks=self.violation_ticks, tick_s=tuple(self.tick_s),
            plan_s=tuple(self.plan_s),
            world_state=self.world_state, failures=tuple(self.failures))
        self.log.write("finished", self.robot.time_s, self.tick, **result.to_dict())
        if interrupt is not None:
            if isinstance(interrupt, Interrupted):
                interrupt.detail = "the robot was held"
            raise interrupt  # the process is asked to stop: the caller exits after cleanup
        return result

    def _run_all(self, t_start: float) -> Fault | None:
        sct = self.sct
        snap = self.robot.state([self.hand_frame])
        T_w_hand_set = snap.frames[self.hand_frame]
        self.log.write("started", snap.time_s, 0, states=len(sct.states),
                       plan=[str(s) for s in sct.plan], source=self.arbiter.active,
                       facts=self.world_state.sorted_facts())
        fault = self._check_start(snap)
        if fault is not None:
            return fault
        while True:
            fault, T_w_hand_set = self._run_sct(sct, T_w_hand_set, t_start)
            if fault is None:
                return None
            self._record(sct, fault)
            if not (fault.recoverable and self.recovery is not None
                    and self._counted_recoveries() < self.config.max_recoveries
                    and self.recoveries < self.config.max_recoveries * VARIANT_ATTEMPTS):
                return self._final(fault, "" if not fault.recoverable or self.recovery is None
                                   else f"{self.config.max_recoveries} recoveries used")
            self.robot.hold()
            self.robot.step(self.config.recovery_settle_s)  # let a dropped object come to rest
            new = self._recover(fault)
            if new is None:
                avoid = ", ".join(str(g) for g in self.excluded)
                return self._final(fault, f"no plan avoiding {avoid}" if avoid else "no plan")
            sct = new
            T_w_hand_set = self.robot.frame_pose(self.hand_frame)

    def _check_start(self, snap: RobotState) -> Fault | None:
        """Refuse to start from a measured configuration inside the scene as measured,
        before the first set-point (the planner's ``check_start``, when it has one): the
        controller would push against the contact with its full force (a home posture with
        the fingers in a shut microwave door met 1.7 kN at t = 0)."""
        check = getattr(self.motion, "check_start", None)
        if check is None:
            return None
        info = self.robot.info
        prefix = f"{info.instance}/"
        held = self.grasps.held_objects(self.world_state.facts, info.instance)
        plan = check(StartRequest(info.instance, self.hand_frame.removeprefix(prefix),
                                  info.joint_names, snap.q, info.finger_joints, snap.fingers,
                                  tuple(held), START_ALLOWANCE_M))
        if plan.ok or plan.unsupported:
            self.log.write("start_checked", snap.time_s, 0,
                           plan_ms=round(plan.plan_time_s * 1e3, 1), reason=plan.reason)
            return None
        return Fault("start_in_collision", f"{plan.reason}; the robot did not move",
                     None, snap.time_s)

    def _record(self, sct: SCT, fault: Fault) -> None:
        """Remember the failure and its grounding (excluded or not at the recovery)."""
        i = fault.state_index
        state = sct.states[i] if i is not None and 0 <= i < len(sct.states) else None
        action = state.grounded_action if state is not None else ""
        self._grounding = (sct.plan[state.action_index] if state is not None
                           and 0 <= state.action_index < len(sct.plan) else None)
        self.failures.append(Failure(self.recoveries, i, action,
                                     tuple(str(s) for s in sct.plan), fault, False))

    def _counted_recoveries(self) -> int:
        """Recoveries counted against ``max_recoveries``: one that only moved on to another
        variant (a set's declared alternative) of a grounding already excluded is not, as
        ``check_and_repair`` counts groundings, so a mug's handle grasps do not use up the
        recoveries another mug or order would get."""
        return self.recoveries - (len(self.excluded) - groundings_tried(self.excluded))

    def _exclude(self, estimated_as_believed: bool) -> None:
        """Exclude the last failure's grounding from replanning when its motion failed in the
        world the plan expected (a world that differs, a door that stayed shut or an object
        perception has fitted since, is replanned from as it is), or when the same grounding
        has failed before."""
        last = self.failures[-1]
        again = bool(last.action) and any(f.action == last.action for f in self.failures[:-1])
        motion = last.fault.kind in MOTION_FAULTS and estimated_as_believed
        grounding = self._grounding
        if grounding is None or not (motion or again):
            return
        self.failures[-1] = replace(last, excluded=True)
        if all(str(g) != str(grounding) for g in self.excluded):
            self.excluded.append(grounding)

    def _final(self, fault: Fault, ending: str) -> Fault:
        """The fault that stops the run: after recoveries, it names the state that failed
        first and the reason of every attempt."""
        if len(self.failures) <= 1:
            if not ending:
                return fault
            return Fault(fault.kind, f"{fault.message}; stopped: {ending}", fault.state_index,
                         fault.time_s, False)
        first, rest = self.failures[0], self.failures[1:]
        then = "; ".join(f"attempt {f.attempt + 1}: {f}" for f in rest)
        message = (f"{first} (failed first); then {then}"
                   + (f"; stopped: {ending}" if ending else ""))
        return Fault(fault.kind, message, first.state_index, fault.time_s, False)

    def _run_sct(self, sct: SCT, T_w_hand_set: Pose,
                 t_start: float) -> tuple[Fault | None, Pose]:
        block_ends = {b.last: b for b in sct.blocks}
        for state in sct.states:
            block = block_ends.get(state.index)
            press = block is not None and bool(pressed_effect(state, block))
            outcome, T_w_hand_set = self._run_state(state, T_w_hand_set, t_start, press)
            if outcome.fault is None and block is not None:
                outcome = self._grasp_held(state, block, outcome)
            if outcome.fault is not None:
                return outcome.fault, T_w_hand_set
            self.states_done += 1
            if block is not None:
                self.world_state = self.world_state.apply(block.effect)
                self.log.write("block_effect", self.robot.time_s, self.tick,
                               action=state.grounded_action, block=block.name,
                               effect=[str(lit) for lit in block.effect],
                               facts=self.world_state.sorted_facts())
                fault, T_w_hand_set = self._verify(state, block, T_w_hand_set, t_start)
                if fault is not None:
                    return fault, T_w_hand_set
        return None, T_w_hand_set

    def _run_state(self, state: SCTState, T_w_hand_set: Pose, t_start: float,
                   press: bool = False) -> tuple[TickOutcome, Pose]:
        """Tick ``state`` until it is left or fails; ``press``: it is a press (its force
        transition waits for the button to be home)."""
        runner = Tick(self, state, T_w_hand_set, press)
        self.log.write("state_entered", self.robot.time_s, self.tick, state=state.index,
                       action=state.grounded_action, block=state.block,
                       operation=state.operation, source=self.arbiter.active,
                       mapping=state.mapping.kind, constraint=state.constraint.kind)
        outcome: TickOutcome | None = None
        wall0 = time.perf_counter()
        while outcome is None:
            outcome = runner.once()
            limit = self.config.max_time_s
            if outcome is None and limit is not None and \
                    self.robot.time_s - t_start > limit:
                outcome = TickOutcome(fault=Fault("max_time", f"run exceeded {limit} s",
                                                  state.index, self.robot.time_s))
            if self.config.realtime:
                lag = wall0 + runner.ticks * self.dt_s - time.perf_counter()
                if lag > 0:
                    time.sleep(lag)
        if outcome.fault is None:
            self.log.write("state_left", self.robot.time_s, self.tick, state=state.index,
                           cause=outcome.cause, duration_s=outcome.duration_s,
                           source=self.arbiter.active)
        return outcome, runner.T_w_hand_set

    def _grasp_held(self, state: SCTState, block: SCTBlock,
                    outcome: TickOutcome) -> TickOutcome:
        """A grasp's fingers, measured before its block asserts the hold: a finger that
        closed on nothing fails the state (:mod:`costeer.execution.grasp_check`)."""
        predicate = self.config.limits.held_predicate
        if state.target.kind != "fingers" or not asserted_holds(block, state.robot, predicate):
            return outcome
        snap = self.robot.state([self.hand_frame])
        fault = grasp_fault(state, block, self.robot.info, snap.fingers, predicate,
                            snap.time_s)
        self.log.write("grasp_checked", snap.time_s, self.tick, state=state.index,
                       fingers=[round(float(v), 4) for v in snap.fingers], held=fault is None)
        if fault is None:
            return outcome
        self._release(state)
        return TickOutcome(fault=fault)

    def _release(self, state: SCTState) -> None:
        """After a missed grasp: the fingers back to where the action opened them, the arm
        held, before recovery reads the scene. A finger left pressing on the object's side
        keeps it off its rest; opened later, at the next plan's first state, it pushed the
        mug 8 cm from where recovery had measured it (Jaco demo 1, wide seed 9)."""
        target = opening_of(self.sct.states, state)
        if target is None:
            return
        self.robot.hold()
        self.robot.command_fingers(target)
        waited = 0.0
        while waited < RELEASE_MAX_S:
            fingers = self.robot.state(()).fingers
            if fingers.shape != target.shape or \
                    float(np.max(np.abs(fingers - target))) <= FINGER_TOLERANCE:
                break
            self.robot.step(EFFECT_POLL_S)
            waited += EFFECT_POLL_S
        self.log.write("fingers_released", self.robot.time_s, self.tick, state=state.index,
                       fingers=[round(float(v), 4) for v in self.robot.state(()).fingers])

    def _observed(self, literals: tuple[Literal, ...]) -> list[Literal]:
        """Hold still up to :data:`EFFECT_WAIT_S` until the estimate shows ``literals``;
        the ones still missing."""
        assert self.estimate is not None
        waited = 0.0
        while True:
            absent = missing(literals, self.estimate(self.world_state))
            if not absent or waited >= EFFECT_WAIT_S - 1e-9:
                return absent
            self.robot.step(EFFECT_POLL_S)
            waited += EFFECT_POLL_S

    def _verify(self, state: SCTState, block: SCTBlock, T_w_hand_set: Pose,
                t_start: float) -> tuple[Fault | None, Pose]:
        """After a press (:mod:`costeer.execution.effects`): its effect on the pressed object
        must show in the measured state; press harder, then fail the state if it does not."""
        literals = pressed_effect(state, block)
        if not literals or self.estimate is None:
            return None, T_w_hand_set
        for press in range(1, PRESS_RETRIES + 2):
            absent = self._observed(literals)
            if not absent:
                self.log.write("effect_observed", self.robot.time_s, self.tick,
                               state=state.index, effect=[str(lit) for lit in literals],
                               presses=press)
                return None, T_w_hand_set
            if press > PRESS_RETRIES:
                break
            again = harder(state, press)
            assert again.transition.force is not None
            self.log.write("press_again", self.robot.time_s, self.tick, state=state.index,
                           missing=[str(lit) for lit in absent],
                           force_n=again.transition.force.value_n)
            outcome, T_w_hand_set = self._run_state(again, T_w_hand_set, t_start, True)
            if outcome.fault is not None:
                return outcome.fault, T_w_hand_set
        strongest = harder(state, PRESS_RETRIES).transition.force
        assert strongest is not None
        return Fault("effect_not_observed",
                     f"{' '.join(str(lit) for lit in absent)} not measured after pressing "
                     f"{PRESS_RETRIES + 1} times up to "
                     f"{strongest.value_n:.1f} N "
                     f"({state.grounded_action}, block {block.name})",
                     state.index, self.robot.time_s, recoverable=True), T_w_hand_set

    # -- faults and recovery ----------------------------------------------------------------
    def _stop(self, fault: Fault) -> None:
        """Hold the robot, then log why: ``stopped`` (a signal), ``internal_error`` (a bug,
        with its traceback) or ``fault``."""
        try:
            self.robot.hold()
        finally:
            if fault.kind == "stopped":
                self.log.write("stopped", fault.time_s, self.tick, message=fault.message)
            elif fault.kind == "internal_error":
                self.log.write("internal_error", fault.time_s, self.tick,
                               message=fault.message, traceback=self.traceback)
            else:
                self.log.write("fault", fault.time_s, self.tick, kind=fault.kind,
                               state=fault.state_index, message=fault.message)

    def _recover(self, fault: Fault) -> SCT | None:
        assert self.recovery is not None
        self.recoveries += 1
        facts = self.recovery.estimate(self.world_state)
        self.log.write("recovery", self.robot.time_s, self.tick, why=str(fault),
                       kind=fault.kind, state=fault.state_index,
                       believed=self.world_state.sorted_facts(),
                       estimated=sorted(str(a) for a in facts))
        changed = getattr(self.recovery, "world_changed", None)
        self._exclude(frozenset(facts) == frozenset(self.world_state.facts)
                      and not (changed is not None and changed()))
        self.world_state = WorldState(frozenset(facts), self.world_state.poses)
        self.grasps.grips.clear()  # holds are re-measured from where the objects are now
        self.grips.clear()  # and the new plan's grips are its own, not the old plan's
        new = self.recovery.replan(self.world_state, tuple(self.excluded))
        excluded = [str(g) for g in self.excluded]
        if new is None:
            self.log.write("replan_failed", self.robot.time_s, self.tick,
                           facts=self.world_state.sorted_facts(), excluded=excluded)
            return None
        self.log.write("replanned", self.robot.time_s, self.tick,
                       plan=[str(s) for s in new.plan], states=len(new.states),
                       excluded=excluded)
        self.sct = new
        return new

    # -- used by Tick ---------------------------------------------------------------------
    def observation(self, **values: object) -> Observation:
        return Observation(dt_s=self.dt_s, R_w_input=self.config.R_w_input, **values)  # type: ignore[arg-type]

    def filter_force(self, force_w: np.ndarray, time_s: float) -> np.ndarray:
        """First-order low-pass of the wrist force (time constant ``force_filter_s``).

        Taring at state entry and force transitions use the filtered value, so that an
        inertial spike of the hand (a state ending at speed, an impact) neither shifts the
        tare nor fires a transition. Repeated calls at one time return the same value.
        """
        if self._force_t is None:
            self._force_w = np.asarray(force_w, dtype=float).copy()
        elif time_s > self._force_t:
            tau = self.config.force_filter_s
            alpha = 1.0 if tau <= 0 else min(1.0, (time_s - self._force_t) / tau)
            self._force_w = self._force_w + alpha * (np.asarray(force_w) - self._force_w)
        else:
            return self._force_w
        self._force_t = time_s
        return self._force_w

    def command_is_fresh(self, command: Command | None, now_s: float) -> bool:
        return command is not None and now_s - command.time_s <= self.config.limits.stale_after_s
