"""Source coding (zstd, LZMA) and fragmentation with forward error correction (zfec).

A protected message of k data fragments goes out as n = ceil(k / (1 - expected loss))
fragments of an MDS erasure code: any k of them rebuild it (the DRC used LDPC at the same
rate). Unprotected messages are split plainly (n = k): losing one datagram loses the message.
"""

from __future__ import annotations

import lzma
import math
from dataclasses import dataclass, field

__all__ = ["Assembly", "compress", "decompress", "fragment"]


def compress(data: bytes, coding: str, level: int | None = None) -> bytes:
    if coding == "zstd":
        import zstandard

        return zstandard.ZstdCompressor(level=3 if level is None else level).compress(data)
    if coding == "lzma":
        return lzma.compress(data, preset=6 if level is None else level)
    return data


def decompress(data: bytes, coding: str) -> bytes:
    if coding == "zstd":
        import zstandard

        return zstandard.ZstdDecompressor().decompress(data)
    if coding == "lzma":
        return lzma.decompress(data)
    return data


def fragment(data: bytes, max_bytes: int, *, fec: bool, expected_loss: float,
             min_fragments: int) -> tuple[int, list[bytes]]:
    """Split ``data`` into equal fragments (the last zero-padded); return (k, fragments)."""
    k = max(1, math.ceil(len(data) / max_bytes))
    if fec:
        k = max(k, min(min_fragments, max(1, len(data))))
    if k > 255:
        raise ValueError(f"message of {len(data)} bytes needs {k} fragments (at most 255): "
                         "raise fragment_bytes")
    size = math.ceil(len(data) / k) if data else 1
    padded = data.ljust(size * k, b"\0")
    blocks = [padded[i * size:(i + 1) * size] for i in range(k)]
    if not fec:
        return k, blocks
    n = min(255, max(k + 1, math.ceil(k / (1.0 - expected_loss))))
    import zfec

    return k, list(zfec.Encoder(k, n).encode(blocks))


@dataclass
class Assembly:
    """Fragments of one message arriving; ``add`` returns the message once k are in."""

    k: int
    n: int
    size: int
    t_first_s: float
    link_bytes: int = 0
    blocks: dict[int, bytes] = field(default_factory=dict)

    def add(self, index: int, block: bytes) -> bytes | None:
        if index >= self.n or index in self.blocks:
            return None
        self.blocks[index] = block
        if len(self.blocks) < self.k:
            return None
        if self.n == self.k:
            data = b"".join(self.blocks[i] for i in range(self.k))
        else:
            import zfec

            nums = sorted(self.blocks)[: self.k]
            decoded = zfec.Decoder(self.k, self.n).decode([self.blocks[i] for i in nums], nums)
            data = b"".join(decoded)
        return data[: self.size]
