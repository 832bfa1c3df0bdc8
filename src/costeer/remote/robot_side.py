"""The robot-side process: the robot (the MuJoCo simulation here) behind the Protocol, the
executor with its monitors and the event log, driven over its own LCM network.

It holds the arm until a plan arrives on ``PLAN`` with ``approved`` set, rebuilds the SCT from
the plan's JSON (what the operator reviewed is what runs), executes it in real time (the
guard paces the simulation to the wall clock) at the plan's level -- ``supervised`` (the
Automaton steers) or ``shared`` (the station's person steers through ``SHARED_INPUT``, see
:mod:`costeer.remote.shared_input`; either may hand over to the other) -- and publishes the robot state, SCT status and events. Stop, heartbeat loss and resume are
:class:`~costeer.remote.guard.GuardedRobot`'s.
Motions are planned here, on the robot side, because the motion engine still needs the
simulation's scene (until motion planning without the simulator lands).
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import Bus
from costeer.remote.events import PublishingEventLog, SctStatus
from costeer.remote.guard import GuardedRobot, Shutdown
from costeer.remote.shared_input import LEVELS, RemoteOperatorSource

__all__ = ["RobotSideConfig", "serve_robot"]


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
    from costeer.execution import Arbiter, Automaton, Executor, ExecutorConfig, SafetyLimits
    from costeer.motion.online import OnlinePlanner
    from costeer.sct.export import from_dict
    from costeer.sim import Simulation, build_scene
    from costeer.world import WorldState

    bus = Bus(config.lcm_url)
    status = SctStatus(bus)
    plans: list[t.plan_t] = []
    bus.on("PLAN", lambda msg: plans.append(msg) if msg.approved else None)
    sim = Simulation(build_scene(world), control_rate_hz=min(config.rate_hz, 100.0))
    robot = GuardedRobot(sim.robot(), config.lcm_url,
                         heartbeat_timeout_s=config.heartbeat_timeout_s).start()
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
            status.set(sct_id=plan.plan_id, num_states=len(sct.states), state_index=-1,
                       phase="running", level=level)
            log = PublishingEventLog(bus, status, config.log_path, names)
            # the person at the station is always there to take over; who starts is the level
            person = RemoteOperatorSource(config.lcm_url, plan.plan_id)
            arbiter = Arbiter(person, Automaton(),
                              initial="user" if level == "shared" else "auto")
            sim_robot = sim.robot()
            limits = SafetyLimits.for_robot(sim_robot.description.spec,
                                            world.instance(sim_robot.info.instance).pose)
            ex_config = ExecutorConfig(rate_hz=config.rate_hz, limits=limits,
                                       max_time_s=config.max_time_s)
            try:
                ex = Executor(sct, robot, arbiter, world_state=WorldState.initial(world),
                              log=log, config=ex_config,
                              motion=OnlinePlanner.for_simulation(world, sim))
                robot.armed = True
                result = ex.run()
            finally:
                robot.armed = False
                robot.hold()
                arbiter.close()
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
    for _ in range(3):  # the last status should reach the station even on a lossy link
        status.publish()
        time.sleep(0.2)
    robot.close()
    return results


def _wait_for_plan(robot: GuardedRobot, bus: Bus, status: SctStatus, plans: list,
                   done: set[str], config: RobotSideConfig, t0: float) -> t.plan_t | None:
    """Hold the arm until a new approved plan arrives (and nothing says hold)."""
    t_status = 0.0
    while True:
        wall = time.monotonic()
        robot.idle(0.02)
        bus.poll()
        if robot.shutdown:
            return None
        fresh = [p for p in plans if p.plan_id not in done]
        if fresh and not robot.must_hold():
            return fresh[-1]
        if wall - t_status > 0.5:
            status.publish()
            t_status = wall
        if config.wait_s is not None and wall - t0 > config.wait_s:
            return None
        time.sleep(max(0.0, 0.02 - (time.monotonic() - wall)))
