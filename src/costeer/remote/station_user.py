"""The simulated person at the station: steering by what the station's screen shows.

:class:`StationUser` rebuilds, from the station's own copy of the approved SCT and the
latest ``SCT_GUIDANCE`` (the running state's poses, delayed by the link and decimated by the
shaper), the :class:`~costeer.execution.observation.Observation` a person at the station
sees, hands it to the seeded :class:`~costeer.execution.sources.simulated_user.SimulatedUser`
(the same person model as ``costeer run --mode shared``), and returns the ``shared_input_t``
to publish, stamped when it was "read". The loop is closed through the link: whatever the
person does, they do it on what they saw one link delay (and one decimation period) ago.
"""

from __future__ import annotations

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.execution.mappings import make_mapping
from costeer.execution.observation import Observation
from costeer.execution.sources.simulated_user import SimulatedUser
from costeer.remote.shared_input import input_msg, pose_from_msg
from costeer.sct import SCT

__all__ = ["StationUser", "observation_from_guidance"]


def observation_from_guidance(sct: SCT, msg: t.sct_guidance_t, dt_s: float = 0.01
                              ) -> Observation | None:
    """What the station shows of the running state, as a command source's observation."""
    if not 0 <= msg.state_index < len(sct.states):
        return None
    state = sct.states[msg.state_index]
    spec = state.mapping
    mapping = make_mapping(spec.kind, spec.axis, {
        "max_speed_m_s": spec.speed_mps, "max_rate_rad_s": spec.angular_speed_radps,
        **dict(getattr(spec, "params", {}) or {})})
    return Observation(
        time_s=msg.sim_time_s, tick=0, state=state, state_time_s=msg.state_time_s,
        mapping=mapping, T_w_actuated=pose_from_msg(msg.T_world_actuated),
        T_w_measured=pose_from_msg(msg.T_world_measured),
        T_w_target=pose_from_msg(msg.T_world_target),
        T_w_entry=pose_from_msg(msg.T_world_entry), dt_s=dt_s,
        force_n=msg.force_n if msg.has_force else None,
        T_w_entry_measured=pose_from_msg(msg.T_world_entry_measured),
        steering=msg.steering or "user")


class StationUser:
    """A seeded simulated person steering from the station (see the module docstring)."""

    def __init__(self, sct: SCT, sct_id: str, seed: int = 0):
        self.sct, self.sct_id = sct, sct_id
        self.person = SimulatedUser(seed)
        self.guidance: t.sct_guidance_t | None = None
        self._state: int | None = None
        self._seq = 0

    def on_guidance(self, msg: t.sct_guidance_t) -> None:
        if msg.sct_id != self.sct_id:
            return
        if self.guidance is None or msg.utime >= self.guidance.utime:
            self.guidance = msg

    def sample(self) -> t.shared_input_t | None:
        """The person's input now, from the latest guidance (None before any arrived)."""
        msg = self.guidance
        obs = observation_from_guidance(self.sct, msg) if msg is not None else None
        if obs is None:
            return None
        if obs.state.index != self._state:
            self._state = obs.state.index
            self.person.state_entered(obs)
        command = self.person.command(obs)
        self._seq += 1
        return input_msg(command.axes, command.buttons, obs.state.index, self._seq - 1)
