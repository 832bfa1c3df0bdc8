"""What the running state asks of the person at the keyboard, as one line of the status panel.

The 3-D view from one camera hides depth: whether the hand is 2 cm in front of the button or
behind it is hard to see. The guide line says it in the keys of :mod:`costeer.ui.input`:
which key to hold and how far there is still to go along it, e.g.
``Next (#3 reach_position, t 12.3 s): hold W 3.1 cm, D 0.4 cm, R 1.2 cm`` (``t``: the robot
clock of the tick it describes, as in the event log). It is computed from the
executor's :class:`~costeer.execution.observation.Observation` (the one the browser's command
source receives every tick) with the same goal the Automaton steers to
(:func:`costeer.execution.sources.guidance.goal_of`):

- ``reach_position``: the goal minus the *measured* position of the actuated frame (the
  transitions check measured values), in the user's frame, per axis;
- ``local_axis_motion``: what the displacement transition still needs, measured from the
  measured entry pose as the transition does, plus :data:`AXIS_MARGIN_M`, along the motion
  axis (only that component moves the robot);
- a force transition: the keys towards the push goal and ``until 4 N (now 1.2 N)``;
- ``reach_full_pose``: ``hold Space`` (``go``) and the distance still to go;
- ``move_fingers``: nothing to press.

The browser tests read this line to decide which key to hold, as a person would.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from costeer.execution.mappings import Axis1D, CoupledRotation, NoMotion, PathStartStop
from costeer.execution.observation import Observation
from costeer.execution.sources.guidance import goal_of
from costeer.geometry import Pose

__all__ = ["AXIS_KEYS", "SHOWN_M", "Guide", "guide"]

AXIS_KEYS = (("W", "S"), ("A", "D"), ("R", "F"))
"""(positive, negative) key per axis of the user's frame: +X ahead, +Y left, +Z up."""
SHOWN_M = 0.001
"""Components shorter than this are not shown (below what a key tap can correct) [m]."""
AXIS_MARGIN_M = 0.003
"""A 1-D motion is shown as done only this far past its threshold (no stall just short)."""


@dataclass(frozen=True)
class Guide:
    """The guide for one observation."""

    state: int
    """SCT state index."""
    operation: str
    time_s: float
    """Robot clock of the observation [s]."""
    keys: tuple[tuple[str, float], ...]
    """(key, distance to go along it [m]) for the translation keys that help, largest first."""
    hold: str | None = None
    """A command key to hold instead (``Space`` along a path), or None."""
    to_go_m: float = 0.0
    """Distance still to go [m] (along the path for ``Space``)."""
    force_n: tuple[float, float] | None = None
    """(now, needed) force along the push axis [N] for a force transition."""
    automaton: bool = False
    """The Automaton steers this state (a key or M takes back)."""

    def text(self) -> str:
        """The status-panel line (markdown-safe: letters, digits and punctuation only)."""
        head = f"Next (#{self.state} {self.operation}, t {self.time_s:.1f} s):"
        if self.automaton:
            return f"{head} the Automaton steers; M or a held key takes back"
        if self.hold is not None:
            return f"{head} hold {self.hold} to follow the path, {self.to_go_m * 100:.1f} cm to go"
        if not self.keys and self.force_n is None:
            if self.operation == "move_fingers":
                return f"{head} the fingers move, nothing to press"
            return f"{head} hold still, at the goal"
        parts = ", ".join(f"{k} {d * 100:.1f} cm" for k, d in self.keys)
        out = f"{head} hold {parts}" if parts else f"{head} keep pushing"
        if self.force_n is not None:
            out += f" until {self.force_n[1]:.0f} N (now {self.force_n[0]:.1f} N)"
        return out


def guide(obs: Observation, T_w_entry_measured: Pose | None = None) -> Guide:
    """The guide for ``obs``; ``T_w_entry_measured``: the measured pose at state entry."""
    state = obs.state
    base = functools.partial(Guide, state=state.index, operation=state.operation,
                             time_s=obs.time_s, automaton=obs.steering == "auto")
    mapping = obs.mapping
    if isinstance(mapping, NoMotion | CoupledRotation):
        return base(keys=())
    goal = goal_of(obs)
    if isinstance(mapping, PathStartStop):
        d = float(np.linalg.norm(obs.T_w_target.translation_m - obs.T_w_measured.translation_m))
        return base(keys=(), hold="Space", to_go_m=d)
    here = obs.T_w_measured.translation_m
    error_w = goal.point_m - here
    if isinstance(mapping, Axis1D):
        a = mapping.direction_w(obs.context())
        entry = (T_w_entry_measured or obs.T_w_entry).translation_m
        need = float(state.transition.threshold or 0.0) + AXIS_MARGIN_M
        error_w = a * max(0.0, need - float((here - entry) @ a))
    error_u = np.asarray(obs.R_w_input).T @ error_w
    keys = [(AXIS_KEYS[i][0 if e > 0 else 1], abs(float(e))) for i, e in enumerate(error_u)
            if abs(e) >= SHOWN_M]
    keys.sort(key=lambda kd: -kd[1])
    force = None
    tr = state.transition
    if tr.force is not None:
        force = (float(obs.force_n or 0.0), float(tr.force.value_n))
    return base(keys=tuple(keys), force_n=force)
