"""The Automaton: supervised autonomy in the person's own command space.

It emits, each tick, the joystick command that drives the current state to its transition
(:mod:`costeer.execution.sources.guidance`). Because it speaks the same normalised commands
as a person, through the same input mapping and constraints, a hand-over in either
direction changes nothing but who is steering.
"""

from __future__ import annotations

from costeer.execution.command import Command
from costeer.execution.observation import Observation
from costeer.execution.sources.base import CommandSource
from costeer.execution.sources.guidance import goal_of, steer

__all__ = ["Automaton"]


class Automaton(CommandSource):
    """Deterministic, exact steering towards each state's goal."""

    name = "auto"
    is_person = False

    def command(self, obs: Observation) -> Command:
        return steer(obs, goal_of(obs), obs.time_s)
