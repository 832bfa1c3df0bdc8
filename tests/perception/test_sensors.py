"""Simulated sensors see the kitchen where it is, with the noise their spec states."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.perception.mounts import DEFAULT_SENSORS
from costeer.perception.sensors import DepthCamera, Lidar

pytestmark = pytest.mark.slow


def _table_patch(points: np.ndarray) -> np.ndarray:
    """Points over an empty part of demo 1's table top (left of the microwave)."""
    sel = ((points[:, 0] > 0.55) & (points[:, 0] < 0.65) & (points[:, 1] > 0.38)
           & (points[:, 1] < 0.50) & (points[:, 2] > 0.65) & (points[:, 2] < 0.8))
    return points[sel]


def test_the_depth_camera_sees_the_table_top_at_its_height_with_the_stated_noise(sim) -> None:
    spec = DEFAULT_SENSORS.camera("head")
    cam = DepthCamera(spec, seed=0)
    frame = cam.read(sim)
    patch = _table_patch(frame.points_world_m())
    assert len(patch) > 200
    assert abs(np.median(patch[:, 2]) - 0.72) < 0.002
    z_cam = np.linalg.norm(frame.T_world_camera.translation_m - patch.mean(axis=0))
    expected = spec.noise_sd_m[0] + spec.noise_sd_m[1] * z_cam**2
    # Depth noise is along the view ray; the table's normal sees most of it.
    assert 0.4 * expected < np.std(patch[:, 2]) < 1.2 * expected
    averaged = _table_patch(cam.read(sim, frames=16).points_world_m())
    assert np.std(averaged[:, 2]) < 0.45 * np.std(patch[:, 2])
    cam.close()


def test_camera_points_project_back_to_their_pixels(sim) -> None:
    cam = DepthCamera(DEFAULT_SENSORS.camera("head"), seed=1)
    frame = cam.read(sim)
    v, u = 240, 320
    pts = frame.points_world_m(window=(u, v, u + 1, v + 1))
    assert len(pts) == 1
    np.testing.assert_allclose(frame.project(pts)[0], [u, v], atol=1e-3)
    cam.close()


def test_the_lidar_sees_the_scene_not_the_robot_and_is_seeded(sim) -> None:
    spec = DEFAULT_SENSORS.lidars[0]
    a = Lidar(spec, seed=5).scan(sim, 0.7)
    b = Lidar(spec, seed=5).scan(sim, 0.7)
    np.testing.assert_array_equal(a.points_world_m, b.points_world_m)
    r = np.linalg.norm(a.points_world_m - a.origin_world_m, axis=1)
    assert len(r) > 100 and r.max() <= spec.range_m[1] + 0.1


def test_lidar_returns_from_the_robot_itself_are_removed(sim) -> None:
    import mujoco

    m, d = sim.model, sim.data
    prefix = next(iter(sim.scene.robots.values())).prefix
    lidar = Lidar(DEFAULT_SENSORS.lidars[0], seed=0)
    robot_hits = kept = 0
    for t in np.linspace(0.0, 2.0, 20):  # half a turn of the scan plane
        scan = lidar.scan(sim, float(t))
        dirs = lidar.directions_sensor(float(t)) @ lidar.pose(sim).rotation.T
        geomid = np.zeros(len(dirs), np.int32)
        dist = np.zeros(len(dirs))
        mujoco.mj_multiRay(m, d, scan.origin_world_m.astype(float), dirs.reshape(-1),
                           np.array([1, 1, 1, 0, 0, 0], np.uint8), 1, -1, geomid, dist, None,
                           len(dirs), 30.0)
        on_robot = np.array([g >= 0 and m.body(int(m.geom_bodyid[g])).name.startswith(prefix)
                             for g in geomid])
        robot_hits += int(on_robot.sum())
        robot_pts = scan.origin_world_m + dirs[on_robot] * dist[on_robot, None]
        if len(robot_pts) and len(scan.points_world_m):
            gap = np.linalg.norm(scan.points_world_m[:, None] - robot_pts[None], axis=2)
            kept += int((gap.min(axis=1) < 1e-4).sum())
    assert robot_hits > 50  # the arm is in the scanner's view ...
    assert kept == 0        # ... and none of its returns are reported
