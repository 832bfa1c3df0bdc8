"""``costeer.run``: one composition of a run for the CLI, the station and the robot side.

Real planner, real MuJoCo kitchen (demo 1); the executors are built, not run (``costeer run``
end to end is ``test_run_cli.py``).
"""

from __future__ import annotations

import threading

import pytest

from costeer.errors import InputError
from costeer.execution import ScheduleEntry, SimulatedUser
from costeer.geometry import Pose
from costeer.pipeline import load_inputs, plan_task
from costeer.resources import default_cats, library_dir
from costeer.run import NoPlan, RunSetup, build_executor, default_schedule, run_task
from costeer.world import WorldState, parse_formula

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def kitchen():  # type: ignore[no-untyped-def]
    from costeer.sim import Simulation, build_scene

    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo1.yaml", default_cats())
    task = plan_task(world, library)
    assert task.sct is not None
    return world, library, task.sct, Simulation(build_scene(world))


def test_mixed_autonomy_hands_each_cats_later_blocks_to_the_automaton(kitchen) -> None:
    world, library, sct, sim = kitchen
    ex = build_executor(RunSetup(autonomy="mixed", plan_motions=False), sct, world, sim,
                        library=library, user=SimulatedUser(0))
    assert ex.arbiter.active == "user"
    schedule = ex.arbiter.schedule
    assert schedule == default_schedule(sct) and schedule
    for action in {b.action_index for b in sct.blocks}:
        blocks = [b for b in sct.blocks if b.action_index == action]
        assert ex.arbiter.scheduled(blocks[0].first) == "user"
        for b in blocks[1:]:
            assert all(ex.arbiter.scheduled(i) == "auto" for i in range(b.first, b.last + 1))
    given = (ScheduleEntry(0, 1, "auto"),)
    assert RunSetup(autonomy="mixed", schedule=given).schedule_for(sct) == given
    assert RunSetup(autonomy="shared", schedule=given).schedule_for(sct) == ()


def test_a_schedule_outside_the_sct_is_bad_input(kitchen) -> None:
    _, _, sct, _ = kitchen
    n = len(sct.states)
    with pytest.raises(InputError, match=f"the SCT has {n} states"):
        RunSetup(autonomy="mixed", schedule=(ScheduleEntry(n - 1, n, "auto"),)).schedule_for(sct)


def test_the_executor_keeps_the_robot_in_its_workspace_and_steers_as_set(kitchen) -> None:
    world, library, sct, sim = kitchen
    setup = RunSetup(autonomy="auto", rate_hz=250.0, max_time_s=30.0, plan_motions=False)
    ex = build_executor(setup, sct, world, sim, library=library)
    assert ex.arbiter.active == "auto" and ex.motion is None
    assert ex.config.rate_hz == 250.0 and ex.config.max_time_s == 30.0
    box = ex.config.limits.workspace
    assert box is not None
    home = ex.robot.frame_pose(ex.robot.info.hand_frame)
    assert box.contains(home)  # the box is placed where the world puts the robot
    far = Pose.from_xyz_rpy([0.0, 0.0, 5.0]) @ home
    assert not box.contains(far)


def test_recovery_reads_the_scene_and_replans_on_the_belief_of_the_moment(kitchen) -> None:
    world, library, sct, sim = kitchen
    beliefs = []

    def belief():  # type: ignore[no-untyped-def]
        beliefs.append(1)
        return world

    lock = threading.RLock()
    ex = build_executor(RunSetup(plan_motions=False), sct, world, sim, library=library,
                        belief=belief, lock=lock)
    assert ex.recovery is not None
    start = WorldState.initial(world)
    facts = ex.recovery.estimate(start)
    assert facts == frozenset(start.facts)  # nothing has moved yet
    assert not beliefs
    again = ex.recovery.replan(start)
    assert beliefs and again is not None and again.plan == sct.plan
    assert again.goal == sct.goal
    with pytest.raises(ValueError, match="library"):
        build_executor(RunSetup(), sct, world, sim)
    no_recovery = build_executor(RunSetup(recover=False, plan_motions=False), sct, world, sim)
    assert no_recovery.recovery is None


def test_run_task_without_a_plan_raises_no_plan(kitchen) -> None:
    world, library, _, _ = kitchen
    impossible = parse_formula("(and (on red_mug lab_microwave) (not (on red_mug lab_microwave)))")
    with pytest.raises(NoPlan, match="no plan"):
        run_task(RunSetup(), world, library, impossible)
