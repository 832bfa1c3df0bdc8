"""Views made from points: a range map sees a wall at its distance, a height map a box's top."""

from __future__ import annotations

import numpy as np

from costeer.geometry import Pose
from costeer.perception.views import HeightMapRequest, RangeMapRequest, height_map, range_map


def _wall(distance_m: float, noise_m: float, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    xy = rng.uniform(-1, 1, (n, 2))
    return np.column_stack([xy, distance_m + rng.normal(0, noise_m, n)])


def test_a_range_map_shows_a_wall_at_its_depth_without_the_z_buffer_bias() -> None:
    pts = _wall(1.5, 0.01, 200_000, 0)
    req = RangeMapRequest(Pose.identity(), width=50, height=50, range_m=(0.3, 2.5))
    depth = range_map(pts, req)
    assert np.isfinite(depth).mean() > 0.95
    # The nearest sample per pixel would sit about 2 sd in front; the front-surface mean not.
    assert abs(np.nanmedian(depth) - 1.5) < 0.002


def test_a_height_map_finds_a_box_top_above_the_floor() -> None:
    rng = np.random.default_rng(3)
    floor = np.column_stack([rng.uniform(0, 2, (40_000, 2)), np.zeros(40_000)])
    box = np.column_stack([rng.uniform(0.8, 1.2, (10_000, 2)), np.full(10_000, 0.4)])
    req = HeightMapRequest((0.0, 2.0), (0.0, 2.0), width=40, height=40, z_m=(-0.1, 1.0))
    top = height_map(np.concatenate([floor, box]), req)
    assert abs(top[20, 20] - 0.4) < 1e-6 and abs(top[2, 2]) < 1e-6
