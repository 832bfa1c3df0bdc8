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
from dataclasses import dataclass, field

import numpy as np

from costeer.errors import CosteerError
from costeer.execution.active import PathShape
from costeer.execution.command import Command, Shaping
from costeer.execution.log import EventLog
from costeer.execution.monitors import Fault, GraspWatch, SafetyLimits
from costeer.execution.observation import Observation
from costeer.execution.recovery import Recovery
from costeer.execution.sources.arbiter import Arbiter
from costeer.execution.ticks import Tick, TickOutcome
from costeer.geometry import Pose
from costeer.motion.online import MotionPlanner
from costeer.robot.interface import Robot
from costeer.sct.model import SCT
from costeer.world.state import WorldState

__all__ = ["ExecutionResult", "Executor", "ExecutorConfig"]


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

    def to_dict(self) -> dict[str, object]:
        return {"success": self.success, "goal_satisfied": self.goal_satisfied,
                "final_facts": list(self.final_facts), "sim_time_s": round(self.sim_time_s, 4),
                "states": self.states, "switches": self.switches,
                "recoveries": self.recoveries,
                "fault": str(self.fault) if self.fault else None}


class Executor:
    """Runs one SCT (and, with a :class:`Recovery`, the replanned ones that follow it)."""

    def __init__(self, sct: SCT, robot: Robot, arbiter: Arbiter, *,
                 world_state: WorldState | None = None, log: EventLog | None = None,
                 config: ExecutorConfig | None = None, recovery: Recovery | None = None,
                 motion: MotionPlanner | None = None):
        self.sct = sct
        self.robot = robot
        self.arbiter = arbiter
        self.world_state = world_state or WorldState(frozenset(sct.initial_facts))
        self.log = log or EventLog()
        self.config = config or ExecutorConfig()
        self.recovery = recovery
        self.motion = motion
        """Plans point-to-point motions from the measured configuration (None: Cartesian)."""
        self.plan_s: list[float] = []
        """Wall time of each motion planned at a state's entry [s] (not in ``tick_s``)."""
        self.dt_s = 1.0 / self.config.rate_hz
        self.hand_frame = robot.info.hand_frame
        self.wrist_frame = robot.info.wrist_frame
        self.grasps = GraspWatch(self.config.limits)
        self.tick = 0
        self.states_done = 0
        self.recoveries = 0
        self.tick_s: list[float] = []
        self.violation_ticks = 0
        self._force_w = np.zeros(3)
        self._force_t: float | None = None

    # -- the loop ---------------------------------------------------------------------------
    def run(self) -> ExecutionResult:
        """Execute until the SCT ends or a fault stops the robot; never raises for faults."""
        fault: Fault | None = None
        t_start = self.robot.time_s
        if self.config.freeze_gc:
            gc.collect()
            gc.freeze()
        try:
            fault = self._run_all(t_start)
        except CosteerError as exc:  # a robot or model error mid-run: stop and report
            fault = Fault("robot_error", str(exc), None, self.robot.time_s)
        except Exception as exc:  # a bug: still stop the robot and keep the log
            fault = Fault("internal_error", f"{type(exc).__name__}: {exc}", None,
                          self.robot.time_s)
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
            world_state=self.world_state)
        self.log.write("finished", self.robot.time_s, self.tick, **result.to_dict())
        return result

    def _run_all(self, t_start: float) -> Fault | None:
        sct = self.sct
        snap = self.robot.state([self.hand_frame])
        T_w_hand_set = snap.frames[self.hand_frame]
        self.log.write("started", snap.time_s, 0, states=len(sct.states),
                       plan=[str(s) for s in sct.plan], source=self.arbiter.active,
                       facts=self.world_state.sorted_facts())
        while True:
            fault, T_w_hand_set = self._run_sct(sct, T_w_hand_set, t_start)
            if fault is None:
                return None
            if not (fault.recoverable and self.recovery is not None
                    and self.recoveries < self.config.max_recoveries):
                return fault
            self.robot.hold()
            self.robot.step(self.config.recovery_settle_s)  # let a dropped object come to rest
            new = self._recover(fault)
            if new is None:
                return fault
            sct = new
            T_w_hand_set = self.robot.frame_pose(self.hand_frame)

    def _run_sct(self, sct: SCT, T_w_hand_set: Pose,
                 t_start: float) -> tuple[Fault | None, Pose]:
        block_ends = {b.last: b for b in sct.blocks}
        for state in sct.states:
            runner = Tick(self, state, T_w_hand_set)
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
            T_w_hand_set = runner.T_w_hand_set
            if outcome.fault is not None:
                return outcome.fault, T_w_hand_set
            self.states_done += 1
            self.log.write("state_left", self.robot.time_s, self.tick, state=state.index,
                           cause=outcome.cause, duration_s=outcome.duration_s,
                           source=self.arbiter.active)
            block = block_ends.get(state.index)
            if block is not None:
                self.world_state = self.world_state.apply(block.effect)
                self.log.write("block_effect", self.robot.time_s, self.tick,
                               action=state.grounded_action, block=block.name,
                               effect=[str(lit) for lit in block.effect],
                               facts=self.world_state.sorted_facts())
        return None, T_w_hand_set

    # -- faults and recovery ----------------------------------------------------------------
    def _stop(self, fault: Fault) -> None:
        try:
            self.robot.hold()
        finally:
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
        self.world_state = WorldState(frozenset(facts), self.world_state.poses)
        self.grasps.grips.clear()  # holds are re-measured from where the objects are now
        new = self.recovery.replan(self.world_state)
        if new is None:
            self.log.write("replan_failed", self.robot.time_s, self.tick,
                           facts=self.world_state.sorted_facts())
            return None
        self.log.write("replanned", self.robot.time_s, self.tick,
                       plan=[str(s) for s in new.plan], states=len(new.states))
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
