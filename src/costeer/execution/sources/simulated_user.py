"""A seeded model of a person steering a 3-D joystick, for tests and benchmarks.

The model (all randomness from one ``numpy`` generator seeded at construction):

- *perception*: at each state entry the person misjudges the goal by a bias proportional to
  the distance still to go (``perception_rel``), plus a small absolute bias; as the hand
  closes in the relative part shrinks, as it does for people looking at their hand;
- *reaction delay*: the person acts on what they saw ``reaction_delay_s`` ago;
- *gain and saturation*: the stick is proportional to the perceived error
  (``gain_per_m``), at least ``min_push`` while the person still sees an error (a person
  pushes harder when nothing moves), and never longer than ``saturation``;
- *tremor*: Gaussian noise on every axis; *wrong moves*: now and then (``wrong_move_rate_hz``)
  a push in a random direction for ``wrong_move_s``;
- *hands off* while the Automaton steers (after a hand-over the person watches);
- an *update rate* (``rate_hz``): a new command is produced only that often; in between the
  last one stays in force (and keeps its time stamp).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from costeer.execution.command import Command
from costeer.execution.mappings import CoupledRotation, NoMotion, PathStartStop
from costeer.execution.observation import Observation
from costeer.execution.sources.base import CommandSource
from costeer.execution.sources.guidance import goal_of

__all__ = ["SimulatedUser", "UserModel"]


@dataclass(frozen=True)
class UserModel:
    """Parameters of the simulated person (defaults: an experienced, careful user)."""

    reaction_delay_s: float = 0.20
    gain_per_m: float = 12.0
    """Stick fraction per metre of perceived error."""
    min_push: float = 0.25
    """Smallest stick deflection used while an error is still seen (beats the deadband)."""
    stop_radius_m: float = 0.0015
    """The person stops pushing when the perceived error is below this [m]."""
    saturation: float = 0.9
    perception_rel: float = 0.08
    """Standard deviation of the goal-misjudgement, as a fraction of the remaining distance."""
    perception_abs_m: float = 0.0008
    """Standard deviation of the absolute goal bias [m]."""
    tremor: float = 0.03
    wrong_move_rate_hz: float = 0.03
    wrong_move_s: float = 0.3
    rate_hz: float = 50.0


class SimulatedUser(CommandSource):
    """A person model over :class:`Observation` values; same seed, same commands."""

    name = "user"
    is_person = True

    def __init__(self, seed: int = 0, model: UserModel | None = None):
        self.model = model or UserModel()
        self.rng = np.random.default_rng(seed)
        self._seen: deque[tuple[float, np.ndarray, np.ndarray]] = deque()
        self._bias_rel = np.zeros(3)
        self._bias_abs = np.zeros(3)
        self._last: Command | None = None
        self._next_time_s = -np.inf
        self._wrong_until_s = -np.inf
        self._wrong_dir = np.zeros(3)

    def state_entered(self, obs: Observation) -> None:
        m = self.model
        self._bias_rel = self.rng.normal(0.0, m.perception_rel, 3)
        self._bias_abs = self.rng.normal(0.0, m.perception_abs_m, 3)
        self._seen.clear()

    def _perceive(self, obs: Observation) -> tuple[np.ndarray, np.ndarray]:
        """(hand position, perceived goal) as the person saw them ``reaction_delay_s`` ago."""
        goal = goal_of(obs)
        here = obs.T_w_actuated.translation_m
        dist = float(np.linalg.norm(goal.point_m - here))
        perceived = goal.point_m + self._bias_rel * dist + self._bias_abs
        self._seen.append((obs.time_s, here, perceived))
        cutoff = obs.time_s - self.model.reaction_delay_s
        while len(self._seen) > 1 and self._seen[1][0] <= cutoff:
            self._seen.popleft()
        _t, seen_here, seen_goal = self._seen[0]
        return seen_here, seen_goal

    def command(self, obs: Observation) -> Command:
        m = self.model
        here, perceived = self._perceive(obs)
        if obs.steering == "auto":  # handed over: hands off the stick, watching
            self._last = Command(np.zeros(3), frozenset(), obs.time_s)
            return self._last
        if self._last is not None and obs.time_s < self._next_time_s:
            return self._last
        self._next_time_s = obs.time_s + 1.0 / m.rate_hz
        stick, buttons = self._intent(obs, here, perceived)
        start_wrong = self.rng.random() < m.wrong_move_rate_hz / m.rate_hz
        if obs.time_s >= self._wrong_until_s and start_wrong:
            d = self.rng.normal(size=3)
            self._wrong_dir = 0.6 * d / np.linalg.norm(d)
            self._wrong_until_s = obs.time_s + m.wrong_move_s
        if obs.time_s < self._wrong_until_s:
            stick = self._wrong_dir
            buttons = frozenset()
        stick = stick + self.rng.normal(0.0, m.tremor, 3)
        self._last = Command(obs.R_w_input.T @ stick, buttons, obs.time_s)
        return self._last

    def _intent(self, obs: Observation, here: np.ndarray,
                perceived: np.ndarray) -> tuple[np.ndarray, frozenset[str]]:
        m = self.model
        mapping = obs.mapping
        if isinstance(mapping, NoMotion):
            return np.zeros(3), frozenset()
        if isinstance(mapping, CoupledRotation):
            return obs.T_w_target.axis(mapping.input_axis) * m.saturation, frozenset()
        error = perceived - here
        if isinstance(mapping, PathStartStop):
            n = float(np.linalg.norm(error))
            if n < 1e-4:
                return np.zeros(3), frozenset({"go"})
            return error / n * m.saturation, frozenset()
        goal = goal_of(obs)
        if not goal.pushing and float(np.linalg.norm(error)) < m.stop_radius_m:
            return np.zeros(3), frozenset()
        stick = error * m.gain_per_m
        n = float(np.linalg.norm(stick))
        if n < m.min_push and n > 0:
            stick *= m.min_push / n
        if n > m.saturation:
            stick *= m.saturation / n
        return stick, frozenset()
