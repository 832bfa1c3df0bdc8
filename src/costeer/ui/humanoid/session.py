"""The humanoid station's server-side session: the walking goal, the footstep plan under
review, and the G1 walking the approved steps in MuJoCo.

The DRC operators placed a walking goal, reviewed the planned steps and approved them; the
robot walked them, mostly two steps at a time. A :class:`WalkSession` does that: moving the
goal replans from the feet as they stand (the preview, a few milliseconds), ``approve``
walks the plan under review in a background thread with the walking controller (paced to
the wall clock when ``realtime``), ``steps_per_chunk`` steps per gait with the robot
standing between, so ``cancel`` (or Stop) ends the walk at the next stand: the controller
cannot stop a foot in the air. When nothing walks, physics is paused with the robot
standing. Every method is thread-safe; the viewer reads :meth:`body_poses` and :meth:`view`.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from costeer.errors import InputError
from costeer.humanoid.footsteps import FootstepPlan, FootstepPlanner, FootstepProblem, Stance
from costeer.humanoid.g1 import G1, HumanoidSpec
from costeer.humanoid.terrain import Terrain
from costeer.humanoid.terrain import terrain as named_terrain

__all__ = ["WalkSession", "WalkView"]

SNAPSHOT_TICKS = 10
"""Body poses are copied for the viewer every this many physics steps (20 ms)."""
START_TOLERANCE_M = 0.01
"""A plan is stale when a foot stands further than this from where it started [m]."""


@dataclass(frozen=True)
class WalkView:
    """A snapshot of what the panels and the scene show."""

    version: int
    goal: tuple[float, float, float]
    plan: FootstepPlan | None
    plan_ms: float
    walking: bool
    walked_steps: int
    fell: str
    message: str
    messages: tuple[str, ...]


class WalkSession:
    """One humanoid station's state; see the module docstring."""

    def __init__(self, terrain: str | Terrain = "flat", *, name: str | None = None,
                 spec: HumanoidSpec = G1, realtime: bool = True, steps_per_chunk: int = 2,
                 max_steps: int = 10):
        """``terrain``: a terrain's name (``flat``, ``step``...) or a :class:`Terrain` (a
        humanoid world's, :func:`~costeer.humanoid.world_terrain.terrain_of_world`), shown
        as ``name``."""
        from costeer.humanoid.walking import Walker

        self.terrain_name = name or (terrain if isinstance(terrain, str) else "world")
        self.terrain = named_terrain(terrain) if isinstance(terrain, str) else terrain
        self.spec = spec
        self.walker = Walker(self.terrain, spec)
        self.realtime = realtime
        self.steps_per_chunk = steps_per_chunk
        self.max_steps = max_steps
        self.planner = FootstepPlanner()
        self._lock = threading.RLock()
        self.goal = (1.0, 0.0, 0.0)
        self.plan: FootstepPlan | None = None
        self.plan_ms = 0.0
        self.walked_steps = 0
        self.fell = ""
        self._cancel = threading.Event()
        self._thread: threading.Thread | None = None
        self.messages: deque[str] = deque(maxlen=200)
        self.message = "Drag the walking goal (or enter it), then Plan, review, Approve."
        self.version = 0
        self._poses = self._copy_poses()

    # -- status ---------------------------------------------------------------------------
    def note(self, text: str) -> None:
        with self._lock:
            self.message = text
            self.messages.append(f"{time.strftime('%H:%M:%S')}  {text}")
            self.version += 1

    @property
    def walking(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def _copy_poses(self) -> tuple[np.ndarray, np.ndarray]:
        d = self.walker.data
        return np.array(d.xpos), np.array(d.xquat)

    def body_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """The bodies' positions and quaternions at the last snapshot (for the viewer)."""
        return self._poses

    def view(self) -> WalkView:
        with self._lock:
            return WalkView(self.version, self.goal, self.plan, self.plan_ms, self.walking,
                            self.walked_steps, self.fell, self.message, tuple(self.messages))

    # -- planning -------------------------------------------------------------------------
    def set_goal(self, x_m: float, y_m: float, yaw_rad: float) -> FootstepPlan:
        """Move the walking goal (the feet's midpoint and heading) and replan to it. A goal
        off the terrain raises InputError and leaves the goal and the plan as they were."""
        values = (float(x_m), float(y_m), float(yaw_rad))
        if not all(np.isfinite(values)):
            raise InputError(f"walking goal must be finite numbers, got {values}")
        yaw = float(np.arctan2(np.sin(values[2]), np.cos(values[2])))
        return self._plan_to((values[0], values[1], yaw))

    def replan(self) -> FootstepPlan:
        """Plan footsteps from the feet as they stand to the current goal (for review)."""
        return self._plan_to(self.goal)

    def _plan_to(self, target: tuple[float, float, float]) -> FootstepPlan:
        with self._lock:
            if self.walking:
                raise InputError("the robot is walking: move the goal and plan when it stands")
            x, y, yaw = target
            goal = Stance.at(x, y, yaw, self.spec.stance_width_m,
                             z_m=self.terrain.height_at(np.array([x, y])))
            t0 = time.perf_counter()
            plan = self.planner.plan(FootstepProblem(self.terrain, self.walker.stance(), goal),
                                     n_max=self.max_steps)
            self.goal, self.plan, self.plan_ms = target, plan, (time.perf_counter() - t0) * 1e3
            if plan.reached:
                self.note(f"{plan.n_steps} steps planned to ({x:.2f}, {y:.2f}, {yaw:.2f}) "
                          f"in {self.plan_ms:.0f} ms: review, then Approve")
            else:
                self.note(f"no plan of at most {self.max_steps} steps reaches the goal: the "
                          f"closest ends {plan.position_error_m:.2f} m away; move the goal")
            return plan

    def cancel(self) -> None:
        """Drop the plan under review; while walking, stop at the next stand."""
        with self._lock:
            if self.walking:
                self._cancel.set()
                self.note("cancel: the robot stops when the steps in progress are done")
                return
            self.plan = None
            self.note("plan cancelled")

    def reset(self) -> None:
        """The robot back standing at the origin (not while walking)."""
        import mujoco

        with self._lock:
            if self.walking:
                raise InputError("the robot is walking: cancel and wait before resetting")
            w = self.walker
            mujoco.mj_resetDataKeyframe(w.model, w.data, w.model.key("standing").id)
            mujoco.mj_forward(w.model, w.data)
            self.plan, self.walked_steps, self.fell = None, 0, ""
            self._poses = self._copy_poses()
            self.note("simulation reset: the robot stands at the origin")

    # -- walking --------------------------------------------------------------------------
    def approve(self) -> None:
        """Walk the plan under review (it must reach its goal and start where the feet are)."""
        with self._lock:
            if self.walking:
                raise InputError("already walking")
            if self.fell:
                raise InputError("the robot fell: reset the simulation first")
            plan = self.plan
            if plan is None or not plan.steps:
                raise InputError("nothing to approve: plan a walking goal first")
            if not plan.reached:
                raise InputError("this plan does not reach its goal: move the goal")
            now = self.walker.stance()
            for foot in ("left", "right"):
                if np.linalg.norm(now.foot(foot).xy - plan.start.foot(foot).xy) > \
                        START_TOLERANCE_M:
                    raise InputError("the robot moved since this plan: plan again")
            self._cancel.clear()
            self.walked_steps = 0
            self._thread = threading.Thread(target=self._walk, args=(plan,),
                                            name="costeer-walk", daemon=True)
            self._thread.start()
            self.note(f"approved: walking {plan.n_steps} steps")

    def _walk(self, plan: FootstepPlan) -> None:
        walker, k = self.walker, self.steps_per_chunk
        fell = ""
        for i in range(0, plan.n_steps, k):
            if self._cancel.is_set():
                self.note(f"cancelled after {i} of {plan.n_steps} steps; the robot stands")
                break
            start = walker.stance()
            steps = plan.steps[i:i + k]
            chunk = FootstepPlan(steps, start, start, True, plan.cost, 0.0, 0.0)
            chunk = FootstepPlan(steps, start, chunk.final_stance(), True, plan.cost, 0.0, 0.0)
            result = walker.walk(chunk, on_tick=self._pacer())
            self._poses = self._copy_poses()
            with self._lock:
                self.walked_steps = i + len(steps)
                self.version += 1
            if result.fell:
                fell = result.reason
                break
        with self._lock:
            self.fell = fell
            self.plan = None
            if fell:
                self.note(f"the robot FELL: {fell}; reset the simulation")
            elif self.walked_steps == plan.n_steps:
                gx, gy, _ = self.goal
                mid = 0.5 * (walker.stance().left.xy + walker.stance().right.xy)
                self.note(f"walked {plan.n_steps} steps; the feet's midpoint is "
                          f"{np.linalg.norm(mid - [gx, gy]) * 100:.1f} cm from the goal")

    def _pacer(self) -> Callable[[float], None]:
        """The walk's tick callback: snapshots for the viewer, real-time pacing."""
        wall0, ticks = time.perf_counter(), [0]

        def tick(t_s: float) -> None:
            ticks[0] += 1
            if ticks[0] % SNAPSHOT_TICKS:
                return
            self._poses = self._copy_poses()
            if self.realtime:
                ahead = t_s - (time.perf_counter() - wall0)
                if ahead > 0:
                    time.sleep(ahead)
        return tick

    def wait(self, timeout_s: float | None = None) -> None:
        """Block until the walk in progress (if any) ends."""
        thread = self._thread
        if thread is not None:
            thread.join(timeout_s)

    def close(self) -> None:
        self._cancel.set()
        self.wait(30.0)
