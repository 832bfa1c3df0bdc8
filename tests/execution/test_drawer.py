"""The drawer demo (issue 10): open the drawer by its handle, put the mug in, push it shut.

Real planner (Fast Downward), real motion check (Drake), real physics (MuJoCo). The drawer's
slide position and the mug's pose are read from the simulation after every physics step.
"""

from __future__ import annotations

import numpy as np
import pytest

from costeer.motion.feasibility import check_and_repair
from costeer.objects import link_poses, object_models
from costeer.pipeline import plan_task
from costeer.run import RunSetup, run_task

from .furniture import inputs, record_objects

PLAN = ["_drawer_unit.open(drawers, edan_arm)",
        "_container.grasp(lab_table, red_mug, edan_arm)",
        "_drawer_unit.place(drawers, red_mug, edan_arm)",
        "_drawer_unit.close(drawers, edan_arm)"]


def test_the_drawer_world_plans_open_take_place_close():
    world, library = inputs("drawer")
    task = plan_task(world, library)
    assert task.found
    assert [str(a) for a in task.sct.plan] == PLAN
    pull = [s for s in task.sct.states if s.operation == "local_axis_motion"
            and s.action_index == 0 and s.transition.threshold == pytest.approx(0.17)]
    assert len(pull) == 1 and pull[0].mapping.kind == "axis_1d"


@pytest.mark.slow
def test_the_check_accepts_the_plan_that_runs():
    world, library = inputs("drawer")
    report = check_and_repair(world, library)
    assert report.ok, report.attempts[-1].reason
    assert list(report.attempts[-1].plan) == PLAN


@pytest.mark.slow
@pytest.mark.parametrize("autonomy", ["auto", "shared", "mixed"])
def test_the_mug_ends_in_the_shut_drawer(monkeypatch, autonomy):
    rows = record_objects(monkeypatch)
    world, library = inputs("drawer")
    report = run_task(RunSetup(autonomy=autonomy, seed=0, recover=False), world, library)
    r = report.result
    assert r.success and r.goal_satisfied and report.physics_agrees, r.fault
    assert report.plan == PLAN
    slide = np.array([row["drawers"].joints_q["drawer_slide"] for row in rows])
    assert rows[0]["drawers"].joints_q["drawer_slide"] == pytest.approx(0.0, abs=1e-3)
    assert slide.max() >= 0.16  # pulled out by the handle (threshold 0.17, stroke 0.22)
    assert slide[-1] < 0.01  # pushed shut (the catch holds it)
    end = rows[-1]
    model = object_models(world)["drawers"]
    T_drawer = link_poses(model, end["drawers"].T_world_object, end["drawers"].joints_q)["drawer"]
    p = T_drawer.inverse().transform_point(end["red_mug"].T_world_object.translation_m)
    region = next(g for g in model.regions if g.name == "drawer")
    lo = np.array([float(v) for v in region.min_m])
    hi = np.array([float(v) for v in region.max_m])
    assert np.all(p >= lo) and np.all(p <= hi), p  # inside the drawer's box
    print(f"{autonomy}: {r.sim_time_s:.1f} s simulated, slide max {slide.max():.3f} m, "
          f"end {slide[-1] * 1000:.1f} mm")

