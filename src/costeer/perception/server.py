"""The perception data server (robot side): latest sensor data, the local map, view requests.

It is fed by the simulation (or a robot driver) through :meth:`PerceptionServer.update`:
LIDAR scans at the scanner's rate of simulated time go into the local map; camera frames are
rendered when a request needs one newer than ``max_image_age_s``. :meth:`request` answers one
:mod:`costeer.perception.views` request with a :class:`~costeer.perception.views.View`, and
:func:`decode_view` turns a view back into arrays on the operator side.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from costeer.errors import InputError
from costeer.perception import codecs
from costeer.perception.local_map import LocalMap
from costeer.perception.mounts import DEFAULT_SENSORS, SensorSet
from costeer.perception.sensors import CameraFrame, DepthCamera, Lidar
from costeer.perception.views import (
    CloudRequest,
    HeightMapRequest,
    ImageRequest,
    RangeMapRequest,
    View,
    ViewRequest,
    height_map,
    range_map,
)

__all__ = ["PerceptionServer", "decode_view"]


class PerceptionServer:
    """Keeps the newest data of one robot's sensors and answers view requests."""

    def __init__(self, sim: Any, *, sensors: SensorSet = DEFAULT_SENSORS, seed: int = 0,
                 robot: str | None = None, voxel_m: float = 0.005,
                 max_image_age_s: float = 0.1):
        self.sim = sim
        self.cameras = {c.name: DepthCamera(c, seed=seed + i, robot=robot)
                        for i, c in enumerate(sensors.cameras)}
        self.lidars = [Lidar(spec, seed=seed + 100 + i, robot=robot)
                       for i, spec in enumerate(sensors.lidars)]
        self.map = LocalMap(voxel_m)
        self.max_image_age_s = max_image_age_s
        self._frames: dict[str, CameraFrame] = {}
        self._next_scan_s = [0.0 for _ in self.lidars]
        self.scans = 0

    # -- feeding ----------------------------------------------------------------------
    def update(self) -> None:
        """Take the LIDAR scans due by the simulation's current time."""
        now = float(self.sim.data.time)
        for i, lidar in enumerate(self.lidars):
            period = 1.0 / lidar.spec.scan_rate_hz
            while self._next_scan_s[i] <= now:
                self.map.add(lidar.scan(self.sim, self._next_scan_s[i]).points_world_m)
                self._next_scan_s[i] += period
                self.scans += 1

    def sweep(self, duration_s: float) -> None:
        """Scan a static scene for ``duration_s`` of sensor time without stepping physics."""
        for i, lidar in enumerate(self.lidars):
            period = 1.0 / lidar.spec.scan_rate_hz
            start = self._next_scan_s[i]
            for t in np.arange(start, start + duration_s, period):
                self.map.add(lidar.scan(self.sim, float(t)).points_world_m)
                self.scans += 1
            self._next_scan_s[i] = start + duration_s

    def frame(self, camera: str) -> CameraFrame:
        """The newest frame of a camera, rendered now if the cached one is too old."""
        if camera not in self.cameras:
            from costeer.errors import format_choices

            raise InputError(f"unknown camera {camera!r}; "
                             f"{format_choices(camera, self.cameras, 'cameras')}")
        cached = self._frames.get(camera)
        now = float(self.sim.data.time)
        if cached is None or now - cached.time_s > self.max_image_age_s:
            cached = self._frames[camera] = self.cameras[camera].read(self.sim)
        return cached

    # -- answering --------------------------------------------------------------------
    def request(self, req: ViewRequest) -> View:
        """Make and encode one view."""
        if isinstance(req, ImageRequest):
            return self._image(req)
        t0 = time.perf_counter()
        pts = self.map.points()
        if isinstance(req, RangeMapRequest):
            q = codecs.quantize8(range_map(pts, req), *req.range_m)
            payload = codecs.compress(q, req.codec)
            meta = {"range_m": req.range_m, "T_world_view": req.T_world_view.to_dict(),
                    "fovy_rad": req.fovy_rad}
            return View(req, payload, q.shape, req.codec, self._map_time(), _ms(t0), meta)
        if isinstance(req, HeightMapRequest):
            q = codecs.quantize8(height_map(pts, req), *req.z_m)
            payload = codecs.compress(q, req.codec)
            meta = {"x_m": req.x_m, "y_m": req.y_m, "z_m": req.z_m}
            return View(req, payload, q.shape, req.codec, self._map_time(), _ms(t0), meta)
        if isinstance(req, CloudRequest):
            lo, hi = np.asarray(req.lo_m), np.asarray(req.hi_m)
            inside = pts[np.all((pts >= lo) & (pts <= hi), axis=1)]
            coarse = LocalMap(req.voxel_m)
            coarse.add(inside)
            dec = coarse.points()
            payload = codecs.encode_cloud(dec, lo, hi, bits=req.bits, codec=req.codec)
            return View(req, payload, (len(dec), 3), req.codec, self._map_time(), _ms(t0),
                        {"lo_m": req.lo_m, "hi_m": req.hi_m})
        raise InputError(f"unknown view request {type(req).__name__}; expected one of "
                         "RangeMapRequest, HeightMapRequest, ImageRequest, CloudRequest")

    def _image(self, req: ImageRequest) -> View:
        from PIL import Image

        frame = self.frame(req.camera)
        t0 = time.perf_counter()
        rgb = frame.rgb
        if req.chip is not None:
            u0, v0, w, h = req.chip
            rgb = rgb[v0:v0 + h, u0:u0 + w]
        elif (req.width, req.height) != (rgb.shape[1], rgb.shape[0]):
            rgb = np.asarray(Image.fromarray(rgb).resize((req.width, req.height),
                                                         Image.Resampling.BOX))
        payload = codecs.encode_jpeg(rgb, req.quality)
        meta = {"camera": req.camera, "T_world_camera": frame.T_world_camera.to_dict(),
                "focal_px": frame.focal_px * rgb.shape[0] / frame.rgb.shape[0]
                if req.chip is None else frame.focal_px}
        return View(req, payload, rgb.shape, f"jpeg-q{req.quality}", frame.time_s, _ms(t0),
                    meta)

    def _map_time(self) -> float:
        if not self.lidars:
            return float(self.sim.data.time)
        return max(self._next_scan_s) - 1.0 / self.lidars[0].spec.scan_rate_hz

    def close(self) -> None:
        for cam in self.cameras.values():
            cam.close()


def decode_view(view: View) -> np.ndarray:
    """The view's data: RGB image, metric depth/height (NaN = none) or points (N x 3)."""
    req = view.request
    if isinstance(req, ImageRequest):
        return codecs.decode_jpeg(view.payload)
    if isinstance(req, RangeMapRequest):
        return codecs.dequantize8(codecs.decompress(view.payload, view.codec, view.shape),
                                  *req.range_m)
    if isinstance(req, HeightMapRequest):
        return codecs.dequantize8(codecs.decompress(view.payload, view.codec, view.shape),
                                  *req.z_m)
    return codecs.decode_cloud(view.payload, np.asarray(req.lo_m), np.asarray(req.hi_m),
                               codec=view.codec)


def _ms(t0: float) -> float:
    return (time.perf_counter() - t0) * 1e3
