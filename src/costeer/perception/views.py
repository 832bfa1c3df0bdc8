"""The DRC's view requests (Table I) and how each view is made from sensor data.

A request names what the operator wants; :class:`costeer.perception.server.PerceptionServer`
answers it with a :class:`View`: the encoded bytes and what is needed to decode and place
them. Rendering is pure numpy over the local map's points or a camera frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from costeer.geometry import Pose

__all__ = ["CloudRequest", "HeightMapRequest", "ImageRequest", "RangeMapRequest", "View",
           "ViewRequest", "height_map", "range_map"]


@dataclass(frozen=True)
class RangeMapRequest:
    """A depth image of the accumulated map rendered from a chosen viewpoint."""

    T_world_view: Pose
    """Optical frame of the virtual camera (+Z forward, +Y down)."""
    width: int = 200
    height: int = 200
    fovy_rad: float = np.radians(60.0)
    range_m: tuple[float, float] = (0.3, 2.5)
    codec: str = "delta+zstd-19"
    splat_px: int = 1
    """Each map point covers (2 splat_px + 1)^2 pixels, closing the gaps between scan lines."""
    surface_m: float = 0.03
    """Samples this close behind a pixel's nearest one are averaged into it."""
    kind: str = "range_map"


@dataclass(frozen=True)
class HeightMapRequest:
    """The terrain as a top-down grid of heights over a box in the world's XY plane."""

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    width: int = 200
    height: int = 133
    z_m: tuple[float, float] = (0.0, 1.2)
    codec: str = "delta+zstd-19"
    splat_px: int = 1
    surface_m: float = 0.03
    kind: str = "height_map"


@dataclass(frozen=True)
class ImageRequest:
    """A camera image (whole, scaled to width x height) or a chip of it, as JPEG."""

    camera: str = "head"
    width: int = 256
    height: int = 136
    quality: int = 50
    chip: tuple[int, int, int, int] | None = None
    """(u0, v0, width, height) of a region at the camera's full resolution: a foveated chip."""
    kind: str = "image"


@dataclass(frozen=True)
class CloudRequest:
    """The accumulated map's points in a box, decimated to a voxel size, quantized."""

    lo_m: tuple[float, float, float]
    hi_m: tuple[float, float, float]
    voxel_m: float = 0.01
    bits: int = 11
    codec: str = "zstd-19"
    kind: str = "cloud"


ViewRequest = RangeMapRequest | HeightMapRequest | ImageRequest | CloudRequest


@dataclass(frozen=True)
class View:
    """An answered request: encoded bytes plus what decoding and placing them needs."""

    request: Any
    payload: bytes
    shape: tuple[int, ...]
    codec: str
    time_s: float
    """Sensor time of the newest data in the view."""
    encode_ms: float
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def bytes(self) -> int:
        return len(self.payload)


def _front_mean(cells: np.ndarray, value: np.ndarray, n: int, sign: float,
                surface_m: float) -> np.ndarray:
    """Per cell, the mean of the front surface's values (NaN: none).

    The nearest value alone (a z-buffer) is biased by the noise towards the sensor; the mean
    of the front surface's samples (those within ``surface_m`` of it) is not, and its noise
    falls with their number.
    """
    key = sign * value
    front = np.full(n, np.inf)
    np.minimum.at(front, cells, key)
    near = key <= front[cells] + surface_m
    # Then re-centre the window on the mean twice: a window that starts at the nearest
    # sample takes in only the front half of the noise; one centred on the surface does not.
    for _ in range(3):
        sums = np.bincount(cells[near], weights=key[near], minlength=n)
        counts = np.bincount(cells[near], minlength=n)
        with np.errstate(invalid="ignore", divide="ignore"):
            centre = sums / counts
        near = np.abs(key - centre[cells]) <= surface_m / 2
    sums = np.bincount(cells[near], weights=value[near], minlength=n)
    counts = np.bincount(cells[near], minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = sums / counts
    out[counts == 0] = np.nan
    return out


def _splat(u: np.ndarray, v: np.ndarray, value: np.ndarray, width: int, height: int,
           radius_px: int) -> tuple[np.ndarray, np.ndarray]:
    """Each sample copied over a (2r+1)^2 footprint (point splatting), clipped to the image."""
    offsets = range(-radius_px, radius_px + 1)
    us, vs, vals = [], [], []
    for du in offsets:
        for dv in offsets:
            uu, vv = u + du, v + dv
            ok = (uu >= 0) & (uu < width) & (vv >= 0) & (vv < height)
            us.append(uu[ok])
            vs.append(vv[ok])
            vals.append(value[ok])
    return np.concatenate(vs) * width + np.concatenate(us), np.concatenate(vals)


def range_map(points_world_m: np.ndarray, req: RangeMapRequest) -> np.ndarray:
    """z-depth image (height x width, float32, NaN = no data) of points seen from the view."""
    T = req.T_world_view.inverse()
    p = np.asarray(points_world_m, np.float64) @ T.rotation.T + T.translation_m
    lo, hi = req.range_m
    p = p[(p[:, 2] >= lo) & (p[:, 2] <= hi)]
    f = req.height / 2 / np.tan(req.fovy_rad / 2)
    u = np.floor(p[:, 0] / p[:, 2] * f + req.width / 2).astype(np.int64)
    v = np.floor(p[:, 1] / p[:, 2] * f + req.height / 2).astype(np.int64)
    cells, z = _splat(u, v, p[:, 2], req.width, req.height, req.splat_px)
    depth = _front_mean(cells, z, req.width * req.height, 1.0, req.surface_m)
    return depth.reshape(req.height, req.width).astype(np.float32)


def height_map(points_world_m: np.ndarray, req: HeightMapRequest) -> np.ndarray:
    """Top surface height per cell (height x width, float32, NaN = unknown); row 0 at y max."""
    p = np.asarray(points_world_m, np.float64)
    (x0, x1), (y0, y1), (z0, z1) = req.x_m, req.y_m, req.z_m
    p = p[(p[:, 2] >= z0) & (p[:, 2] <= z1)]
    col = np.floor((p[:, 0] - x0) / (x1 - x0) * req.width).astype(np.int64)
    row = np.floor((y1 - p[:, 1]) / (y1 - y0) * req.height).astype(np.int64)
    cells, z = _splat(col, row, p[:, 2], req.width, req.height, req.splat_px)
    top = _front_mean(cells, z, req.width * req.height, -1.0, req.surface_m)
    return top.reshape(req.height, req.width).astype(np.float32)
