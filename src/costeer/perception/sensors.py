"""Simulated sensors in MuJoCo: a depth + colour camera and a spinning LIDAR, with noise.

Both are seeded and read a running simulation (``costeer.sim.Simulation``: ``model``,
``data``, ``scene``) without changing it. The camera renders offscreen (EGL); the LIDAR casts
its rays with ``mj_multiRay``. Returns hitting the robot itself are removed (self-filtering,
as the DRC's perception did); rays with no return are masked, never reported at the far plane.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.perception.mounts import CameraSpec, LidarSpec

__all__ = ["CameraFrame", "DepthCamera", "Lidar", "LidarScan", "robot_base_pose"]


@dataclass(frozen=True)
class CameraFrame:
    """One camera reading: colour, depth (NaN = no return) and where the camera was."""

    rgb: np.ndarray
    """height x width x 3, uint8."""
    depth_m: np.ndarray
    """height x width, float32, z-depth along the optical axis; NaN where there is no return."""
    T_world_camera: Pose
    focal_px: float
    time_s: float

    def points_world_m(self, window: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """The valid depth pixels as world points (N x 3, float32).

        ``window`` (u0, v0, u1, v1) keeps the pixels of that region only (a fitting request
        around an operator's click).
        """
        h, w = self.depth_m.shape
        valid = np.isfinite(self.depth_m)
        if window is not None:
            u0, v0, u1, v1 = (int(x) for x in window)
            box = np.zeros_like(valid)
            box[max(v0, 0):max(v1, 0), max(u0, 0):max(u1, 0)] = True
            valid &= box
        v, u = np.nonzero(valid)
        z = self.depth_m[v, u].astype(np.float64)
        x = (u + 0.5 - w / 2) / self.focal_px * z
        y = (v + 0.5 - h / 2) / self.focal_px * z
        p_cam = np.column_stack([x, y, z])
        T = self.T_world_camera
        return (p_cam @ T.rotation.T + T.translation_m).astype(np.float32)

    def ray(self, u: float, v: float) -> tuple[np.ndarray, np.ndarray]:
        """World origin and unit direction of the ray through pixel (u, v)."""
        h, w = self.depth_m.shape
        d = np.array([(u + 0.5 - w / 2) / self.focal_px, (v + 0.5 - h / 2) / self.focal_px, 1.0])
        T = self.T_world_camera
        d = T.rotation @ d
        return T.translation_m.copy(), d / np.linalg.norm(d)

    def project(self, points_world_m: np.ndarray) -> np.ndarray:
        """Pixel coordinates (u, v) of world points (N x 2); NaN behind the camera."""
        T = self.T_world_camera.inverse()
        p = np.asarray(points_world_m, float) @ T.rotation.T + T.translation_m
        h, w = self.depth_m.shape
        with np.errstate(divide="ignore", invalid="ignore"):
            u = p[:, 0] / p[:, 2] * self.focal_px + w / 2 - 0.5
            v = p[:, 1] / p[:, 2] * self.focal_px + h / 2 - 0.5
        uv = np.column_stack([u, v])
        uv[p[:, 2] <= 0] = np.nan
        return uv


@dataclass(frozen=True)
class LidarScan:
    """One LIDAR sweep line: world hit points of the valid returns and the sensor origin."""

    points_world_m: np.ndarray
    """N x 3 float32."""
    origin_world_m: np.ndarray
    time_s: float


def robot_base_pose(sim: Any, robot: str | None = None) -> Pose:
    """``T_world_robot`` of a robot instance (its world-file pose)."""
    name = robot or next(iter(sim.scene.robots))
    inst = sim.scene.world.instances[name]
    return inst.pose if inst.pose is not None else Pose.identity()


def _robot_bodies(sim: Any) -> np.ndarray:
    """A flag per MuJoCo body: True for the robots' bodies (for self-filtering)."""
    m = sim.model
    prefixes = tuple(r.prefix for r in sim.scene.robots.values())
    return np.array([m.body(b).name.startswith(prefixes) if prefixes else False
                     for b in range(m.nbody)])


class DepthCamera:
    """A pinhole depth + colour camera rendered offscreen, with the spec's noise model."""

    def __init__(self, spec: CameraSpec, *, seed: int = 0, robot: str | None = None):
        self.spec = spec
        self.robot = robot
        self._rng = np.random.default_rng(seed)
        self._renderer: Any = None
        self._model: Any = None
        self._worker: Any = None

    @property
    def focal_px(self) -> float:
        return self.spec.height / 2 / np.tan(self.spec.fovy_rad / 2)

    def pose(self, sim: Any) -> Pose:
        return robot_base_pose(sim, self.robot) @ self.spec.T_robot_sensor

    def read(self, sim: Any, *, frames: int = 1) -> CameraFrame:
        """Render colour and depth now; apply depth noise and dropouts.

        ``frames > 1`` averages that many frames of a scene that holds still (what a robot
        does before fitting): they differ only in their noise, so one render with ``frames``
        noise draws averaged per pixel is exactly those frames' mean (noise / sqrt(frames)).
        Rendering runs on the camera's own thread: an OpenGL context is current in one
        thread at a time, and callers (the station's callbacks) come from many.
        """
        if self._worker is None:
            from concurrent.futures import ThreadPoolExecutor

            self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="costeer-camera")
        T = self.pose(sim)
        rgb, depth = self._worker.submit(self._render, sim, T).result()
        lo, hi = self.spec.range_m
        depth[(depth < lo) | (depth > hi)] = np.nan
        a, b = self.spec.noise_sd_m
        sd = a + b * depth**2
        total = np.zeros(depth.shape, np.float64)
        seen = np.zeros(depth.shape, np.int64)
        for _ in range(max(1, frames)):
            noisy = depth + self._rng.standard_normal(depth.shape) * sd
            ok = np.isfinite(noisy) & (self._rng.random(depth.shape) >= self.spec.dropout)
            total[ok] += noisy[ok]
            seen += ok
        with np.errstate(invalid="ignore", divide="ignore"):
            depth = (total / seen).astype(np.float32)
        depth[seen == 0] = np.nan
        return CameraFrame(rgb, depth, T, self.focal_px, float(sim.data.time))

    def _render(self, sim: Any, T: Pose) -> tuple[np.ndarray, np.ndarray]:
        from costeer.sim.render import ensure_gl_backend

        ensure_gl_backend()
        import mujoco

        m = sim.model
        if self._renderer is None or self._model is not m:
            # No multisampling and no shadows: a sensor image needs neither, and they cost
            # 10x the rendering time (150-250 ms against 19 ms at 640 x 480).
            samples = int(m.vis.quality.offsamples)
            m.vis.quality.offsamples = 0
            try:
                self._renderer = mujoco.Renderer(m, height=self.spec.height,
                                                 width=self.spec.width)
            finally:
                m.vis.quality.offsamples = samples
            self._model = m
        forward = T.rotation[:, 2]
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = T.translation_m + forward
        cam.distance = 1.0
        cam.azimuth = float(np.degrees(np.arctan2(forward[1], forward[0])))
        cam.elevation = float(np.degrees(np.arcsin(np.clip(forward[2], -1, 1))))
        options = mujoco.MjvOption()
        options.geomgroup[:] = [1, 1, 1, 0, 0, 0]
        fovy = float(m.vis.global_.fovy)
        m.vis.global_.fovy = float(np.degrees(self.spec.fovy_rad))
        try:
            r = self._renderer
            r.update_scene(sim.data, camera=cam, scene_option=options)
            r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
            rgb = r.render().copy()
            r.enable_depth_rendering()
            r.update_scene(sim.data, camera=cam, scene_option=options)
            depth = r.render().astype(np.float32)
            r.disable_depth_rendering()
        finally:
            m.vis.global_.fovy = fovy
        return rgb, depth

    def close(self) -> None:
        """Free the renderer (on its own thread) and stop the thread."""
        if self._worker is None:
            return
        if self._renderer is not None:
            renderer, self._renderer = self._renderer, None
            self._worker.submit(renderer.close).result()
        self._worker.shutdown(wait=True)
        self._worker = None


