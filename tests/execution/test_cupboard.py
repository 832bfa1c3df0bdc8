"""The cupboard demo (issue 10): open the door by its handle, put the mug on the shelf.

Real planner (Fast Downward), real motion check (Drake), real physics (MuJoCo). The door
swings with ``rotate_about`` about the hinge: the actuated frame is a frame of the hand that
lies on the hinge axis while the hand holds the handle. The door's angle and the mug's pose
are read from the simulation after every physics step.
"""

from __future__ import annotations

import numpy as np
import pytest

from costeer.motion.feasibility import check_and_repair
from costeer.objects import object_models
from costeer.pipeline import plan_task
from costeer.run import RunSetup, run_task

from .furniture import inputs, record_objects

PLAN = ["_cupboard.open(cupboard, edan_arm)",
        "_container.grasp(lab_table, red_mug, edan_arm)",
        "_cupboard.place(cupboard, red_mug, edan_arm)"]
SWING_RAD = 1.35
"""The ``threshold`` of ``_cupboard.open``'s swing."""


def test_the_cupboard_world_plans_open_take_place_with_a_swing_about_the_hinge():
    world, library = inputs("cupboard")
    task = plan_task(world, library)
    assert task.found
    assert [str(a) for a in task.sct.plan] == PLAN
    swing = [s for s in task.sct.states if s.operation == "rotate_about"]
    assert len(swing) == 1
    s = swing[0]
    assert s.mapping.kind == "coupled_rotation" and s.mapping.axis == "z"
    assert s.transition.kind == "angle_reached"
    assert s.transition.threshold == pytest.approx(SWING_RAD)
    assert s.motion_ref.link == "panda_hand"  # the hand's frame on the hinge axis
    hinge = s.target.frame.pose_world
    door = object_models(world)["cupboard"]
    T_cupboard = world.instances["cupboard"].pose
    # the target is the template's hinge frame: on the door's hinge line, Z along the opening
    expected = T_cupboard @ door.frames["hinge"]
    assert np.allclose(hinge.translation_m, expected.translation_m, atol=1e-6)


@pytest.mark.slow
def test_the_check_accepts_the_plan_that_runs():
    world, library = inputs("cupboard")
    report = check_and_repair(world, library)
    assert report.ok, report.attempts[-1].reason
    assert list(report.attempts[-1].plan) == PLAN


@pytest.mark.slow
def test_the_check_accepts_the_cupboard_moved_where_the_door_is_left_at_the_threshold():
    # moved 3 cm towards the arm's side and turned 0.05 rad: with a 1.2 rad swing the check
    # rejected the mug's pre-place (link 6 in the door) while the run brushed the door aside
    from dataclasses import replace

    from costeer.geometry import Pose

    world, library = inputs("cupboard")
    inst = world.instances["cupboard"]
    moved = Pose.from_xyz_rpy([0.03, -0.03, 0.0], [0.0, 0.0, 0.05])
    T = Pose(inst.pose.rotation @ moved.rotation, inst.pose.translation_m + moved.translation_m)
    world = replace(world, instances={**world.instances, "cupboard": replace(inst, pose=T)})
    report = check_and_repair(world, library)
    assert report.ok, report.attempts[-1].reason
    checked = report.attempts[-1].report
    assert checked is not None
    swing = next(s for s in checked.states if s.operation == "rotate_about")
    after = [s for s in checked.states if s.index > swing.index and s.parts]
    assert after and all(abs(v - SWING_RAD) < 1e-3 for s in after for (_, j, v) in s.parts
                         if j == "door_hinge")


@pytest.mark.slow
def test_the_cupboard_moved_towards_the_user_is_feasible_as_the_recovery_runs_it():
    # (-3 cm, +3 cm, -0.05 rad): the back-off after the swing is out of reach by a few
    # degrees in the check as at the run's entry check; the run's recovery takes the mug from
    # there, and the check checks that continuation (from the facts then: the door open)
    from dataclasses import replace

    from costeer.geometry import Pose

    world, library = inputs("cupboard")
    inst = world.instances["cupboard"]
    moved = Pose.from_xyz_rpy([-0.03, 0.03, 0.0], [0.0, 0.0, -0.05])
    T = Pose(inst.pose.rotation @ moved.rotation, inst.pose.translation_m + moved.translation_m)
    world = replace(world, instances={**world.instances, "cupboard": replace(inst, pose=T)})
    report = check_and_repair(world, library)
    assert report.ok, report.attempts[-1].reason
    reason = report.attempts[-1].reason
    assert reason.startswith("feasible after a recovery: state 6 (local_axis_motion)"), reason
    assert [str(a) for a in report.task.sct.plan] == PLAN  # execution starts with this plan


@pytest.mark.slow
@pytest.mark.parametrize("autonomy", ["auto", "shared", "mixed"])
def test_the_mug_ends_on_the_shelf_behind_the_open_door(monkeypatch, autonomy):
    rows = record_objects(monkeypatch)
    world, library = inputs("cupboard")
    report = run_task(RunSetup(autonomy=autonomy, seed=0, recover=False), world, library)
    r = report.result
    assert r.success and r.goal_satisfied and report.physics_agrees, r.fault
    assert report.plan == PLAN
    door = np.array([row["cupboard"].joints_q["door_hinge"] for row in rows])
    assert abs(door[0]) < 0.01  # the magnetic catch held it shut at the start
    assert door.max() >= SWING_RAD - 0.1  # swung open by the hand
    assert door[-1] >= np.radians(60)  # and it stays open
    # the swing stops where its threshold fired, where the check has the door (a set-point
    # handed on carried it 3 deg further): the door rests there until the place
    rested = float(np.median(door[door >= SWING_RAD - 0.1]))
    assert abs(rested - SWING_RAD) < 0.025, np.degrees(rested)  # shared: 0.7 deg short
    # the place pushes it less than 3.5 deg (seed 0: auto 2.0, shared 2.9, mixed 2.4 with the
    # planned grip's correction, mixed 2.2 without; an open issue, docs/execution.md)
    assert door[-1] - rested < np.radians(3.5), np.degrees(door[-1] - rested)
    model = object_models(world)["cupboard"]
    end = rows[-1]
    T_cupboard = end["cupboard"].T_world_object
    p = T_cupboard.inverse().transform_point(end["red_mug"].T_world_object.translation_m)
    shelf = next(s for s in model.supports if s.name == "shelf")
    assert float(shelf.x_m[0]) <= p[0] <= float(shelf.x_m[1])
    assert float(shelf.y_m[0]) <= p[1] <= float(shelf.y_m[1])
    assert p[2] == pytest.approx(float(shelf.z_m), abs=0.005)  # standing on the shelf
    print(f"{autonomy}: {r.sim_time_s:.1f} s simulated, door max {np.degrees(door.max()):.1f}"
          f" deg, end {np.degrees(door[-1]):.1f} deg")
