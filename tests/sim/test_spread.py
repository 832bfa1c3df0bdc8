"""Wide scenes: the documented regions, free of overlaps, on the table, model error only in the
simulated truth; and the same seeds give the same outcomes on a Ray cluster as without."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.sim import sample_wide_scene
from costeer.sim.spread import touching_in_simulation
from costeer.world import load_world


def _yaw(pose) -> float:  # type: ignore[no-untyped-def]
    return math.atan2(pose.rotation[1, 0], pose.rotation[0, 0])


def _angle(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


@pytest.mark.parametrize("demo", [1, 2])
def test_wide_scenes_stay_in_their_regions_free_and_on_the_table(kitchen, demo) -> None:
    world = load_world(kitchen / f"demo{demo}.yaml")
    micro0, mug0 = world.instances["lab_microwave"].pose, world.instances["red_mug"].pose
    table = world.instances["lab_table"]
    assert table.pose is not None
    half = np.array([table.properties["depth"], table.properties["width"]]) / 2
    mug_yaws, micro_dx = [], []
    for seed in range(40):
        scene = sample_wide_scene(world, seed, touching=None)
        again = sample_wide_scene(world, seed, touching=None)
        micro, mug = scene.world.instances["lab_microwave"].pose, \
            scene.world.instances["red_mug"].pose
        assert np.allclose(micro.translation_m, again.world.instances["lab_microwave"]
                           .pose.translation_m)
        d = micro.translation_m - micro0.translation_m
        assert np.all(np.abs(d[:2]) <= 0.10 + 1e-9) and d[2] == pytest.approx(0.0)
        assert abs(_angle(_yaw(micro) - _yaw(micro0))) <= math.radians(25) + 1e-9
        micro_dx.append(d[0])
        # microwave corners on the table
        R = micro.rotation[:2, :2]
        D, W = 0.36, 0.50
        for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            corner = micro.translation_m[:2] + R @ np.array([sx * D / 2, sy * W / 2])
            assert np.all(np.abs(corner - table.pose.translation_m[:2]) <= half)
        if demo == 1:  # the mug on the table: its own region, any yaw, clear of the microwave
            dm = mug.translation_m - mug0.translation_m
            assert np.all(np.abs(dm[:2]) <= 0.10 + 1e-9)
            mug_yaws.append(_yaw(mug))
            local = R.T @ (mug.translation_m[:2] - micro.translation_m[:2])
            outside = np.maximum(np.abs(local) - np.array([D / 2, W / 2]), 0.0)
            assert np.linalg.norm(outside) >= 0.035  # the mug's body does not overlap it
        else:  # inside the microwave: carried with it
            local = np.linalg.inv(micro.as_matrix()) @ mug.as_matrix()
            local0 = np.linalg.inv(micro0.as_matrix()) @ mug0.as_matrix()
            assert np.allclose(local[:2, 3], local0[:2, 3], atol=0.0215)
    assert np.ptp(micro_dx) > 0.12  # the region is used, not a few cm around the pose
    if mug_yaws:
        assert np.ptp(mug_yaws) > math.pi


def test_model_error_is_in_the_truth_only(kitchen) -> None:
    world = load_world(kitchen / "demo1.yaml")
    factors = []
    for seed in range(30):
        scene = sample_wide_scene(world, seed, touching=None)
        nominal = scene.world.instances["lab_microwave"].properties
        truth = scene.truth.instances["lab_microwave"].properties
        assert nominal["open_button_force"] == world.instances["lab_microwave"].properties[
            "open_button_force"] == 4.0
        k = truth["open_button_force"] / 4.0
        assert 0.75 <= k <= 1.25 and scene.scales["lab_microwave"]["open_button_force"] == k
        assert truth["door_torque_shut"] / 0.35 == pytest.approx(truth["door_torque_open"] / 0.12)
        assert scene.truth.instances["red_mug"].pose.as_matrix() == pytest.approx(
            scene.world.instances["red_mug"].pose.as_matrix())
        factors.append(k)
    assert min(factors) < 0.85 and max(factors) > 1.15


def test_footprints_overlap_by_geometry() -> None:
    from costeer.sim.footprint import Footprint, inside, overlap

    box = Footprint(np.zeros(2), 0.0, (0.2, 0.1))
    turned = Footprint(np.array([0.33, 0.0]), math.radians(45), (0.1, 0.1))
    assert overlap(box, turned, 0.0)  # its corner reaches x = 0.33 - 0.141 < 0.2
    assert not overlap(box, Footprint(np.array([0.36, 0.0]), math.radians(45), (0.1, 0.1)), 0.0)
    disc = Footprint(np.array([0.0, 0.14]), radius_m=0.05)
    assert overlap(box, disc, 0.0) and not overlap(box, disc, -0.02)
    table = Footprint(np.zeros(2), 0.0, (0.5, 0.5))
    assert inside(box, table, 0.01) and not inside(Footprint(np.array([0.45, 0.0]),
                                                             radius_m=0.06), table, 0.0)


def test_nothing_stands_where_the_arm_rests(kitchen) -> None:
    world = load_world(kitchen / "demo1.yaml")
    micro = world.instances["lab_microwave"].pose
    pushed = world.with_instance_pose("lab_microwave", Pose.from_xyz_rpy(
        micro.translation_m - np.array([0.10, 0.0, 0.0]), micro.rpy))
    assert touching_in_simulation(world) == []
    assert ("edan_arm", "lab_microwave") in touching_in_simulation(pushed)
    for seed in (1, 4):  # seeds whose first draws put the microwave on the resting hand
        scene = sample_wide_scene(world, seed)
        assert scene.draws > 1 and touching_in_simulation(scene.world) == []


@pytest.mark.slow
def test_a_sweep_on_a_local_ray_cluster_gives_the_same_outcomes(tmp_path, capsys) -> None:
    pytest.importorskip("ray")
    from costeer.cli import main

    args = ["bench", "execute", "--spread", "wide", "--demos", "3", "--sources", "auto",
            "--runs", "2"]
    plain, ray = tmp_path / "plain.json", tmp_path / "ray.json"
    assert main([*args, "--json", str(plain)]) in (0, None)
    assert main([*args, "--cluster", "local", "--jobs", "2", "--json", str(ray)]) in (0, None)
    capsys.readouterr()

    def outcomes(path):  # type: ignore[no-untyped-def]
        (cell,) = json.loads(path.read_text())["results"]
        assert cell["runs"] == 2 and cell["spread"] == "wide" and cell["robot"] == "panda"
        return [(s["seed"], s["success"], s["rejected"], s["cause"]) for s in cell["per_seed"]]

    assert outcomes(plain) == outcomes(ray)
