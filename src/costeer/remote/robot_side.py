"""The robot-side process: the robot (the MuJoCo simulation here) behind the Protocol, the
executor with its monitors and the event log, driven over its own LCM network.

It holds the arm until a plan arrives on ``PLAN`` with ``approved`` set, rebuilds the SCT from
the plan's JSON (what the operator reviewed is what runs), executes it in real time (the
guard paces the simulation to the wall clock) at the plan's level -- ``supervised`` (the
Automaton steers) or ``shared`` (the station's person steers through ``SHARED_INPUT``, see
:mod:`costeer.remote.shared_input`; either may hand over to the other) -- and publishes the
robot state, SCT status and events. Stop, pause, heartbeat loss and resume are
:class:`~costeer.remote.guard.GuardedRobot`'s. The station plans the point-to-point motions
from its world model for the operator's review and sends them with the plan; in supervised
autonomy each runs as approved while the measured state is the one it was planned from, and
a motion that must be planned anew here waits for the operator's approval unless local
replanning is allowed (:mod:`costeer.remote.approval`). In shared control the motions are
planned here at each state's entry from the measured scene (as ``costeer run`` does).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, replace
from typing import Any, TextIO

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.approval import ApprovalGate, ApprovingPlanner
from costeer.remote.bus import Bus
from costeer.remote.events import PublishingEventLog, SctStatus
from costeer.remote.guard import GuardedRobot, Shutdown
from costeer.remote.planner_process import PlannerProcess
from costeer.remote.shared_input import LEVELS, RemoteOperatorSource

__all__ = ["RobotSideConfig", "open_event_log", "serve_robot"]


@dataclass(frozen=True)
class RobotSideConfig:
    """How the robot side runs."""

    lcm_url: str
    log_path: str | None = None
    once: bool = False
    """Exit after the first plan has run (benchmarks, tests)."""
    rate_hz: float = 100.0
    heartbeat_timeout_s: float = 1.0
    max_time_s: float = 600.0
    wait_s: float | None = None
    """Give up waiting for a plan after this long (None: wait for ever)."""


def serve_robot(world: Any, config: RobotSideConfig) -> list[dict[str, Any]]:
    """Serve plans until shut down (or one plan with ``once``); return each run's result."""
    from costeer.run import RunSetup, build_executor
    from costeer.sct.export import from_dict
    from costeer.sim import Simulation, build_scene

    bus = Bus(config.lcm_url)
    status = SctStatus(bus)
    plans: list[t.plan_t] = []
    bus.on("PLAN", lambda msg: plans.append(msg) if msg.approved else None)
    setup = RunSetup(autonomy="auto", rate_hz=config.rate_hz, max_time_s=config.max_time_s,
                     recover=False)
    sim = Simulation(build_scene(world), control_rate_hz=setup.control_rate_hz)
    # one motion planner for every plan, as the station keeps one, in a process of its own so
    # that planning does not starve the link thread (the state publisher, Stop)
    motion = PlannerProcess(world, sim) if setup.plan_motions else None
    robot = GuardedRobot(sim.robot(), config.lcm_url,
                         heartbeat_timeout_s=config.heartbeat_timeout_s)
    robot.status = status.snapshot
    robot.executing_plan = lambda: status.plan
    robot.start()
    stream = open_event_log(config.log_path) if config.log_path else None
    results: list[dict[str, Any]] = []
    done_ids: set[str] = set()
    t_wait = time.monotonic()
    try:
        while not robot.shutdown:
            plan = _wait_for_plan(robot, bus, status, plans, done_ids, config, t_wait)
            if plan is None:
                break
            done_ids.add(plan.plan_id)
            sct = from_dict(json.loads(plan.sct_json))
            names = {s.index: f"{s.grounded_action}:{s.operation}" for s in sct.states}
            level = plan.level if plan.level in LEVELS else "supervised"
            status.plan = plan
            status.set(sct_id=plan.plan_id, num_states=len(sct.states), state_index=-1,
                       phase="running", level=level)
            log = PublishingEventLog(bus, status, names=names, stream=stream)
            gate = ApprovalGate(config.lcm_url, robot, log, plan)
            gate.level = level
            log.listener = gate.observe
            planner = ApprovingPlanner(motion, gate, names) if motion is not None else None
            # the person at the station is always there to take over; who starts is the level
            person = RemoteOperatorSource(config.lcm_url, plan.plan_id)
            run_setup = replace(setup, autonomy="shared" if level == "shared" else "auto")
            ex = None
            try:
                ex = build_executor(run_setup, sct, world, sim, robot=robot, user=person,
                                    log=log, motion=planner)
                robot.armed = True
                result = ex.run()
            finally:
                robot.armed = False
                robot.hold()
                if ex is not None:
                    ex.arbiter.close()
                else:
                    person.close()
                gate.close()
                log.close()
            status.set(phase="done" if result.success else "failed")
            results.append({"plan_id": plan.plan_id, **result.to_dict()})
            if config.once:
                break
            t_wait = time.monotonic()
    except Shutdown:
        pass
    finally:
        robot.hold()
        if motion is not None:
            motion.close()
        if stream is not None:
            stream.close()
    for _ in range(3):  # the last status should reach the station even on a lossy link
        status.publish()
        time.sleep(0.2)
    robot.close()
    return results


def open_event_log(path: str) -> TextIO:
    """The event log, opened to append: a restarted robot side (supervisord restarts it after
    a crash) and each later plan add to the file instead of truncating the runs before.

    Each record is one ``write`` of a whole line, flushed; should the process have been killed
    in the middle of one anyway, the torn line is ended first so that the next record starts
    on a line of its own (and every later line parses)."""
    stream = open(path, "a+", encoding="utf-8")
    if stream.tell() > 0:
        stream.seek(stream.tell() - 1)
        last = stream.read(1)
        if last != "\n":
            stream.write("\n")
            stream.flush()
    return stream


def _wait_for_plan(robot: GuardedRobot, bus: Bus, status: SctStatus, plans: list,
                   done: set[str], config: RobotSideConfig, t0: float) -> t.plan_t | None:
    """Hold the arm until a new approved plan arrives (and nothing says hold); the guard
    publishes the (idle) status meanwhile."""
    while True:
        wall = time.monotonic()
        robot.idle(0.02)
        bus.poll()
        if robot.shutdown:
            return None
        fresh = [p for p in plans if p.plan_id not in done]
        if fresh and not robot.must_hold():
            return fresh[-1]
        if config.wait_s is not None and wall - t0 > config.wait_s:
            return None
        time.sleep(max(0.0, 0.02 - (time.monotonic() - wall)))
