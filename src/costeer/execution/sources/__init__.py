"""Command sources and their arbiter: the Automaton, a simulated person, scripts, keyboard."""

from costeer.execution.sources.arbiter import Arbiter, Choice, ScheduleEntry, parse_schedule
from costeer.execution.sources.automaton import Automaton
from costeer.execution.sources.base import CommandSource
from costeer.execution.sources.guidance import Goal, goal_of, steer
from costeer.execution.sources.keyboard import KEYMAP, KeyboardSource
from costeer.execution.sources.scripted import ScriptedSource, ScriptStep
from costeer.execution.sources.simulated_user import SimulatedUser, UserModel

__all__ = [
    "KEYMAP",
    "Arbiter",
    "Automaton",
    "Choice",
    "CommandSource",
    "Goal",
    "KeyboardSource",
    "ScheduleEntry",
    "ScriptStep",
    "ScriptedSource",
    "SimulatedUser",
    "UserModel",
    "goal_of",
    "parse_schedule",
    "steer",
]
