"""costeer run --perceive: plan and execute on fitted objects, not on the world file's poses."""

from __future__ import annotations

import json

import numpy as np
import pytest

from costeer.cli import main
from costeer.perception.perceive import perturb_priors
from costeer.world import load_world

pytestmark = pytest.mark.slow


def test_priors_are_perturbed_within_10_cm_and_30_degrees_and_furniture_is_not(kitchen) -> None:
    world = load_world(kitchen / "demo1.yaml")
    moved = {n: 0.0 for n in ("red_mug", "lab_microwave")}
    for seed in range(20):
        prior = perturb_priors(world, seed)
        assert prior.instance("lab_table").pose == world.instance("lab_table").pose
        for name in moved:
            a, b = world.instance(name).pose, prior.instance(name).pose
            d_m, d_rad = a.distance_to(b)
            assert d_m <= 0.10 + 1e-9 and d_rad <= np.radians(30) + 1e-9
            moved[name] = max(moved[name], d_m)
    assert all(m > 0.05 for m in moved.values())


def test_demo2_fits_the_mug_once_the_door_is_open_and_reaches_the_goal(kitchen, capsys) -> None:
    code = main(["run", "--world", str(kitchen / "demo2.yaml"), "--perceive", "--autonomy",
                 "auto", "--json"])
    out = capsys.readouterr().out
    assert code == 0, out
    report = json.loads(out.strip().splitlines()[-1])
    assert report["success"] and report["physics_agrees"]
    fitted = report["perception"]["fitted"]
    assert fitted["lab_microwave"]["time_s"] == 0.0  # in view from the start
    assert fitted["red_mug"]["time_s"] > 1.0          # behind the closed door until opened
    assert all(f["pos_err_m"] < 0.006 for f in fitted.values())
