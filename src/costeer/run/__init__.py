"""One composition of a run, shared by every application that executes an SCT.

- :class:`RunSetup` -- how a run is composed, as a frozen value: autonomy and schedule, the
  simulated user, tick rate and time limit, real-time pacing, recovery, planned motions,
  perception.
- :func:`build_executor` -- the executor of one SCT in a simulation from a setup: the
  arbiter, the robot's workspace limit, the configuration, the recovery
  (:func:`sim_recovery`) and the motion planner (:func:`motion_planner`). The operator
  station (a stop relay, the browser's source, a kept planner) and the robot-side process
  (a guarded robot, a publishing log) call it with their own robot, source and log.
- :func:`run_task` -- a whole run in a fresh simulation (plan, perceive, execute, check the
  physics), as ``costeer run`` and the benchmarks do; it raises :class:`NoPlan` without a
  plan and returns a :class:`RunReport`.
- :func:`run_humanoid_task` -- the same for a world whose robot is a humanoid (its SCT runs
  on :mod:`costeer.humanoid.task`, not the arms' executor).

This package sits above ``execution``, ``motion``, ``sim`` and ``pipeline``, and below the
applications (``cli``, ``ui``, ``remote``, ``benchmarks``); it imports the simulator and the
motion engine only when a run is built.
"""

from costeer.run.compose import (
    build_executor,
    motion_planner,
    safety_limits,
    sim_estimate,
    sim_recovery,
)
from costeer.run.humanoid import HumanoidRunReport, humanoid_robot_of, run_humanoid_task
from costeer.run.setup import (
    AUTONOMY,
    Autonomy,
    Device,
    RunSetup,
    check_schedule,
    default_schedule,
)
from costeer.run.task import NoPlan, RunReport, run_task

__all__ = [
    "AUTONOMY",
    "Autonomy",
    "Device",
    "HumanoidRunReport",
    "NoPlan",
    "RunReport",
    "RunSetup",
    "build_executor",
    "check_schedule",
    "default_schedule",
    "humanoid_robot_of",
    "motion_planner",
    "run_humanoid_task",
    "run_task",
    "safety_limits",
    "sim_estimate",
    "sim_recovery",
]
