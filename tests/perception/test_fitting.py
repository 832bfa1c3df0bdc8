"""Affordance fitting from a click: the mug and the microwave where they really are."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from costeer.geometry import angle_between_rotations
from costeer.perception.fitting.affordance import apply_fit, fit_instance
from costeer.perception.fitting.fit import FitError, Hint, fit_upright_cylinder
from costeer.perception.mounts import DEFAULT_SENSORS
from costeer.perception.sensors import DepthCamera

pytestmark = pytest.mark.slow


def _click(frame, xyz, rng) -> tuple[float, float]:
    """A simulated operator's click: the truth's projection plus 10-20 px of noise."""
    uv = frame.project(np.array([xyz]))[0]
    angle = rng.uniform(0, 2 * np.pi)
    return tuple(uv + rng.uniform(10, 20) * np.array([np.cos(angle), np.sin(angle)]))


def _errors(fit, truth) -> tuple[float, float]:
    pos = float(np.linalg.norm(fit.T_world_object.translation_m - truth.translation_m))
    return pos, angle_between_rotations(fit.T_world_object.rotation, truth.rotation)


@pytest.fixture(scope="module")
def frame(sim):
    cam = DepthCamera(DEFAULT_SENSORS.camera("head"), seed=3)
    yield cam.read(sim)
    cam.close()


def test_the_mug_is_fitted_within_5_mm_from_a_noisy_click(sim, frame) -> None:
    world = sim.scene.world
    truth = world.instance("red_mug").pose
    rng = np.random.default_rng(0)
    for seed in range(3):
        uv = _click(frame, truth.translation_m + np.array([0, 0, 0.05]), rng)
        fit = fit_instance(world, "red_mug", frame, uv, seed=seed)
        pos, rot = _errors(fit, truth)
        assert pos < 0.005 and fit.observed["yaw"] and rot < np.radians(6.0)
        assert abs(fit.params["radius"] - 0.035) < 0.004


def test_the_microwave_is_fitted_within_5_mm_and_2_degrees(sim, frame) -> None:
    world = sim.scene.world
    truth = world.instance("lab_microwave").pose
    rng = np.random.default_rng(1)
    for seed in range(3):
        uv = _click(frame, truth.translation_m + np.array([0, 0, 0.15]), rng)
        fit = fit_instance(world, "lab_microwave", frame, uv, seed=seed)
        pos, rot = _errors(fit, truth)
        assert pos < 0.005 and rot < np.radians(2.0)
        assert abs(fit.params["width"] - 0.50) < 0.01 and abs(fit.params["height"] - 0.30) < 0.01


def test_a_turned_microwave_and_a_moved_mug_are_found_where_they_are(tmp_path) -> None:
    from tests.perception.conftest import DEMO1

    from costeer.sim import open_world

    doc = yaml.safe_load(DEMO1.read_text())
    doc["instances"]["lab_microwave"]["pose"] = {"xyz": [0.78, 0.08, 0.72],
                                                 "rpy": [0, 0, 3.1416 - 0.35]}
    doc["instances"]["red_mug"]["pose"] = {"xyz": [0.68, -0.33, 0.72], "rpy": [0, 0, 1.2]}
    path = tmp_path / "moved.yaml"
    path.write_text(yaml.safe_dump(doc))
    sim = open_world(path)
    cam = DepthCamera(DEFAULT_SENSORS.camera("head"), seed=4)
    frame = cam.read(sim)
    rng = np.random.default_rng(2)
    for name, lift, tol_rad in (("lab_microwave", 0.15, np.radians(2.0)),
                                ("red_mug", 0.05, np.radians(8.0))):
        truth = sim.scene.world.instance(name).pose
        fit = fit_instance(sim.scene.world, name, frame,
                           _click(frame, truth.translation_m + np.array([0, 0, lift]), rng))
        pos, rot = _errors(fit, truth)
        assert pos < 0.006 and rot < tol_rad, (name, pos, np.degrees(rot))
    cam.close()


def test_an_accepted_fit_moves_the_instance_in_the_world(sim, frame) -> None:
    world = sim.scene.world
    truth = world.instance("red_mug").pose
    prior = world.with_instance_pose("red_mug", truth @ type(truth).from_xyz_rpy([0.08, 0.05, 0]))
    click = _click(frame, truth.translation_m + np.array([0, 0, 0.05]), np.random.default_rng(5))
    fit = fit_instance(prior, "red_mug", frame, click)
    fitted = apply_fit(prior, "red_mug", fit)
    assert np.linalg.norm(fitted.instance("red_mug").pose.translation_m
                          - truth.translation_m) < 0.005
    assert fitted.instance("red_mug").properties["radius"] == pytest.approx(0.035, abs=0.004)


def test_a_click_on_empty_floor_says_no_object_is_there(frame) -> None:
    points = frame.points_world_m()
    floor = Hint(frame.T_world_camera.translation_m, np.array([0.3, 0.9, -0.6]))
    with pytest.raises(FitError):
        fit_upright_cylinder(points, floor, radius_m=(0.02, 0.05), height_m=(0.05, 0.15))
