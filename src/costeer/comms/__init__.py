"""Remote operation: LCM message types, the link emulator and the network shaper.

Nothing here imports ``lcm`` at import time: the bus is opened where a process uses it.
"""

from costeer.comms.channels import CHANNELS, DEFAULT_LCM_URLS, Channel, decode, message_type
from costeer.comms.link import DRC_BANDS, LinkEmulator, LinkParams, Schedule

__all__ = [
    "CHANNELS",
    "DEFAULT_LCM_URLS",
    "DRC_BANDS",
    "Channel",
    "LinkEmulator",
    "LinkParams",
    "Schedule",
    "decode",
    "message_type",
]
