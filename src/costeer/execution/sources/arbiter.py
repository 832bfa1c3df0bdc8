"""The arbiter: which source steers, and when control changes hands.

Two sources take part: a person's (``user``: a device, the simulated user or a script) and
the Automaton (``auto``). A switch may happen at any tick:

- *buttons* of the person's source: ``autonomy`` hands over to the Automaton, ``manual``
  takes control back;
- *the stick*: while the Automaton steers, a deflection beyond ``takeover_stick`` is the
  person taking over (as on EDAN: grab the joystick and you are in control);
- *a schedule*: on entering a state, the source scheduled for it takes over ("autonomy from
  state 3 to state 5"); states outside every range go back to the ``default`` source.

The person's source is polled every tick, also while the Automaton steers, so that a button
or a takeover is seen at once.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from costeer.errors import InputError
from costeer.execution.command import Command
from costeer.execution.observation import Observation
from costeer.execution.sources.base import CommandSource

__all__ = ["Arbiter", "Choice", "ScheduleEntry", "parse_schedule"]

USER, AUTO = "user", "auto"


@dataclass(frozen=True)
class ScheduleEntry:
    """States ``first..last`` (inclusive, SCT indices) are steered by ``source``."""

    first: int
    last: int
    source: str = AUTO


def parse_schedule(text: str) -> tuple[ScheduleEntry, ...]:
    """``"3-5,8"`` -> autonomy for states 3 to 5 and state 8 (a CLI helper)."""
    out = []
    for part in filter(None, (p.strip() for p in text.split(","))):
        try:
            lo, _, hi = part.partition("-")
            first, last = int(lo), int(hi or lo)
        except ValueError:
            raise InputError(f"bad autonomy schedule {part!r}: write ranges like 3-5,8") from None
        if last < first:
            raise InputError(f"bad autonomy schedule {part!r}: {last} < {first}")
        out.append(ScheduleEntry(first, last, AUTO))
    return tuple(out)


@dataclass(frozen=True)
class Choice:
    """The arbiter's decision for one tick."""

    command: Command | None
    """The active source's command (None when it produced nothing)."""
    source: CommandSource
    """The active source."""
    switched_from: str | None = None
    """Name of the previous source when control changed hands this tick."""
    reason: str = ""
    """Why control changed hands: ``button:autonomy``, ``stick``, ``schedule`` ..."""


class Arbiter:
    """Chooses between a person's source and the Automaton at every tick."""

    def __init__(self, user: CommandSource | None, auto: CommandSource | None,
                 initial: str = USER, schedule: Sequence[ScheduleEntry] = (),
                 default: str | None = None, takeover_stick: float = 0.5):
        self.sources = {k: v for k, v in ((USER, user), (AUTO, auto)) if v is not None}
        if not self.sources:
            raise InputError("the arbiter needs at least one command source")
        if initial not in self.sources:
            initial = next(iter(self.sources))
        self.active = initial
        self.default = default or initial
        self.schedule = tuple(schedule)
        self.takeover_stick = takeover_stick
        self._last_state: int | None = None
        self.switches = 0

    def scheduled(self, state_index: int) -> str:
        for entry in self.schedule:
            if entry.first <= state_index <= entry.last:
                return entry.source
        return self.default

    def _switch(self, to: str, reason: str) -> tuple[str | None, str]:
        if to == self.active or to not in self.sources:
            return None, ""
        previous, self.active = self.active, to
        self.switches += 1
        return previous, reason

    def choose(self, obs: Observation) -> Choice:
        """Poll the sources, apply switches, return the active command."""
        switched: str | None = None
        reason = ""
        if self.schedule and obs.state.index != self._last_state:
            before = None if self._last_state is None else self.scheduled(self._last_state)
            now = self.scheduled(obs.state.index)
            if now != before:
                switched, reason = self._switch(now, "schedule")
        self._last_state = obs.state.index
        obs = replace(obs, steering=self.active)
        user = self.sources.get(USER)
        user_cmd = user.command(obs) if user is not None else None
        if user_cmd is not None:
            if self.active == USER and user_cmd.pressed("autonomy"):
                switched, reason = self._switch(AUTO, "button:autonomy")
            elif self.active == AUTO:
                if user_cmd.pressed("manual"):
                    switched, reason = self._switch(USER, "button:manual")
                elif float(np.max(np.abs(user_cmd.axes))) > self.takeover_stick:
                    switched, reason = self._switch(USER, "stick")
        if self.active == USER:
            command = user_cmd
        else:
            command = self.sources[AUTO].command(obs)
        return Choice(command, self.sources[self.active], switched, reason)

    def state_entered(self, obs: Observation) -> None:
        for source in self.sources.values():
            source.state_entered(obs)

    def close(self) -> None:
        for source in self.sources.values():
            source.close()
