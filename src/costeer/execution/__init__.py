"""Execution of SCTs: the tick loop, command sources, arbitration, monitors, event log.

The executor (:class:`Executor`) drives a :class:`costeer.robot.Robot` through an SCT in
shared control (a person's source), supervised autonomy (the :class:`Automaton`) or any
mix, switching at any tick (:class:`Arbiter`). It never imports the simulator.
"""

from costeer.execution.command import BUTTONS, Command, Shaping
from costeer.execution.executor import ExecutionResult, Executor, ExecutorConfig, Failure
from costeer.execution.log import EventLog
from costeer.execution.mappings import InputMapping, make_mapping
from costeer.execution.monitors import (
    Fault,
    SafetyLimits,
)
from costeer.execution.observation import Observation
from costeer.execution.recovery import MOTION_FAULTS, CallbackRecovery, Recovery
from costeer.execution.sources import (
    Arbiter,
    Automaton,
    CommandSource,
    KeyboardSource,
    ScheduleEntry,
    ScriptedSource,
    ScriptStep,
    SimulatedUser,
    UserModel,
    parse_schedule,
)

__all__ = [
    "BUTTONS",
    "MOTION_FAULTS",
    "Arbiter",
    "Automaton",
    "CallbackRecovery",
    "Command",
    "CommandSource",
    "EventLog",
    "ExecutionResult",
    "Executor",
    "ExecutorConfig",
    "Failure",
    "Fault",
    "InputMapping",
    "KeyboardSource",
    "Observation",
    "Recovery",
    "SafetyLimits",
    "ScheduleEntry",
    "ScriptStep",
    "ScriptedSource",
    "Shaping",
    "SimulatedUser",
    "UserModel",
    "make_mapping",
    "parse_schedule",
]
