"""How a run is composed, as one frozen value: who steers, the executor's pace and limits,
whether failed states are recovered and point-to-point motions planned.

``costeer run``, the operator station, the benchmarks and the robot-side process build their
executors from a :class:`RunSetup` (:func:`costeer.run.build_executor`), so that a run in
any of them has the same arbiter, workspace limit, recovery and motion planner.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

from costeer.errors import InputError
from costeer.execution import ExecutorConfig, SafetyLimits, ScheduleEntry, UserModel

if TYPE_CHECKING:
    from costeer.sct import SCT

__all__ = ["AUTONOMY", "Autonomy", "Device", "RunSetup", "check_schedule", "default_schedule"]

Autonomy = Literal["shared", "auto", "mixed"]
AUTONOMY: tuple[Autonomy, ...] = ("shared", "auto", "mixed")
"""Shared control (a person steers), supervised autonomy (the Automaton steers), or both
on a schedule."""
Device = Literal["sim", "keyboard"]
"""The person's device when :func:`costeer.run.run_task` makes the user source."""


@dataclass(frozen=True)
class RunSetup:
    """How one run is composed (the world, the CATs and the robot are given beside it)."""

    autonomy: Autonomy = "auto"
    """Who steers first: the Automaton (``auto``) or the person (``shared``, ``mixed``)."""
    schedule: tuple[ScheduleEntry, ...] | None = None
    """Mixed autonomy: the SCT states the Automaton steers (None: :func:`default_schedule`)."""
    device: Device = "sim"
    """The person :func:`~costeer.run.run_task` puts in charge: the simulated user or the
    keyboard (the station and the robot side pass their own source instead)."""
    seed: int = 0
    """Seed of the simulated user and of perception's priors."""
    user_model: UserModel | None = None
    """The simulated user's parameters (None: its defaults)."""
    rate_hz: float = 100.0
    """Executor tick rate [Hz]; the simulation's controllers run at most at 100 Hz."""
    max_time_s: float | None = 600.0
    """Stop with a fault after this much robot time [s] (None: only state timeouts)."""
    realtime: bool = False
    """Pace ticks to the wall clock (a person at a real device)."""
    recover: bool = True
    """Replan a failed state from the facts read back from the scene."""
    plan_motions: bool = True
    """Plan point-to-point motions at the states' entry (False: the Cartesian controller)."""
    perceive: bool = False
    """:func:`~costeer.run.run_task`: start from perturbed priors and fit the objects the
    plan needs from the head camera (:mod:`costeer.perception.perceive`)."""
    settle_s: float = 1.5
    """:func:`~costeer.run.run_task`: physics time after the run before the physics check
    [s] (a released door swings open)."""

    @property
    def initial_source(self) -> str:
        """The arbiter's first source: ``auto`` (the Automaton) or ``user``."""
        return "auto" if self.autonomy == "auto" else "user"

    @property
    def needs_person(self) -> bool:
        """Whether a person's source takes part (shared and mixed autonomy)."""
        return self.autonomy in ("shared", "mixed")

    def schedule_for(self, sct: SCT) -> tuple[ScheduleEntry, ...]:
        """The arbiter's schedule for ``sct``: empty unless mixed; checked against its states."""
        if self.autonomy != "mixed":
            return ()
        schedule = self.schedule if self.schedule is not None else default_schedule(sct)
        check_schedule(schedule, len(sct.states))
        return schedule

    def config(self, limits: SafetyLimits) -> ExecutorConfig:
        """The executor's configuration with the robot's safety ``limits``."""
        return ExecutorConfig(rate_hz=self.rate_hz, limits=limits, max_time_s=self.max_time_s,
                              realtime=self.realtime)

    @property
    def control_rate_hz(self) -> float:
        """The rate the simulation's Cartesian controllers run at [Hz]."""
        return min(self.rate_hz, 100.0)


def default_schedule(sct: SCT) -> tuple[ScheduleEntry, ...]:
    """Mixed autonomy: in every CAT the person steers the first block, the Automaton the rest."""
    out = []
    for action_index in sorted({b.action_index for b in sct.blocks}):
        blocks = [b for b in sct.blocks if b.action_index == action_index]
        if len(blocks) > 1:
            out.append(ScheduleEntry(blocks[1].first, blocks[-1].last, "auto"))
    return tuple(out)


def check_schedule(schedule: Sequence[ScheduleEntry], n_states: int) -> None:
    """A schedule (``--auto-states``) names states of the planned SCT (0 .. n-1)."""
    for entry in schedule:
        if entry.first < 0 or entry.last >= n_states:
            raise InputError(f"--auto-states {entry.first}-{entry.last}: the SCT has "
                             f"{n_states} states (0-{n_states - 1})")
