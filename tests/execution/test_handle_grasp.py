"""Demo 1 with the mug's handle towards the arm: no grasp across the body is in reach (nor any
symmetric copy that keeps the handle clear), so planning takes the mug by its handle (the
grasp set's declared alternative); the check accepts that plan on its first attempt, and the
run in MuJoCo carries it out: the grip holds (no slip) and the mug ends upright inside the
microwave. Real Fast Downward, real MuJoCo, for the Panda and the Jaco."""

from __future__ import annotations

import math

import pytest

from costeer.geometry import Pose
from costeer.motion.feasibility import check_and_repair
from costeer.pipeline import load_inputs
from costeer.resources import default_cats, library_dir

BY_HANDLE = ("_container.grasp(lab_table, red_mug, edan_arm) "
             "using red_mug.sets.grasp_by_handle")


def _turned(robot: str):  # type: ignore[no-untyped-def]
    folder = library_dir() / "kitchen" / ("jaco" if robot == "jaco" else "")
    world, library, _ = load_inputs(folder / "demo1.yaml", default_cats())
    mug = world.instances["red_mug"].pose
    assert mug is not None
    return world.with_instance_pose("red_mug", Pose.from_xyz_rpy(mug.translation_m,
                                                                 (0, 0, math.pi))), library


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["panda", "jaco"])
def test_the_handle_towards_the_arm_is_checked_and_run_by_the_handle(robot, monkeypatch):
    import costeer.sim
    from costeer.run import RunSetup, run_task

    world, library = _turned(robot)
    repair = check_and_repair(world, library)
    assert repair.ok, repair.attempts[-1].reason
    assert len(repair.attempts) == 1 and BY_HANDLE in repair.attempts[0].plan

    built: list[costeer.sim.Simulation] = []

    class Recorded(costeer.sim.Simulation):  # the run's simulation, to look at the mug after
        def __init__(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
            super().__init__(*args, **kwargs)
            built.append(self)

    monkeypatch.setattr(costeer.sim, "Simulation", Recorded)
    report = run_task(RunSetup(autonomy="auto", seed=0), world, library)
    r = report.result
    assert BY_HANDLE in report.plan
    assert r.success and r.goal_satisfied and report.physics_agrees, r.fault
    # the grip holds: nothing slipped (a recovered finger timeout is allowed: under heavy
    # load one run in four closed without the stall the state waits for, and went on)
    assert not [f for f in r.failures if f.fault.kind == "slipped"], r.failures
    assert "(on red_mug lab_microwave)" in report.physics_facts
    sim = built[-1]
    T_world_mug = sim.body_pose("red_mug")
    assert T_world_mug.axis("z")[2] > math.cos(math.radians(5))  # upright
    x, y, _ = (sim.body_pose("lab_microwave").inverse() @ T_world_mug).translation_m
    # the whole mug (radius 3.5 cm) inside the cavity, x -0.165..0.18, y -0.235..0.105 m
    assert -0.13 < x < 0.145 and -0.2 < y < 0.07, (x, y)
