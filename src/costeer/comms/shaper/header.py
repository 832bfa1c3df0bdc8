"""The shaper's datagram header (22 bytes, network byte order).

====  =====  ===============================================================================
byte  size   field
====  =====  ===============================================================================
0     1      version (high 4 bits, 1) and kind (low 4 bits: 0 data, 1 keepalive, 2 request)
1     1      configuration checksum (both endpoints must read the same channel list)
2     1      channel id (its position in the configuration)
3     2      message number, per channel, modulo 65,536
5     1      fragment index
6     1      k: fragments needed to rebuild the message
7     1      n: fragments sent (n > k: forward error correction)
8     4      coded message size in bytes
12    4      send time: the sender's clock in microseconds modulo 2^32
16    4      echo: the send time of the last datagram received from the peer
20    2      hold: time from receiving that datagram to sending this one, 0.1 ms (0xFFFF: none)
====  =====  ===============================================================================

The send, echo and hold times give both the round trip and the peer's clock offset (as NTP
does), and with the offset each datagram's one-way latency, from which the band is detected.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

__all__ = ["HEADER_BYTES", "KIND_DATA", "KIND_KEEPALIVE", "KIND_REQUEST", "VERSION", "Header",
           "wrap_us"]

VERSION = 1
KIND_DATA, KIND_KEEPALIVE, KIND_REQUEST = 0, 1, 2
_FORMAT = struct.Struct("!BBBHBBBIIIH")
HEADER_BYTES = _FORMAT.size
NO_HOLD = 0xFFFF
_MOD = 1 << 32


def wrap_us(delta_us: int) -> int:
    """A difference of two times modulo 2^32 as a signed number of microseconds."""
    delta_us %= _MOD
    return delta_us - _MOD if delta_us >= _MOD // 2 else delta_us


@dataclass(frozen=True)
class Header:
    kind: int
    checksum: int
    channel: int = 0
    msg_no: int = 0
    fragment: int = 0
    k: int = 0
    n: int = 0
    size: int = 0
    send_us: int = 0
    echo_us: int = 0
    hold_100us: int = NO_HOLD

    def pack(self) -> bytes:
        return _FORMAT.pack((VERSION << 4) | self.kind, self.checksum, self.channel,
                            self.msg_no % 65536, self.fragment, self.k, self.n, self.size,
                            self.send_us % _MOD, self.echo_us % _MOD,
                            min(self.hold_100us, NO_HOLD))

    @classmethod
    def unpack(cls, data: bytes) -> Header:
        """Read the header of a datagram; ValueError when it is not one of ours."""
        if len(data) < HEADER_BYTES:
            raise ValueError("datagram shorter than the shaper header")
        vk, *rest = _FORMAT.unpack_from(data)
        if vk >> 4 != VERSION:
            raise ValueError(f"shaper header version {vk >> 4}, expected {VERSION}")
        return cls(vk & 0x0F, *rest)
