"""The shaper's configuration file: the link's bands and, per channel, how it crosses.

Both endpoints read the same file: channel ids on the wire are positions in ``channels``, and
a checksum of the channel list in every packet makes a mismatch an error, not garbage.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

from costeer.errors import InputError, SourceLocation, format_choices, read_source

__all__ = ["MODES", "Band", "ChannelConfig", "ShaperConfig", "default_shaper_config",
           "load_shaper_config", "parse_shaper_config"]

MODES = ("always", "decimate", "latest", "on_request")
CODINGS = ("none", "zstd", "lzma")
SIDES = ("robot", "station")
_DEFAULT_QUEUE = {"always": 16, "decimate": 1, "latest": 1, "on_request": 1}


@dataclass(frozen=True)
class Band:
    """One row of the latency -> throughput table."""

    name: str
    latency_s: float
    """One-way latency that identifies the band."""
    rate_bps: float
    """What the shaper sends at in this band (below the link's rate: headroom for bursts)."""


@dataclass(frozen=True)
class ChannelConfig:
    """How one LCM channel crosses the link."""

    name: str
    source: Literal["robot", "station"]
    """The side whose LCM network publishes it; the other side's shaper republishes it."""
    mode: str = "always"
    """always, decimate (to ``hz``), latest (only the newest waits) or on_request."""
    hz: float | None = None
    priority: int = 1
    """0..7, higher first; a slot always goes to the highest priority with data."""
    queue: int = 16
    """Messages that may wait (the oldest is dropped when a new one comes)."""
    coding: str = "none"
    level: int | None = None
    """Compression level (zstd 1..22, default 3; lzma 0..9, default 6)."""
    fec: bool = False
    """Forward error correction: parity fragments so that a lost datagram loses nothing."""


@dataclass(frozen=True)
class ShaperConfig:
    """The whole file."""

    channels: tuple[ChannelConfig, ...]
    bands: tuple[Band, ...]
    target_bps: float = 95_000.0
    """The fallback rate: at the start, and 60 s after the last change (the DRC's)."""
    fragment_bytes: int = 1000
    """Largest payload of one datagram (the header comes on top)."""
    expected_loss: float = 0.05
    """FEC sends ceil(k / (1 - expected_loss)) fragments for k data fragments."""
    min_fragments: int = 3
    """A protected message is split into at least this many fragments (as the DRC did)."""
    disallow_change_s: float = 10.0
    fallback_s: float = 60.0
    keepalive_s: float = 0.5
    """Send a small timing packet when nothing else went out for this long."""

    @property
    def checksum(self) -> int:
        """One byte that both endpoints must agree on (channel names, sides, order)."""
        text = ";".join(f"{c.name}:{c.source}" for c in self.channels)
        return zlib.crc32(text.encode()) & 0xFF

    def channel_id(self, name: str) -> int:
        for i, c in enumerate(self.channels):
            if c.name == name:
                return i
        raise InputError(f"unknown channel {name!r}; "
                         + format_choices(name, [c.name for c in self.channels], "channels"))

    def unshaped(self) -> ShaperConfig:
        """The same channels bridged plainly: every message as it comes, uncoded, unprotected
        (the baseline that shows what the shaping does)."""
        plain = tuple(replace(c, mode="always", hz=None, queue=10_000, coding="none", fec=False)
                      for c in self.channels)
        return replace(self, channels=plain)

    def outgoing(self, side: str) -> list[ChannelConfig]:
        return [c for c in self.channels if c.source == side]


_TOP = {"channels", "bands", "target_bps", "fragment_bytes", "expected_loss", "min_fragments",
        "disallow_change_s", "fallback_s", "keepalive_s"}
_CHANNEL = {"from", "mode", "hz", "priority", "queue", "coding", "level", "fec"}


def default_shaper_config() -> Path:
    """The shipped configuration: every channel of :data:`costeer.comms.CHANNELS`."""
    from costeer.resources import library_dir

    return library_dir() / "remote" / "shaper.yaml"


def load_shaper_config(path: str | Path) -> ShaperConfig:
    """Read and validate a shaper file; errors name the file, line, column and the key."""
    path = Path(path)
    text = read_source(path, "shaper config", form="YAML text")
    return parse_shaper_config(text, str(path))


def parse_shaper_config(text: str, source: str = "<string>") -> ShaperConfig:
    from costeer.world.load import load_yaml

    data, marks = load_yaml(text, source)

    def fail(message: str, *path: Any) -> InputError:
        return InputError(message, SourceLocation.of(source, *marks.get(tuple(path))))

    def keys(mapping: dict, valid: set[str], *path: Any) -> None:
        for key in mapping:
            if key not in valid:
                raise fail(f"unknown key {key!r}; " + format_choices(str(key), valid, "keys"),
                           *path, key, "__key__")

    def number(value: Any, what: str, *path: Any, lo: float = 0.0, integer: bool = False) -> Any:
        ok = isinstance(value, int | float) and not isinstance(value, bool) and value >= lo
        if not ok or (integer and not isinstance(value, int)):
            kind = "an integer" if integer else "a number"
            raise fail(f"{what}: expected {kind} >= {lo:g}, got {value!r}", *path)
        return value

    if not isinstance(data, dict):
        raise fail("a shaper file is a mapping with keys channels, bands, target_bps, ...")
    keys(data, _TOP)
    top: dict[str, Any] = {}
    for key in _TOP - {"channels", "bands"}:
        if key in data:
            integer = key in ("fragment_bytes", "min_fragments")
            top[key] = number(data[key], key, key, lo=1 if integer else 0, integer=integer)
    if top.get("expected_loss", 0.0) >= 0.5:
        raise fail("expected_loss: expected a probability below 0.5", "expected_loss")
    if not 64 <= top.get("fragment_bytes", 1000) <= 8000:
        raise fail("fragment_bytes: expected 64..8000 (a datagram below the MTU is best)",
                   "fragment_bytes")

    bands = []
    for i, b in enumerate(data.get("bands") or []):
        if not isinstance(b, dict) or not {"name", "latency_s", "rate_bps"} <= set(b):
            raise fail("a band is {name: NAME, latency_s: SECONDS, rate_bps: BITS}", "bands", i)
        keys(b, {"name", "latency_s", "rate_bps"}, "bands", i)
        bands.append(Band(str(b["name"]), float(number(b["latency_s"], "latency_s", "bands", i)),
                          float(number(b["rate_bps"], "rate_bps", "bands", i, lo=1))))

    channels = []
    raw = data.get("channels")
    if not isinstance(raw, dict) or not raw:
        raise fail("channels: expected a mapping CHANNEL: {from: robot|station, ...}",
                   "channels")
    if len(raw) > 255:
        raise fail("channels: at most 255 channels", "channels")
    for name, c in raw.items():
        where = ("channels", name)
        if not isinstance(c, dict):
            raise fail(f"channel {name}: expected a mapping with 'from'", *where)
        keys(c, _CHANNEL, *where)
        side = c.get("from")
        if side not in SIDES:
            raise fail(f"channel {name}: 'from' must be one of {', '.join(SIDES)}",
                       *where, "from")
        mode = c.get("mode", "always")
        if mode not in MODES:
            raise fail(f"channel {name}: unknown mode {mode!r}; "
                       + format_choices(str(mode), MODES, "modes"), *where, "mode")
        hz = c.get("hz")
        if (mode == "decimate") != (hz is not None):
            raise fail(f"channel {name}: 'hz' goes with mode decimate (and only with it)",
                       *where)
        if hz is not None:
            hz = float(number(hz, "hz", *where, "hz", lo=1e-3))
        coding = c.get("coding", "none")
        if coding not in CODINGS:
            raise fail(f"channel {name}: unknown coding {coding!r}; "
                       + format_choices(str(coding), CODINGS, "codings"), *where, "coding")
        priority = number(c.get("priority", 1), "priority", *where, "priority", integer=True)
        if priority > 7:
            raise fail("priority: expected 0..7", *where, "priority")
        queue = number(c.get("queue", _DEFAULT_QUEUE[mode]), "queue", *where, "queue", lo=1,
                       integer=True)
        level = c.get("level")
        if level is not None:
            level = number(level, "level", *where, "level", integer=True)
        fec = c.get("fec", False)
        if not isinstance(fec, bool):
            raise fail("fec: expected true or false", *where, "fec")
        channels.append(ChannelConfig(str(name), side, mode, hz, priority, queue, coding,
                                      level, fec))
    return ShaperConfig(tuple(channels), tuple(sorted(bands, key=lambda b: b.latency_s)), **top)
