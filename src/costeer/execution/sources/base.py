"""The command-source interface: one method, ``command(observation)``.

A source returns a :class:`~costeer.execution.command.Command` (stamped with the time it was
produced) or None when it has nothing new this tick. People's sources (a device, the
simulated user) are marked ``is_person``: the executor holds the robot still when a person's
last command is older than the staleness limit.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

from costeer.execution.command import Command
from costeer.execution.observation import Observation

__all__ = ["CommandSource"]


class CommandSource(ABC):
    """Produces commands in the shared command space."""

    name: str = "source"
    """Short name for the event log (``auto``, ``user``, ``script``, ``keyboard``)."""
    is_person: bool = False
    """Whether a person produces the commands (freshness is then watched)."""

    @abstractmethod
    def command(self, obs: Observation) -> Command | None:
        """The command for this tick, or None when nothing new was produced."""

    def state_entered(self, obs: Observation) -> None:
        """Called when the executor enters a state (sources may reset per-state memory)."""
        return None

    def close(self) -> None:
        """Release devices (terminals, sockets)."""
        return None
