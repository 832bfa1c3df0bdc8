"""``costeer bench ik`` measures what it says: seeded reachable targets that costeer's IK
solves, and a success rate that counts only targets reached (checked by forward kinematics
with the same rule for every method)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

from costeer.cli import main
from costeer.geometry import Pose
from costeer.motion import KinematicModel, LinkFrame

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"


def _benchmark(name: str) -> ModuleType:
    if str(BENCHMARKS) not in sys.path:
        sys.path.insert(0, str(BENCHMARKS))  # benchmarks import their _common module
    spec = importlib.util.spec_from_file_location(f"bench_{name}_under_test",
                                                  BENCHMARKS / f"{name}.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def ik() -> ModuleType:
    return _benchmark("ik")


def test_bench_ik_solves_its_reachable_targets_and_reports_every_method(tmp_path, capsys) -> None:
    out = tmp_path / "ik.json"
    assert main(["bench", "ik", "--targets", "3", "--robot", "panda", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["targets"] == 3 and data["seed"] == 0
    panda = data["robots"]["panda"]
    assert set(panda) == {"ik", "trajectory5", "baseline_drake_ik", "mink"}
    # The targets are FK of configurations within the limits: costeer's IK reaches them all.
    assert panda["ik"]["success_rate"] == 1.0
    assert panda["trajectory5"]["success_rate"] == 1.0
    for figures in panda.values():
        assert figures["success_rate"] in {0.0, 1 / 3, 2 / 3, 1.0}  # whole targets, of 3
        assert 0.0 < figures["cpu_median_ms"] and 0.0 < figures["median_ms"] <= figures["max_ms"]
    assert 0.0 <= panda["baseline_drake_ik"]["solver_success_rate"] <= 1.0
    assert "cpu median ms" in capsys.readouterr().out


def test_targets_are_seeded_reachable_hand_poses(ik, panda: KinematicModel) -> None:
    hand = LinkFrame(panda.description.hand_link)
    a, b = ik._targets(panda, hand, 4, seed=0), ik._targets(panda, hand, 4, seed=0)
    other = ik._targets(panda, hand, 4, seed=1)
    assert all(x.isclose(y) for x, y in zip(a, b, strict=True))
    assert not any(x.isclose(y, atol_m=1e-3) for x, y in zip(a, other, strict=True))
    spread_m = np.ptp([T.translation_m for T in a], axis=0)
    assert spread_m.max() > 0.05  # not one pose four times


def test_every_method_fails_a_target_out_of_reach(ik, panda: KinematicModel) -> None:
    """3 m ahead of the wheelchair no configuration reaches: each method counts a failure
    (mink after its whole step budget), so a success rate is never a count of attempts."""
    hand = LinkFrame(panda.description.hand_link)
    far = [Pose.from_xyz_rpy([3.0, 0.0, 1.0])]
    ik_figures, trajectory = ik.run_costeer(panda, hand, far)
    assert ik_figures["success_rate"] == 0.0 and trajectory["success_rate"] == 0.0
    assert ik.run_drake_baseline(panda, hand, far)["success_rate"] == 0.0
    mink = ik.run_mink(panda, hand, far)
    assert mink["success_rate"] == 0.0 and mink["median_steps"] == ik.MINK_STEPS
