"""The station's session without a browser: goals, corrections, the real executor, Stop."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from costeer.errors import GoalError, InputError
from costeer.pipeline import load_inputs
from costeer.ui.session import Session


def _wait(condition, what: str, timeout_s: float = 120.0) -> None:  # type: ignore[no-untyped-def]
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


@pytest.fixture
def demo(kitchen: Path, cats_dir: Path, request) -> Iterator[Session]:  # type: ignore[no-untyped-def]
    name = getattr(request, "param", "demo1")
    world, library, _ = load_inputs(kitchen / f"{name}.yaml", cats_dir)
    session = Session(world, library, realtime=False)
    yield session
    session.close()


@pytest.mark.parametrize("text, words", [
    ("(on red_mug", ["goal:1:"]),
    ("(on blue_mug lab_microwave)", ["blue_mug", "red_mug"]),
    ("(stacked red_mug lab_table)", ["stacked", "predicates"]),
])
def test_bad_goals_say_why(demo: Session, text: str, words: list[str]) -> None:
    with pytest.raises(GoalError) as err:
        demo.plan(text)
    for word in words:
        assert word in str(err.value)
    assert demo.task is None


def test_empty_goal_and_nothing_to_execute(demo: Session) -> None:
    with pytest.raises(InputError, match="enter a goal"):
        demo.plan("  ")
    with pytest.raises(InputError, match="plan a goal first"):
        demo.execute()


def test_a_corrected_affordance_moves_the_next_plan(demo: Session) -> None:
    task = demo.plan("(on red_mug lab_microwave)")
    assert task.sct is not None
    before = task.sct.states[3].target.frame.pose_world
    pose = demo.world.instances["lab_microwave"].pose
    shift = np.array([0.0, 0.05, 0.0])
    corrected = type(pose).from_xyz_quat(pose.translation_m + shift, pose.quat_wxyz)
    demo.move_instance("lab_microwave", corrected)
    assert demo.task is None  # the old plan is dropped: it used the old pose
    after = demo.plan("(on red_mug lab_microwave)").sct.states[3].target.frame.pose_world
    assert np.allclose(after.translation_m - before.translation_m, [0.0, 0.05, 0.0])


@pytest.mark.parametrize("demo", ["demo3"], indirect=True)
def test_autonomy_runs_the_real_executor(demo: Session) -> None:
    demo.plan("(not (enclosed lab_microwave))")
    demo.set_mode("auto")
    demo.execute()
    _wait(lambda: not demo.running, "demo 3 to finish")
    assert demo.result is not None and demo.result.success and demo.result.goal_satisfied
    assert "(enclosed lab_microwave)" not in demo.view().facts
    assert demo.sim.truth.door_angle_rad("lab_microwave") > 0.3  # physics agrees
    assert "(enclosed lab_microwave)" in demo.view().goals  # closing it is reachable now


def test_stop_ends_the_run_and_holds(demo: Session) -> None:
    demo.plan("(on red_mug lab_microwave)")
    demo.execute()  # shared control, nobody steering: state 1 waits for "go"
    _wait(lambda: demo.view().current == 1, "the path state")
    demo.stop()
    _wait(lambda: not demo.running, "the run to end")
    assert demo.result is not None and not demo.result.success
    assert "stopped by the operator" in str(demo.result.fault)
    assert demo.view().stopped
    with pytest.raises(InputError, match="plan a goal first"):
        demo.execute()  # a stopped run needs a new plan from the state reached


@pytest.mark.slow
def test_demo1_then_back_to_the_table(demo: Session) -> None:
    """Demo 1 to its goal, then demo 2's goal from the state reached (poses refitted)."""
    for goal in ("(on red_mug lab_microwave)", "(on red_mug lab_table)"):
        demo.plan(goal)
        demo.set_mode("auto")
        demo.execute()
        _wait(lambda: not demo.running, f"{goal} to finish")
        assert demo.result is not None and demo.result.success, demo.result
        assert demo.result.goal_satisfied and goal in demo.view().facts


def test_the_guide_line_names_the_keys(demo: Session) -> None:
    """Shared control: the path state asks for Space; holding it leads to keys to press."""
    from costeer.ui.view import guide_line

    demo.plan("(on red_mug lab_microwave)")
    demo.execute()
    _wait(lambda: demo.view().current == 1, "the path state")
    _wait(lambda: "hold Space" in guide_line(demo), "the guide for the path")
    assert guide_line(demo).startswith("Next (#1 reach_full_pose, t ")
    demo.stop()
    _wait(lambda: not demo.running, "the run to end")
    assert guide_line(demo) == ""
