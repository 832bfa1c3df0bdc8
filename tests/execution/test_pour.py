"""Pouring (issue 4): ``_bottle.pour`` plans with Fast Downward and runs in the MuJoCo kitchen.

The properties are read from the simulation's ground truth, sampled after every executor
tick: the bottle's tilt (angle between its axis and the vertical) and the world position of
its ``tip`` site. Liquid is not simulated; a pour is the tilt of the bottle with its mouth
over the cup (``docs/pouring.md``).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from costeer.execution import ticks
from costeer.pipeline import load_inputs, plan_task
from costeer.resources import default_cats, library_dir
from costeer.run import RunSetup, run_task
from costeer.sim.simulation import Simulation

BOTTLE, CUP = "green_bottle", "red_cup"
TILT_LIMIT_RAD = 1.6
POUR_ANGLE_RAD = 1.35
LIMIT_SLACK_RAD = 0.02
"""The limit bounds the set-point; the measured bottle may lag or lead it by tracking error."""
TIP_DRIFT_M = 0.01


def _inputs():  # type: ignore[no-untyped-def]
    return load_inputs(library_dir() / "kitchen" / "pour.yaml", default_cats())[:2]


def _record(monkeypatch) -> list[tuple[float, int, str, float, np.ndarray]]:  # type: ignore[no-untyped-def]
    """Rows (time, state index, operation, tilt [rad], tip position [m]) after every tick."""
    rows: list[tuple[float, int, str, float, np.ndarray]] = []
    current = {"state": -1, "op": ""}
    once, step = ticks.Tick.once, Simulation.step

    def tick_once(self):  # type: ignore[no-untyped-def]
        current["state"], current["op"] = self.state.index, self.state.operation
        return once(self)

    def sim_step(self, duration_s):  # type: ignore[no-untyped-def]
        step(self, duration_s)
        axis = self.body_pose(BOTTLE).axis("z")
        tilt = float(np.arccos(np.clip(axis[2], -1.0, 1.0)))
        tip = self.frame_pose(f"{BOTTLE}/tip").translation_m.copy()
        rows.append((self.time_s, current["state"], current["op"], tilt, tip))

    monkeypatch.setattr(ticks.Tick, "once", tick_once)
    monkeypatch.setattr(Simulation, "step", sim_step)
    return rows


def _pour_rows(rows):  # type: ignore[no-untyped-def]
    return [r for r in rows if r[2] == "rotate_about"]


def test_pour_plans_with_fast_downward_and_the_sct_has_a_limited_coupled_rotation():
    world, library = _inputs()
    task = plan_task(world, library)
    assert task.found
    assert [str(a) for a in task.sct.plan] == [
        f"_container.grasp(lab_table, {BOTTLE}, edan_arm)",
        f"_bottle.pour({BOTTLE}, {CUP}, edan_arm)"]
    pour = [s for s in task.sct.states if s.operation == "rotate_about"]
    assert len(pour) == 1
    s = pour[0]
    assert s.mapping.kind == "coupled_rotation" and s.mapping.axis == "-x"
    assert s.constraint.kind == "orientation_limit"
    assert s.constraint.params["max_angle_rad"] == pytest.approx(TILT_LIMIT_RAD)
    assert s.transition.kind == "angle_reached"
    assert s.transition.threshold == pytest.approx(POUR_ANGLE_RAD)
    assert s.motion_ref.anchor == BOTTLE and s.motion_ref.link is None


@pytest.mark.slow
@pytest.mark.parametrize("autonomy", ["auto", "shared"])
def test_pour_reaches_the_goal_within_the_tilt_limit_about_the_tip(monkeypatch, autonomy):
    rows = _record(monkeypatch)
    world, library = _inputs()
    report = run_task(RunSetup(autonomy=autonomy, seed=0, recover=False), world, library)
    r = report.result
    assert r.success and r.goal_satisfied and report.physics_agrees, r.fault
    assert "(filled red_cup)" in r.final_facts
    pour = _pour_rows(rows)
    tilts = np.array([row[3] for row in rows])
    assert tilts.max() <= TILT_LIMIT_RAD + LIMIT_SLACK_RAD
    # it did pour (the transition measures the turn from entry; the tilt here is absolute)
    assert max(row[3] for row in pour) >= POUR_ANGLE_RAD - 0.02
    tips = np.array([row[4] for row in pour])
    drift = np.linalg.norm(tips - tips[0], axis=1).max()
    assert drift < TIP_DRIFT_M  # turned about the tip
    print(f"{autonomy}: max tilt {tilts.max():.4f} rad, tip drift {drift * 1000:.1f} mm")
    # the mouth is over the cup's opening while pouring
    sim_cup = np.array(world.instances[CUP].pose.translation_m)
    radius = float(world.instances[CUP].properties["radius"])
    assert np.linalg.norm(tips[:, :2] - sim_cup[:2], axis=1).max() < radius
    assert rows[-1][3] < 0.1  # set upright again


@pytest.mark.slow
def test_the_tilt_limit_holds_while_the_stick_keeps_pushing(monkeypatch):
    """The pour state is made endless (its threshold unreachable, an 8 s timeout): the
    Automaton pushes the stick fully down the whole time (3.2 rad worth at 0.4 rad/s), and
    the orientation limit alone keeps the bottle from tipping over."""
    import costeer.pipeline as pipeline

    plan = pipeline.plan_task

    def endless_pour(*args, **kwargs):  # type: ignore[no-untyped-def]
        task = plan(*args, **kwargs)
        states = tuple(
            dataclasses.replace(s, transition=dataclasses.replace(
                s.transition, threshold=10.0, timeout_s=8.0))
            if s.operation == "rotate_about" else s for s in task.sct.states)
        return dataclasses.replace(task, sct=dataclasses.replace(task.sct, states=states))

    monkeypatch.setattr(pipeline, "plan_task", endless_pour)
    rows = _record(monkeypatch)
    world, library = _inputs()
    report = run_task(RunSetup(autonomy="auto", recover=False), world, library)
    fault = report.result.fault
    assert fault is not None and fault.kind == "timeout", fault
    pour = _pour_rows(rows)
    assert pour and pour[-1][0] - pour[0][0] >= 7.5  # it kept pushing the whole time
    tilts = np.array([row[3] for row in pour])
    assert tilts.max() >= TILT_LIMIT_RAD - 0.05  # it got to the limit ...
    assert tilts.max() <= TILT_LIMIT_RAD + LIMIT_SLACK_RAD  # ... and no further
    tips = np.array([row[4] for row in pour])
    drift = np.linalg.norm(tips - tips[0], axis=1).max()
    assert drift < TIP_DRIFT_M
    print(f"pushing: max tilt {tilts.max():.4f} rad (limit {TILT_LIMIT_RAD}), tip drift "
          f"{drift * 1000:.1f} mm")
