"""Shared control through the link: the person's input and what their screen shows.

Robot side, :class:`RemoteOperatorSource` is the person's command source of the executor's
arbiter (the Automaton is the other). It takes the latest ``SHARED_INPUT`` from the station
and gives it to the executor stamped with the *robot-time* at which the station read the
device: the station's ``utime`` corrected by the clock offset the robot-side shaper
estimates (``SHAPER_STATS_ROBOT``), so that the executor's own stale-input rule (200 ms,
:class:`~costeer.execution.monitors.SafetyLimits`) holds the arm when input arrives late or
stops arriving, and only in the SCT state the person was shown (input made for a state the
executor has left is not applied in the next). In a state that ends on a force the speed is
capped as the embedded station caps a browser's (:mod:`costeer.ui.source`). The mapping and
the constraint are the executor's as ever: the remote person
steers through the same SCT state as a local one.

While a person steers, the source publishes ``SCT_GUIDANCE`` (the poses of the running state:
set-point, measured, target, entry, force) -- what the station draws as the target overlay and
the guide line, and what :class:`~costeer.remote.station_user.StationUser` perceives.
``OPERATOR_COMMAND`` ``set_level`` and ``take_over`` become the arbiter's one-shot hand-over
buttons (``manual``/``autonomy``), as a local panel's do.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import numpy as np

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.execution.command import Command
from costeer.execution.observation import Observation
from costeer.execution.sources.base import CommandSource
from costeer.execution.sources.guidance import FORCE_APPROACH_SPEED, cap_speed
from costeer.geometry import Pose
from costeer.remote.bus import Bus, now_us

__all__ = ["BUTTON_BITS", "GUIDANCE_HZ", "LEVELS", "RemoteOperatorSource", "buttons_from_bits",
           "buttons_to_bits", "input_msg", "pose_from_msg", "pose_to_msg"]

BUTTON_BITS = {"go": 1, "back": 2, "autonomy": 4, "manual": 8, "stop": 16}
"""``shared_input_t.buttons``: one bit per executor button."""
LEVELS = ("shared", "supervised")
"""Autonomy levels over the link: a person steers (the Automaton on a hand-over) or the
Automaton steers with the operator's approval of the plan."""
GUIDANCE_HZ = 20.0
"""``SCT_GUIDANCE`` is published at most this often (the shaper decimates it further)."""
_ONE_SHOT = frozenset({"autonomy", "manual", "stop"})


def buttons_to_bits(buttons: Any) -> int:
    return sum(BUTTON_BITS[b] for b in set(buttons) & BUTTON_BITS.keys())


def input_msg(axes: Any, buttons: Any, state_index: int, seq: int = 0) -> t.shared_input_t:
    """A person's input as sent on ``SHARED_INPUT``, stamped now (the station's reading time):
    three axes, the buttons as bits, the SCT state the person was shown (-1: none)."""
    msg = t.shared_input_t()
    msg.utime, msg.seq, msg.num_axes = now_us(), seq, 3
    msg.axes = [float(v) for v in axes]
    msg.buttons = buttons_to_bits(buttons)
    msg.state_index = state_index
    return msg


def buttons_from_bits(bits: int) -> frozenset[str]:
    return frozenset(b for b, bit in BUTTON_BITS.items() if bits & bit)


def pose_to_msg(pose: Pose) -> t.pose_t:
    msg = t.pose_t()
    msg.position_m = [float(v) for v in pose.translation_m]
    msg.quat_wxyz = [float(v) for v in pose.quat_wxyz]
    return msg


def pose_from_msg(msg: t.pose_t) -> Pose:
    return Pose.from_xyz_quat(msg.position_m, msg.quat_wxyz)


