"""Codecs: lossless codecs round-trip, quantizers keep their error bound, clouds survive."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from costeer.errors import InputError
from costeer.perception import codecs

CODECS = [*codecs.BYTE_CODECS, *(f"delta+{c}" for c in codecs.BYTE_CODECS)]


@settings(max_examples=30, deadline=None)
@given(arrays(np.uint8, st.tuples(st.integers(1, 40), st.integers(1, 40))),
       st.sampled_from(CODECS))
def test_lossless_codecs_round_trip(image: np.ndarray, codec: str) -> None:
    back = codecs.decompress(codecs.compress(image, codec), codec, image.shape)
    np.testing.assert_array_equal(back, image)


def test_delta_coding_shrinks_a_smooth_depth_ramp() -> None:
    ramp = np.tile(np.linspace(20, 200, 200), (200, 1)).T.astype(np.uint8)
    assert len(codecs.compress(ramp, "delta+zlib-6")) < len(codecs.compress(ramp, "zlib-6"))


def test_quantize8_keeps_half_a_level_and_marks_missing_data() -> None:
    rng = np.random.default_rng(0)
    values = rng.uniform(0.3, 2.5, (50, 50)).astype(np.float32)
    values[3, 4] = np.nan
    q = codecs.quantize8(values, 0.3, 2.5)
    assert q[3, 4] == 0 and np.all(q[np.isfinite(values)] >= 1)
    back = codecs.dequantize8(q, 0.3, 2.5)
    err = np.abs(back - values)[np.isfinite(values)]
    assert err.max() <= (2.5 - 0.3) / 508 + 1e-6
    assert np.isnan(back[3, 4])


def test_a_cloud_comes_back_within_its_quantization_step() -> None:
    rng = np.random.default_rng(1)
    lo, hi = np.array([0.0, -1.0, 0.5]), np.array([1.0, 1.0, 1.5])
    pts = rng.uniform(lo, hi, (5000, 3))
    payload = codecs.encode_cloud(pts, lo, hi, bits=11)
    back = codecs.decode_cloud(payload, lo, hi)
    step = (hi - lo) / 2047
    # Order changes (sorted); compare as sets by nearest neighbour in sorted order.
    ref = np.clip(np.rint((pts - lo) / (hi - lo) * 2047), 0, 2047)
    ref = ref[np.lexsort((ref[:, 2], ref[:, 1], ref[:, 0]))] / 2047 * (hi - lo) + lo
    assert np.all(np.abs(back - ref) <= step / 2 + 1e-6)
    assert len(payload) < pts.astype(np.float32).nbytes / 3


def test_jpeg_round_trips_its_shape() -> None:
    rgb = np.random.default_rng(2).integers(0, 255, (136, 256, 3), dtype=np.uint8)
    assert codecs.decode_jpeg(codecs.encode_jpeg(rgb, 50)).shape == rgb.shape


def test_an_unknown_codec_lists_the_valid_ones() -> None:
    with pytest.raises(InputError, match="zstd-3"):
        codecs.compress(np.zeros((2, 2), np.uint8), "zstd-4")
