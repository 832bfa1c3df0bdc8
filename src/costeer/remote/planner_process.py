"""The robot side's motion planner in a process of its own.

Planning a motion at a state's entry takes up to seconds of Python and C extensions that hold
the interpreter lock; in the robot side's process that starved its link thread (the robot
state, the heartbeat judge, Stop): gaps of 3 s in ``ROBOT_STATE`` under load
(docs/remote.md, "The robot side's processes"). :class:`PlannerProcess` is the
:class:`~costeer.motion.online.MotionPlanner` the executor calls, but the planning runs in a
worker process (spawned: no fork of a process with threads and an open GL context) with its
own :class:`~costeer.motion.online.OnlinePlanner`; each request carries the objects as
measured now (``object_states()``: poses and joints, small), from which the worker builds the
scene as the in-process planner would. The executor's thread waits on a pipe meanwhile,
without the lock, so the link thread runs (the child and its pipe:
:class:`~costeer.remote.background.ChildProcess`).
"""

from __future__ import annotations

import threading
from collections.abc import Mapping, Sequence
from contextlib import AbstractContextManager, nullcontext
from multiprocessing.reduction import ForkingPickler
from types import MappingProxyType
from typing import Any

import numpy as np

from costeer.motion.online import (
    CartesianRequest,
    JointPath,
    MotionPlan,
    MotionRequest,
    StartRequest,
)
from costeer.motion.scene import MeasurementSource
from costeer.remote.background import ChildProcess, serve

__all__ = ["PlannerProcess"]


def _mapping_proxy(items: dict[Any, Any]) -> MappingProxyType[Any, Any]:
    return MappingProxyType(items)


# The frozen world and templates keep read-only mappings; the pipe carries them as copies.
ForkingPickler.register(MappingProxyType,
                        lambda m: (_mapping_proxy, (dict(m),)))


class PlannerProcess:
    """A motion planner (``plan``, ``check_cartesian``, ``check_start``) served by a worker
    process."""

    def __init__(self, world: Any, source: MeasurementSource,
                 lock: AbstractContextManager[object] | None = None):
        self._source, self._lock = source, lock
        with self._locked():
            models, states = dict(source.object_models()), dict(source.object_states())
        self._child = ChildProcess(_serve, (world, models, states), method="spawn",
                                   name="motion planner")
        self._calls = threading.Lock()
        self._ready = False  # the worker builds its models meanwhile (seconds)
        self.last_cpu_s = 0.0
        """The worker's processor time for the last request [s] (evidence where it ran)."""

    @property
    def pid(self) -> int | None:
        """The worker's process id."""
        return self._child.pid

    def plan(self, request: MotionRequest) -> MotionPlan:
        return self._call("plan", request)

    def check_cartesian(self, request: CartesianRequest) -> MotionPlan:
        return self._call("check_cartesian", request)

    def check_start(self, request: StartRequest) -> MotionPlan:
        return self._call("check_start", request)

    def path_from_knots(self, request: MotionRequest, names: Sequence[str],
                        times_s: np.ndarray, knots_q: np.ndarray) -> JointPath | None:
        """An approved motion timed as the worker's planner would (OnlinePlanner's)."""
        return self._call("path_from_knots", request, list(names), np.asarray(times_s),
                          np.asarray(knots_q))

    def goal_distance(self, request: MotionRequest, names: Sequence[str],
                      q_end: np.ndarray) -> tuple[float, float] | None:
        """How far an approved motion's end is from the goal as measured (OnlinePlanner's)."""
        return self._call("goal_distance", request, list(names), np.asarray(q_end))

    def close(self) -> None:
        self._child.close()

    def __enter__(self) -> PlannerProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _locked(self) -> AbstractContextManager[object]:
        return self._lock if self._lock is not None else nullcontext()

    def wait_ready(self) -> None:
        """Wait until the worker has built its planner (the first request waits anyway)."""
        with self._calls:
            self._wait_ready()

    def _wait_ready(self) -> None:
        if not self._ready:
            kind, value = self._child.receive()
            if kind != "ready":
                raise RuntimeError(f"the motion planner process did not start: {value}")
            self._ready = True

    def _call(self, op: str, *args: Any) -> Any:
        with self._calls:
            self._wait_ready()
            with self._locked():
                states = dict(self._source.object_states())
            self._child.send((op, args, states))
            kind, value = self._child.receive()
        if kind == "error":
            raise RuntimeError(f"motion planner process: {value}")
        answer, self.last_cpu_s = value
        return answer


class _Measured:
    """The objects as the robot side last measured them (a MeasurementSource)."""

    def __init__(self, models: Mapping[str, Any], states: Mapping[str, Any]):
        self.models, self.states = models, states

    def object_models(self) -> Mapping[str, Any]:
        return self.models

    def object_states(self) -> Mapping[str, Any]:
        return self.states


def _serve(conn: Any, world: Any, models: Mapping[str, Any],
           states: Mapping[str, Any]) -> None:
    """The worker: build the planner once, then answer requests until told to stop; each
    request is ``(op, args, states)``, answered with the planner's answer and the processor
    time it took."""
    import time
    import traceback

    from costeer.motion.online import OnlinePlanner

    measured = _Measured(models, states)
    try:
        planner = OnlinePlanner.for_simulation(world, measured)
    except Exception:
        conn.send(("error", traceback.format_exc(limit=3).rstrip()))
        return
    conn.send(("ready", None))

    def handle(item: tuple[str, tuple[Any, ...], Mapping[str, Any]]) -> Any:
        op, args, measured.states = item
        cpu0 = time.process_time()
        answer = getattr(planner, op)(*args)
        return answer, time.process_time() - cpu0

    serve(conn, handle)