class RemoteOperatorSource(CommandSource):
    """The station's person, through the link (see the module docstring)."""

    name = "operator"
    is_person = True

    def __init__(self, lcm_url: str, sct_id: str = "", *,
                 clock: Any = time.time):
        self.sct_id = sct_id
        self._clock = clock
        self._lock = threading.Lock()
        self._sample: t.shared_input_t | None = None
        self._latched: set[str] = set()
        self._offset_s = 0.0
        """Station clock minus robot clock, as the robot-side shaper estimates it [s]."""
        self._t_guidance = 0.0
        self.received = 0
        self._pub = Bus(lcm_url)
        self._sub = Bus(lcm_url)
        self._sub.on("SHARED_INPUT", self._on_input)
        self._sub.on("SHAPER_STATS_ROBOT", self._on_stats)
        self._sub.on("OPERATOR_COMMAND", self._on_command)
        self._closed = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="shared-input", daemon=True)
        self._thread.start()

    # -- the link ---------------------------------------------------------------------------
    def _loop(self) -> None:
        while not self._closed.is_set():
            self._sub.poll(0.01)

    def _on_input(self, msg: t.shared_input_t) -> None:
        with self._lock:
            if self._sample is None or msg.utime >= self._sample.utime:
                self._sample = msg
                self._latched |= buttons_from_bits(msg.buttons) & _ONE_SHOT
            self.received += 1

    def _on_stats(self, msg: t.shaper_stats_t) -> None:
        with self._lock:
            self._offset_s = float(msg.clock_offset_s)

    def _on_command(self, msg: t.operator_command_t) -> None:
        if msg.kind == "take_over" or (msg.kind == "set_level" and msg.argument == "shared"):
            self.press("manual")
        elif msg.kind == "set_level" and msg.argument == "supervised":
            self.press("autonomy")

    def press(self, button: str) -> None:
        """A one-shot hand-over button, delivered at the next tick."""
        with self._lock:
            self._latched.add(button)

    def age_s(self) -> float | None:
        """How long ago the station read the device of the latest sample [s] (None: none)."""
        with self._lock:
            if self._sample is None:
                return None
            return self._clock() - (self._sample.utime / 1e6 - self._offset_s)

    # -- the command source -----------------------------------------------------------------
    def command(self, obs: Observation) -> Command | None:
        self._publish_guidance(obs)
        age = self.age_s()
        with self._lock:
            latched, self._latched = frozenset(self._latched), set()
            sample = self._sample
        if sample is None:  # no input yet: only a panel's hand-over button (the stick is
            # stale, so the executor holds while the arbiter still sees the button)
            return Command(np.zeros(3), latched, obs.time_s - 1e3) if latched else None
        if sample.state_index >= 0 and sample.state_index != obs.state.index:
            # made for a state the executor has left: the person has not seen this one yet
            # (a push at a button would go on pushing after the press); hold meanwhile
            return Command(np.zeros(3), latched, obs.time_s - 1e3) if latched else None
        axes = np.asarray(list(sample.axes)[:3] + [0.0] * (3 - min(3, sample.num_axes)))
        buttons = buttons_from_bits(sample.buttons) | latched
        if obs.state.transition.force is not None and obs.steering != "auto":
            axes = cap_speed(axes, float(obs.mapping.shaping.unshape(
                np.array([FORCE_APPROACH_SPEED]))[0]))  # as the embedded station does
        # the executor compares this with its clock: its 200 ms rule holds a late sample
        return Command(axes, buttons, obs.time_s - max(0.0, age or 0.0))

    def _publish_guidance(self, obs: Observation) -> None:
        wall = time.monotonic()
        if obs.steering == "auto" or wall - self._t_guidance < 1.0 / GUIDANCE_HZ:
            return
        self._t_guidance = wall
        msg = t.sct_guidance_t()
        msg.utime, msg.sim_time_s, msg.sct_id = now_us(), float(obs.time_s), self.sct_id
        msg.state_index, msg.state_time_s = obs.state.index, float(obs.state_time_s)
        msg.steering = obs.steering or "user"
        msg.T_world_actuated = pose_to_msg(obs.T_w_actuated)
        msg.T_world_measured = pose_to_msg(obs.T_w_measured)
        msg.T_world_target = pose_to_msg(obs.T_w_target)
        msg.T_world_entry = pose_to_msg(obs.T_w_entry)
        msg.T_world_entry_measured = pose_to_msg(obs.T_w_entry_measured or obs.T_w_entry)
        msg.has_force = obs.force_n is not None
        msg.force_n = float(obs.force_n or 0.0)
        self._pub.publish("SCT_GUIDANCE", msg)

    def close(self) -> None:
        self._closed.set()
        self._thread.join(timeout=2.0)
