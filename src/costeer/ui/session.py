"""The operator station's server-side session: world, plan, SCT, simulation and executor.

The browser only sends goals, commands and events; everything else happens here. A
:class:`Session` owns the operator's world model (the affordances, corrected by hand), the
CAT library, the symbolic world state, the current plan and its SCT, the MuJoCo simulation
(:mod:`costeer.sim`) behind a :class:`~costeer.ui.relay.StopRelay`, and the real executor
(:mod:`costeer.execution`) running in a background thread at real time. When nothing runs,
an idle thread keeps stepping physics at real time with the robot holding, so the scene is
live. Every method is thread-safe; the viewer reads :meth:`Session.view` snapshots.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from typing import TYPE_CHECKING, Any

import numpy as np

from costeer.cat import CatLibrary
from costeer.errors import CosteerError, InputError
from costeer.execution import EventLog, ExecutionResult, Executor
from costeer.geometry import Pose
from costeer.pipeline import PlannedTask, clip, parse_goal, plan_task
from costeer.run import RunSetup, build_executor, motion_planner
from costeer.sim import Simulation, build_scene
from costeer.ui.goals import GoalChoice, reachable_goals
from costeer.ui.relay import StopRelay
from costeer.ui.source import BrowserSource
from costeer.ui.view import SessionView, make_view
from costeer.world import World, WorldState

if TYPE_CHECKING:
    from costeer.motion.online import OnlinePlanner

__all__ = ["MODES", "NOTE_LENGTH", "Session"]

NOTE_LENGTH = 400
"""Longest line of the event log panel [characters]; longer ones are clipped."""

MODES = ("shared", "auto")
"""Shared control (the person steers) and supervised autonomy (the Automaton steers)."""


class Session:
    """One operator station's state; see the module docstring."""

    def __init__(self, world: World, library: CatLibrary, *, sim_world: World | None = None,
                 realtime: bool = True, idle_step_s: float = 0.02):
        self.library = library
        self.world = world
        """The operator's world model (affordances); corrections replace it."""
        self.realtime = realtime
        self._lock = threading.RLock()
        self.sim = Simulation(build_scene(sim_world or world))
        self.sim_lock = threading.RLock()
        self.relay = StopRelay(self.sim.robot(), self.sim_lock)
        self.source = BrowserSource()
        self.state = WorldState.initial(world)
        self.goal_text = str(world.goal) if world.goal is not None else ""
        self.task: PlannedTask | None = None
        self.goals: tuple[GoalChoice, ...] = ()
        self.mode = "shared"
        self.executor: Executor | None = None
        self._planner: OnlinePlanner | None = None
        self._perception: Any = None
        self.result: ExecutionResult | None = None
        self._thread: threading.Thread | None = None
        self.messages: deque[str] = deque(maxlen=200)
        self.message = "Ready. Pick or type a goal, then Plan."
        self.version = 0
        """Bumped on every change the panels show (plan, mode, world, run status)."""
        self._alive = True
        self._idle_step_s = idle_step_s
        self._idle = threading.Thread(target=self._idle_loop, name="costeer-sim", daemon=True)
        self._idle.start()
        self.refresh_goals()

    # -- planning -------------------------------------------------------------------------
    def note(self, text: str, headline: bool = True) -> None:
        """A line for the event log panel (stamped with the robot clock); with ``headline``
        it is also the status line's message. Long lines are clipped (:data:`NOTE_LENGTH`):
        every viewer's log shows them, and a line quotes what somebody typed."""
        text = clip(text, NOTE_LENGTH)
        with self._lock:
            if headline:
                self.message = text
            self.messages.append(f"{self.relay.time_s:7.2f}  {text}")
            self.version += 1

    def refresh_goals(self) -> None:
        with self._lock:
            self.goals = reachable_goals(self.world, self.library, self._planning_state())

    def _planning_state(self) -> WorldState:
        poses = {n: i.pose for n, i in self.world.instances.items() if i.pose is not None}
        return WorldState(self.state.facts, poses)

    def plan(self, goal_text: str) -> PlannedTask:
        """Validate and plan ``goal_text`` from the current state; errors raise InputError."""
        text = goal_text.strip()
        if not text:
            raise InputError("enter a goal in PDDL, e.g. (on red_mug lab_microwave)")
        with self._lock:
            goal = parse_goal(text, self.world, self.library, source="goal")
            task = plan_task(self.world, self.library, goal, self._planning_state(),
                             timeout_s=10.0)
            self.goal_text = text
            self.task = task
            if task.found:
                self.note(f"planned {clip(text)}: {len(task.result.steps)} CATs, "
                          f"{len(task.sct.states) if task.sct else 0} SCT states "
                          f"({task.timings.total_s * 1e3:.0f} ms)")
            else:
                self.note(f"no plan for {clip(text)}: {clip(task.result.reason, 300)}")
            return task

    def move_instance(self, name: str, pose: Pose) -> None:
        """An affordance correction: the next plan uses ``pose`` for instance ``name``."""
        with self._lock:
            self.world = self.world.with_instance_pose(name, pose)
            self.task = None
            x, y, z = pose.translation_m
            self.note(f"corrected {name} to ({x:.3f}, {y:.3f}, {z:.3f}) m; plan again")

    # -- perception -----------------------------------------------------------------------
    def perception(self) -> Any:
        """The robot side's perception data server (built at the first request)."""
        with self._lock:
            if self._perception is None:
                from costeer.perception.server import PerceptionServer

                self._perception = PerceptionServer(self.sim)
            return self._perception

    def request_view(self, request: Any) -> Any:
        """Answer a view request from the current sensor data (LIDAR scans up to now)."""
        server = self.perception()
        with self.sim_lock:
            server.update()
            return server.request(request)

    def fit(self, name: str, origin_m: Any, direction: Any) -> Any:
        """Fit instance ``name`` to the head camera's points near a click's ray."""
        from costeer.perception.fitting.affordance import fit_instance_on
        from costeer.perception.fitting.fit import Hint

        server = self.perception()
        with self.sim_lock:
            frame = server.cameras["head"].read(self.sim, frames=4)
        return fit_instance_on(self.world, name, frame.points_world_m(),
                               Hint(np.asarray(origin_m, float), np.asarray(direction, float)))

    def accept_fit(self, name: str, fit: Any) -> None:
        """An accepted fit: the next plan uses the fitted pose and parameters."""
        from costeer.perception.fitting.affordance import apply_fit

        with self._lock:
            self.world = apply_fit(self.world, name, fit)
            self.task = None
            x, y, z = fit.T_world_object.translation_m
            self.note(f"fitted {name} at ({x:.3f}, {y:.3f}, {z:.3f}) m; plan again")

    # -- execution ------------------------------------------------------------------------
    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def execute(self) -> None:
        """Run the current SCT on the simulated robot in a background thread."""
        with self._lock:
            if self.running:
                raise InputError("already executing; press Stop first")
            if self.task is None or self.task.sct is None:
                raise InputError("nothing to execute: plan a goal first")
            self.relay.close()
            self.source.clear()
            self.source.observation = None
            setup = RunSetup(autonomy="auto" if self.mode == "auto" else "shared",
                             max_time_s=None, realtime=self.realtime)
            self.executor = build_executor(
                setup, self.task.sct, self.world, self.sim, library=self.library,
                robot=self.relay, user=self.source, log=EventLog(),
                world_state=self._planning_state(), belief=lambda: self.world,
                motion=self._motion(), lock=self.sim_lock)
            self.result = None
            self._thread = threading.Thread(target=self._run, args=(self.executor,),
                                            name="costeer-executor", daemon=True)
            self._thread.start()
            self.note(f"executing {clip(self.goal_text)} in {self.mode} mode")

    def _motion(self) -> OnlinePlanner:
        """Point-to-point motions planned from the scene as it is then, as in ``costeer run``.

        Built at the first Execute and kept: the robots and the static scene do not change
        (affordance corrections move objects, which the planner reads live each time)."""
        if self._planner is None:
            self._planner = motion_planner(self.world, self.sim, self.sim_lock)
        return self._planner

    def _run(self, executor: Executor) -> None:
        result = executor.run()
        with self._lock:
            self.result = result
            self.state = result.world_state or self.state
            self._refit_affordances()
            self.task = None
            if result.success:
                self.note(f"done: goal {'reached' if result.goal_satisfied else 'NOT reached'}"
                          f" in {result.sim_time_s:.1f} s, {result.switches} hand-overs")
            else:
                self.note(f"stopped: {result.fault}")
            self.goals = reachable_goals(self.world, self.library, self._planning_state())

    def _refit_affordances(self) -> None:
        """After a run, the objects' model poses follow the scene (perception's refit)."""
        truth = self.sim.truth
        world = self.world
        with self.sim_lock:
            for name, inst in world.instances.items():
                if inst.is_robot or inst.pose is None:
                    continue
                try:
                    world = world.with_instance_pose(name, truth.object_pose(name))
                except CosteerError:
                    continue
        self.world = world

    def set_mode(self, mode: str) -> None:
        """Shared or Auto, at any moment (mid-run it is a hand-over through the arbiter)."""
        if mode not in MODES:
            raise InputError(f"unknown mode {mode!r}; valid modes: {', '.join(MODES)}")
        with self._lock:
            if mode == self.mode and not self.running:
                return
            self.mode = mode
            if self.running:
                self.source.press("autonomy" if mode == "auto" else "manual")
            self.note(f"mode: {'Auto (the Automaton steers)' if mode == 'auto' else 'Shared'}")

    def stop(self) -> None:
        """Stop now: open the relay (the robot holds) and end the run."""
        self.relay.open()
        self.source.clear()
        self.note("STOP pressed: the robot holds")

    def running_sct(self) -> Any:
        """The SCT being executed (None when idle)."""
        ex = self.executor
        return ex.sct if ex is not None and self.running else None

    def current_index(self) -> int | None:
        """Index of the SCT state being executed (from the event log), None when idle."""
        ex = self.executor
        if ex is None or not self.running:
            return None
        events = ex.log.events
        for i in range(len(events) - 1, -1, -1):
            if events[i].get("event") == "state_entered":
                return int(events[i]["state"])
        return None

    @property
    def stopped(self) -> bool:
        """Stop was pressed and the robot holds."""
        return self.relay.is_open

    def active_mode(self) -> str:
        """Who steers now: the arbiter's choice while running, else the selected mode."""
        ex = self.executor
        if self.running and ex is not None:
            return "auto" if ex.arbiter.active == "auto" else "shared"
        return self.mode

    def reset(self) -> None:
        """Robot home, objects and facts as in the world file (not while running)."""
        with self._lock:
            if self.running:
                raise InputError("press Stop before resetting")
            with self.sim_lock:
                self.sim.reset()
            self.state = WorldState.initial(self.world)
            self.task = None
            self.note("simulation reset")
        self.refresh_goals()

    # -- the live loop --------------------------------------------------------------------
    def _idle_loop(self) -> None:
        next_t = time.perf_counter()
        while self._alive:
            if not self.running:
                with self.sim_lock:
                    self.sim.step(self._idle_step_s)
            next_t += self._idle_step_s
            delay = next_t - time.perf_counter()
            if delay > 0:
                time.sleep(delay)
            else:
                next_t = time.perf_counter()

    def view(self) -> SessionView:
        """A frozen snapshot of what the panels and the 3-D overlay show."""
        with self._lock:
            return make_view(self)

    def close(self) -> None:
        self._alive = False
        if self.running:
            self.stop()
            assert self._thread is not None
            self._thread.join(timeout=5.0)
        self._idle.join(timeout=2.0)
        if self._perception is not None:
            self._perception.close()

    def hand_pose(self) -> Pose:
        return self.relay.frame_pose(self.relay.info.hand_frame)

    def frame_pose(self, name: str) -> Any:
        return self.relay.frame_pose(name)