class Lidar:
    """A planar scanner whose scan plane spins about the sensor's +X axis."""

    def __init__(self, spec: LidarSpec, *, seed: int = 0, robot: str | None = None):
        self.spec = spec
        self.robot = robot
        self._rng = np.random.default_rng(seed)
        half = spec.fov_rad / 2
        theta = np.linspace(-half, half, spec.rays)
        self._in_plane = np.column_stack([np.cos(theta), np.sin(theta), np.zeros_like(theta)])
        self._self: np.ndarray | None = None
        self._model: Any = None

    def pose(self, sim: Any) -> Pose:
        return robot_base_pose(sim, self.robot) @ self.spec.T_robot_sensor

    def directions_sensor(self, time_s: float) -> np.ndarray:
        """Unit ray directions of the scan at ``time_s`` in the sensor frame (rays x 3)."""
        phi = self.spec.spin_rate_rad_s * time_s
        c, s = np.cos(phi), np.sin(phi)
        R_x = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
        return self._in_plane @ R_x.T

    def scan(self, sim: Any, time_s: float | None = None) -> LidarScan:
        """Cast one scan now (at the spin angle of ``time_s``, default the sim's time)."""
        import mujoco

        m, d = sim.model, sim.data
        if self._model is not m:
            self._self = _robot_bodies(sim)
            self._model = m
        t = float(d.time) if time_s is None else time_s
        T = self.pose(sim)
        dirs = self.directions_sensor(t) @ T.rotation.T
        n = len(dirs)
        geomid = np.zeros(n, np.int32)
        dist = np.zeros(n, np.float64)
        origin = T.translation_m.astype(np.float64)
        lo, hi = self.spec.range_m
        mujoco.mj_multiRay(m, d, origin, dirs.reshape(-1).astype(np.float64),
                           np.array([1, 1, 1, 0, 0, 0], np.uint8), 1, -1, geomid, dist, None,
                           n, hi)
        hit = (geomid >= 0) & (dist >= lo) & (dist <= hi)
        assert self._self is not None
        hit[hit] &= ~self._self[m.geom_bodyid[geomid[hit]]]
        hit &= self._rng.random(n) >= self.spec.dropout
        r = dist[hit] + self._rng.standard_normal(int(hit.sum())) * self.spec.noise_sd_m
        pts = origin + dirs[hit] * r[:, None]
        return LidarScan(pts.astype(np.float32), origin.copy(), t)
