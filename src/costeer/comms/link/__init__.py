"""The link emulator: a userspace UDP relay with rate, queue, delay, jitter, loss, schedules."""

from costeer.comms.link.direction import WINDOW_S, Direction, DirectionCounters
from costeer.comms.link.emulator import DIRECTIONS, Address, LinkEmulator, parse_address
from costeer.comms.link.params import IP_UDP_OVERHEAD_BYTES, LinkParams
from costeer.comms.link.schedule import (
    DRC_BANDS,
    BandStep,
    Schedule,
    load_schedule,
    parse_schedule,
)

__all__ = [
    "DIRECTIONS",
    "DRC_BANDS",
    "IP_UDP_OVERHEAD_BYTES",
    "WINDOW_S",
    "Address",
    "BandStep",
    "Direction",
    "DirectionCounters",
    "LinkEmulator",
    "LinkParams",
    "Schedule",
    "load_schedule",
    "parse_address",
    "parse_schedule",
]
