"""The LCM channels of the two sides and the message type each carries (one registry)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t

__all__ = ["CHANNELS", "DEFAULT_LCM_URLS", "Channel", "decode", "message_type"]

DEFAULT_LCM_URLS = {
    "robot": "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304",
    "station": "udpm://239.255.76.68:7668?ttl=0&recv_buf_size=4194304",
}
"""Each side's own LCM network: its own multicast group and port, never leaving the host
(``ttl=0``); a 4 MiB receive buffer so that 100 kB messages are not lost."""


@dataclass(frozen=True)
class Channel:
    """A channel name, its message type and the side that publishes it."""

    name: str
    type: Any
    """The generated LCM class (``encode``, ``decode``)."""
    source: str
    """robot or station: where the message is published (the shaper carries it across)."""


CHANNELS: dict[str, Channel] = {c.name: c for c in [
    Channel("ROBOT_STATE", t.robot_state_t, "robot"),
    Channel("SCT_STATUS", t.sct_status_t, "robot"),
    Channel("SCT_EVENT", t.sct_event_t, "robot"),
    Channel("SCT_GUIDANCE", t.sct_guidance_t, "robot"),
    Channel("SCT_PLAN", t.plan_t, "robot"),
    Channel("STOP_ACK", t.stop_ack_t, "robot"),
    Channel("ROBOT_HEARTBEAT", t.heartbeat_t, "robot"),
    Channel("AFFORDANCE_UPDATE", t.affordance_update_t, "robot"),
    Channel("PROCESS_STATUS", t.process_list_t, "robot"),
    Channel("SHAPER_STATS_ROBOT", t.shaper_stats_t, "robot"),
    Channel("CAMERA", t.image_t, "robot"),
    Channel("MOTION_REQUEST", t.motion_request_t, "robot"),
    Channel("OPERATOR_COMMAND", t.operator_command_t, "station"),
    Channel("SHARED_INPUT", t.shared_input_t, "station"),
    Channel("STOP", t.stop_t, "station"),
    Channel("STATION_HEARTBEAT", t.heartbeat_t, "station"),
    Channel("PLAN", t.plan_t, "station"),
    Channel("AFFORDANCE_EDIT", t.affordance_update_t, "station"),
    Channel("PROCESS_COMMAND", t.process_command_t, "station"),
    Channel("SHAPER_STATS_STATION", t.shaper_stats_t, "station"),
]}


def message_type(channel: str) -> Any:
    """The LCM type of a known channel."""
    from costeer.errors import InputError, format_choices

    try:
        return CHANNELS[channel].type
    except KeyError:
        raise InputError(f"unknown channel {channel!r}; "
                         + format_choices(channel, CHANNELS, "channels")) from None


def decode(channel: str, data: bytes) -> Any:
    """Decode one message of a known channel."""
    return message_type(channel).decode(data)
