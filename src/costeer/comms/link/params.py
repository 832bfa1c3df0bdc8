"""What one direction of an emulated link does to packets: rate, queue, delay, jitter, loss."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from costeer.errors import InputError, format_choices

__all__ = ["IP_UDP_OVERHEAD_BYTES", "LinkParams"]

IP_UDP_OVERHEAD_BYTES = 28
"""IPv4 (20) + UDP (8) header bytes that a router counts against the rate for each datagram."""


@dataclass(frozen=True)
class LinkParams:
    """One direction of a link, as a router with a token bucket and a FIFO would treat it."""

    rate_bps: float | None = None
    """Throughput in bits per second of wire bytes (payload + headers); None: unlimited."""
    delay_s: float = 0.0
    """One-way propagation delay added to every packet."""
    jitter_s: float = 0.0
    """Standard deviation of a normal delay variation (clipped at 0; packets stay in order)."""
    loss: float = 0.0
    """Probability that a packet is lost after it crossed the bottleneck."""
    queue_bytes: int | None = None
    """FIFO size in front of the bottleneck (tail drop); None: 1 s at the rate, as a router."""
    burst_bytes: int = 1600
    """Token bucket depth: how many bytes may leave back to back after an idle time."""
    overhead_bytes: int = IP_UDP_OVERHEAD_BYTES
    """Header bytes counted per datagram on top of its payload."""

    def __post_init__(self) -> None:
        if self.rate_bps is not None and not self.rate_bps > 0:
            raise InputError(f"rate_bps: expected a positive number, got {self.rate_bps}")
        for name in ("delay_s", "jitter_s"):
            if not getattr(self, name) >= 0:
                raise InputError(f"{name}: expected a number >= 0, got {getattr(self, name)}")
        if not 0.0 <= self.loss <= 1.0:  # 1: the link is down
            raise InputError(f"loss: expected a probability in [0, 1], got {self.loss}")
        if self.queue_bytes is not None and self.queue_bytes < 1:
            raise InputError(f"queue_bytes: expected a positive size, got {self.queue_bytes}")
        if self.burst_bytes < 1 or self.overhead_bytes < 0:
            raise InputError("burst_bytes must be >= 1 and overhead_bytes >= 0")

    @property
    def queue_limit_bytes(self) -> float:
        """The FIFO's size in bytes (infinite when neither a size nor a rate is given)."""
        if self.queue_bytes is not None:
            return float(self.queue_bytes)
        if self.rate_bps is None:
            return float("inf")
        return max(self.rate_bps / 8.0, 2.0 * self.burst_bytes)

    def with_changes(self, changes: dict[str, Any], where: str = "link") -> LinkParams:
        """A copy with some fields changed; unknown names are an error that lists the valid."""
        valid = set(self.__dataclass_fields__)
        for key in changes:
            if key not in valid:
                raise InputError(f"{where}: unknown setting {key!r}; "
                                 + format_choices(str(key), valid, "settings"))
        typed: dict[str, Any] = {k: (None if v is None else (int(v) if k in _INTS else float(v)))
                 for k, v in changes.items()}
        return replace(self, **typed)


_INTS = {"queue_bytes", "burst_bytes", "overhead_bytes"}
