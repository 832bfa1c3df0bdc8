"""The network shaper: per-channel policy, priority, coding, FEC, pacing, band detection."""

from costeer.comms.shaper.band import BandDetector, ClockEstimator
from costeer.comms.shaper.config import (
    MODES,
    Band,
    ChannelConfig,
    ShaperConfig,
    default_shaper_config,
    load_shaper_config,
    parse_shaper_config,
)
from costeer.comms.shaper.endpoint import REQUEST_CHANNEL, ShaperEndpoint
from costeer.comms.shaper.header import HEADER_BYTES, Header

__all__ = [
    "HEADER_BYTES",
    "MODES",
    "REQUEST_CHANNEL",
    "Band",
    "BandDetector",
    "ChannelConfig",
    "ClockEstimator",
    "Header",
    "ShaperConfig",
    "ShaperEndpoint",
    "default_shaper_config",
    "load_shaper_config",
    "parse_shaper_config",
]
