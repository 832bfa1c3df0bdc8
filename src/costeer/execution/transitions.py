"""Transition checks: when the running SCT state is done.

Each check reads measured values only (the physics decides, not the set-point). The kinds
follow :class:`costeer.sct.model.TransitionSpec`; a force condition overrides the kind: the
state is left only once the tared force along the target axis reaches its value.

A **press** (a force state whose block asserts facts about the pressed object alone, see
:func:`costeer.execution.effects.pressed_effect`: a button that releases a latch) ends only
once the button is home: the force reached *and* the fingertip no longer advancing along the
push (the button at its stop, or one stiffer than this push), or the force risen to
:data:`PRESS_HOME_FACTOR` times its value (the stop's sharp rise). The force alone ended
presses early: a template's ``open_button_force`` is the spring's force at full stroke and
its latch lets go at 95% of the stroke, so an over-reading of a few tenths of a newton (the
tare taken while the hand still decelerated) stopped the push at 84% with the door latched;
a button stiffer than the world file says (model error) reaches the nominal force at 70%.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from costeer.geometry import Pose
from costeer.sct.model import TransitionSpec

__all__ = ["FINGER_STALL_S", "FINGER_TOLERANCE", "PRESS_HOME_FACTOR", "PRESS_STILL_MPS",
           "PressWatch", "TransitionInputs", "check_transition"]

FINGER_TOLERANCE = 0.002
"""Finger positions within this of their targets count as done [m or rad]."""
FINGER_STALL_S = 0.3
"""Fingers that have not moved for this long are done (they hold an object) [s]: not moved
means they stayed within :data:`FINGER_TOLERANCE` of one position (``finger_still_s``)."""
PRESS_HOME_FACTOR = 1.5
"""A press ends at this multiple of its force even while the fingertip still moves: a
button's stop raises the force by several newtons per tick (measured: 3.8 N to 10 N in one
10 ms tick at the kitchen microwave's stop), so waiting for the fingertip to stop there only
adds force. 1.5 is also the largest press again asks for (+25%, +50%)."""
PRESS_STILL_MPS = 0.005
"""A fingertip advancing slower than this along the push counts as stopped (the button at
its stop) [m/s]; the Automaton pushes at about 25 mm/s."""
PRESS_WINDOW_S = 0.03
"""The fingertip's advance is averaged over this long [s] (three ticks at 100 Hz)."""


@dataclass(frozen=True, eq=False)
class TransitionInputs:
    """Measured values a transition check needs at one tick."""

    T_w_actuated: Pose
    """Measured pose of the actuated frame."""
    T_w_target: Pose
    """Target frame now (frozen at entry for 1-D motions)."""
    T_w_entry: Pose
    """Measured pose of the actuated frame at state entry."""
    fingers: np.ndarray
    finger_target: np.ndarray | None
    finger_still_s: float
    """How long the fingers have stayed within :data:`FINGER_TOLERANCE` of where they last
    came to rest [s] (a creep or a chatter smaller than that is standing still)."""
    state_time_s: float
    force_n: float | None
    """Tared force along the force condition's axis [N]; None without a condition."""
    advance_mps: float | None = None
    """For a press: the measured actuated frame's speed along the push [m/s] (averaged over
    :data:`PRESS_WINDOW_S`); None otherwise, or before the window has filled."""


def check_transition(spec: TransitionSpec, x: TransitionInputs, *,
                     press: bool = False) -> str | None:
    """The cause that ends the state (``"pose_reached"``, ``"force"`` ...), or None.

    ``press``: the state is a press; its force condition also asks that the button be home
    (see the module docstring)."""
    if spec.force is not None:
        value = spec.force.value_n
        if x.force_n is None or x.force_n < value:
            return None
        if not press or x.force_n >= PRESS_HOME_FACTOR * value:
            return "force"
        return "force" if x.advance_mps is not None and x.advance_mps <= PRESS_STILL_MPS \
            else None
    kind = spec.kind
    if kind in ("pose_reached", "position_reached"):
        d_m, d_rad = x.T_w_actuated.distance_to(x.T_w_target)
        if d_m > spec.tolerance_m:
            return None
        if kind == "pose_reached" and d_rad > spec.angle_tolerance_rad:
            return None
        return kind
    if kind == "displacement":
        a = x.T_w_target.axis(spec.axis or "z")
        moved = float((x.T_w_actuated.translation_m - x.T_w_entry.translation_m) @ a)
        return kind if moved >= float(spec.threshold or 0.0) else None
    if kind == "angle_reached":
        turned = x.T_w_entry.distance_to(x.T_w_actuated)[1]
        return kind if turned >= float(spec.threshold or 0.0) else None
    if kind == "fingers_done":
        if x.finger_target is not None and x.fingers.shape == x.finger_target.shape and \
                float(np.max(np.abs(x.fingers - x.finger_target))) <= FINGER_TOLERANCE:
            return kind
        if x.state_time_s >= FINGER_STALL_S and x.finger_still_s >= FINGER_STALL_S:
            return "fingers_stalled"
        return None
    raise ValueError(f"unknown transition kind {kind!r}")


class PressWatch:
    """The speed at which a press's fingertip advances along the push, from measured poses."""

    def __init__(self) -> None:
        self._samples: deque[tuple[float, np.ndarray]] = deque()

    def advance_mps(self, time_s: float, p_w_m: np.ndarray, push_w: np.ndarray) -> float | None:
        """Record the actuated frame's measured position ``p_w_m`` at ``time_s``; its mean
        speed along the unit push direction ``push_w`` over the last
        :data:`PRESS_WINDOW_S`, or None until that much has been seen."""
        self._samples.append((time_s, np.array(p_w_m, dtype=float)))
        while len(self._samples) > 2 and time_s - self._samples[1][0] >= PRESS_WINDOW_S - 1e-9:
            self._samples.popleft()
        t0, p0 = self._samples[0]
        if time_s - t0 < PRESS_WINDOW_S - 1e-9:
            return None
        return float((p_w_m - p0) @ push_w) / (time_s - t0)
