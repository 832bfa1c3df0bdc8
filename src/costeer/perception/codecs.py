"""Codecs for the restricted link: 8-bit images, JPEG, quantized point clouds.

Lossless byte codecs by name: ``zlib-6`` (what the DRC used), ``zstd-3`` (fast), ``zstd-19``
(small), ``lzma``; a ``delta+`` prefix first replaces each row of an 8-bit image by its
difference to the row above (PNG's "Up" filter), which turns a smooth depth surface into
near-zero bytes that the entropy coder packs tighter. JPEG via Pillow for camera images.
"""

from __future__ import annotations

import io
import lzma
import zlib
from collections.abc import Callable

import numpy as np

from costeer.errors import InputError, format_choices

__all__ = ["BYTE_CODECS", "compress", "decode_cloud", "decode_jpeg", "decompress",
           "dequantize8", "encode_cloud", "encode_jpeg", "quantize8"]


def _zstd(level: int) -> tuple[Callable[[bytes], bytes], Callable[[bytes], bytes]]:
    def enc(b: bytes) -> bytes:
        import zstandard

        return zstandard.ZstdCompressor(level=level).compress(b)

    def dec(b: bytes) -> bytes:
        import zstandard

        return zstandard.ZstdDecompressor().decompress(b)

    return enc, dec


BYTE_CODECS: dict[str, tuple[Callable[[bytes], bytes], Callable[[bytes], bytes]]] = {
    "zlib-6": (lambda b: zlib.compress(b, 6), zlib.decompress),
    "zlib-9": (lambda b: zlib.compress(b, 9), zlib.decompress),
    "zstd-3": _zstd(3),
    "zstd-19": _zstd(19),
    "lzma": (lambda b: lzma.compress(b, preset=9 | lzma.PRESET_EXTREME), lzma.decompress),
}
"""Lossless byte codecs by name: (compress, decompress)."""


def _split(codec: str) -> tuple[bool, str]:
    delta = codec.startswith("delta+")
    base = codec[len("delta+"):] if delta else codec
    if base not in BYTE_CODECS:
        names = [*BYTE_CODECS, *(f"delta+{n}" for n in BYTE_CODECS)]
        raise InputError(f"unknown codec {codec!r}; {format_choices(codec, names, 'codecs')}")
    return delta, base


def compress(image_u8: np.ndarray, codec: str) -> bytes:
    """An 8-bit image (or any uint8 array) compressed losslessly by ``codec``."""
    delta, base = _split(codec)
    a = np.ascontiguousarray(image_u8, dtype=np.uint8)
    if delta and a.ndim >= 2:
        a = a.copy()
        a[1:] = (a[1:].astype(np.int16) - a[:-1]).astype(np.uint8)  # wraps mod 256
    return BYTE_CODECS[base][0](a.tobytes())


def decompress(payload: bytes, codec: str, shape: tuple[int, ...]) -> np.ndarray:
    """The inverse of :func:`compress`."""
    delta, base = _split(codec)
    a = np.frombuffer(BYTE_CODECS[base][1](payload), np.uint8).reshape(shape).copy()
    if delta and a.ndim >= 2:
        a = np.cumsum(a, axis=0, dtype=np.uint8)  # undoes the row differences mod 256
    return a


def quantize8(values: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Values in [lo, hi] to 1..255; NaN (no data) to 0."""
    q = np.zeros(values.shape, np.uint8)
    ok = np.isfinite(values)
    q[ok] = np.clip(np.rint(1 + (values[ok] - lo) / (hi - lo) * 254), 1, 255).astype(np.uint8)
    return q


def dequantize8(q: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """The inverse of :func:`quantize8` (0 -> NaN); error at most (hi - lo) / 508."""
    out = lo + (q.astype(np.float32) - 1) / 254 * (hi - lo)
    out[q == 0] = np.nan
    return out


def encode_jpeg(rgb: np.ndarray, quality: int) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgb, np.uint8)).save(buf, "JPEG", quality=int(quality))
    return buf.getvalue()


def decode_jpeg(payload: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(payload)).convert("RGB"))


def encode_cloud(points_m: np.ndarray, lo_m: np.ndarray, hi_m: np.ndarray, *, bits: int = 11,
                 codec: str = "zstd-19") -> bytes:
    """Points quantized to ``bits`` per axis in the box [lo, hi], sorted, delta-coded, packed.

    Sorting makes consecutive points neighbours, so the coordinate differences are small.
    """
    levels = (1 << bits) - 1
    q = np.rint((np.asarray(points_m, float) - lo_m) / (hi_m - lo_m) * levels)
    q = np.clip(q, 0, levels).astype(np.uint16)
    order = np.lexsort((q[:, 2], q[:, 1], q[:, 0]))
    q = q[order]
    d = np.diff(q.astype(np.int32), axis=0, prepend=0).astype(np.uint16)
    planes = d.T.copy().view(np.uint8)  # axis-major, low and high bytes interleaved
    _, base = _split(codec)
    header = np.array([len(points_m), bits], np.uint32).tobytes()
    return header + BYTE_CODECS[base][0](planes.tobytes())


def decode_cloud(payload: bytes, lo_m: np.ndarray, hi_m: np.ndarray, *,
                 codec: str = "zstd-19") -> np.ndarray:
    """The inverse of :func:`encode_cloud` (points in sorted order, quantized)."""
    n, bits = np.frombuffer(payload[:8], np.uint32)
    _, base = _split(codec)
    d = np.frombuffer(BYTE_CODECS[base][1](payload[8:]), np.uint16).reshape(3, int(n)).T
    q = np.cumsum(d.astype(np.int64), axis=0) & 0xFFFF
    levels = (1 << int(bits)) - 1
    return (lo_m + q / levels * (hi_m - lo_m)).astype(np.float32)
