"""Recovery tries something else: a grounding whose motion failed is not planned again.

Point robot, fake motion planner (no simulator): the planner refuses the motions of the
groundings it is told to refuse; the recovery's planner offers the press task under two
groundings and honours the exclusions it is given, like ``plan_task(..., exclude=...)``.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from costeer.execution import Arbiter, Automaton, CallbackRecovery, EventLog, Executor
from costeer.symbolic.plan import GroundedAction

from .scenario import press_robot, press_sct
from .test_planned_motion import DetourPlanner

GROUNDINGS = (GroundedAction("_box.press", ("box", "bot")),
              GroundedAction("_box.press", ("box2", "bot")))


def _sct(grounding: GroundedAction):  # type: ignore[no-untyped-def]
    sct = press_sct()
    states = tuple(replace(s, action=grounding.action, args=grounding.args, action_index=0)
                   for s in sct.states)
    return replace(sct, states=states, plan=(grounding,))


class RefusingPlanner(DetourPlanner):
    """Refuses every motion of the groundings in ``refuse`` (by their box argument)."""

    def __init__(self, robot, refuse):  # type: ignore[no-untyped-def]
        super().__init__(robot)
        self.refuse = refuse
        self.current = GROUNDINGS[0]

    def plan(self, request):  # type: ignore[no-untyped-def]
        self.ok = self.current not in self.refuse
        return super().plan(request)


def _replanner(planner, asked):  # type: ignore[no-untyped-def]
    """A replan callback: the first grounding not excluded (None when none is left), each
    call's exclusions recorded in ``asked``."""

    def replan(state, exclude):  # type: ignore[no-untyped-def]
        asked.append(tuple(str(g) for g in exclude))
        left = [g for g in GROUNDINGS if all(str(g) != str(e) for e in exclude)]
        if not left:
            return None
        planner.current = left[0]
        return _sct(left[0])

    return replan


def _run(refuse):  # type: ignore[no-untyped-def]
    robot = press_robot()
    planner = RefusingPlanner(robot, refuse)
    asked: list[tuple[str, ...]] = []
    recovery = CallbackRecovery(lambda believed: believed.facts, _replanner(planner, asked))
    ex = Executor(_sct(GROUNDINGS[0]), robot, Arbiter(None, Automaton(), initial="auto"),
                  log=EventLog(), motion=planner, recovery=recovery)
    return ex.run(), ex, asked


def test_the_failed_grounding_is_excluded_and_the_next_plan_uses_another() -> None:
    result, ex, asked = _run(refuse={GROUNDINGS[0]})
    assert result.success and result.recoveries == 1, result.fault
    assert asked == [("_box.press(box, bot)",)]
    (failure,) = result.failures
    assert failure.state_index == 1 and failure.action == "_box.press(box, bot)"
    assert failure.fault.kind == "motion_not_planned" and failure.excluded
    assert ex.log.of("replanned")[0]["excluded"] == ["_box.press(box, bot)"]


def test_when_the_alternatives_run_out_the_error_names_the_first_failure_and_each_reason(
) -> None:
    result, ex, asked = _run(refuse=set(GROUNDINGS))
    assert not result.success and result.recoveries == 2
    assert asked == [("_box.press(box, bot)",),
                     ("_box.press(box, bot)", "_box.press(box2, bot)")]
    fault = result.fault
    assert fault is not None and fault.state_index == 1 and not fault.recoverable
    text = str(fault)
    assert text.startswith("motion_not_planned in state 1")
    assert "state 1 (_box.press(box, bot)): motion_not_planned" in text
    assert "failed first" in text
    assert "attempt 2: state 1 (_box.press(box2, bot)): motion_not_planned" in text
    assert "no plan avoiding _box.press(box, bot), _box.press(box2, bot)" in text
    assert [f.action for f in result.failures] == ["_box.press(box, bot)",
                                                   "_box.press(box2, bot)"]
    assert ex.log.of("replan_failed")[0]["excluded"] == ["_box.press(box, bot)",
                                                         "_box.press(box2, bot)"]


def _two_mugs(folder):  # type: ignore[no-untyped-def]
    """Demo 1 with a second mug, and a grasp CAT that also makes ``(taken_from ?surface)``
    true: a goal either mug satisfies (written to ``folder``; the library is not edited)."""
    import re
    import shutil
    from pathlib import Path

    from costeer.pipeline import load_inputs, parse_goal

    kitchen = Path(__file__).resolve().parents[2] / "library" / "kitchen"
    text = (kitchen / "demo1.yaml").read_text()
    red = text[text.index("  red_mug:"):text.index("init:")]
    blue, n = re.subn(r"pose: \{xyz: \[[^\]]*\]", "pose: {xyz: [0.72, -0.27, 0.72]",
                      red.replace("red_mug", "blue_mug"), count=1)
    assert n == 1
    text = text.replace("init:", blue + "init:", 1).replace(
        "  - (on red_mug lab_table)", "  - (on red_mug lab_table)\n  - (on blue_mug lab_table)")
    (folder / "world.yaml").write_text(text)
    cats = folder / "cats"
    shutil.copytree(kitchen / "cats", cats)
    grasp = cats / "_container.grasp.cat"
    lift = "effect = (and (not (on ?cont ?sur)))"
    grasp.write_text(grasp.read_text().replace(
        lift, "effect = (and (not (on ?cont ?sur)) (taken_from ?sur))"))
    world, library, _ = load_inputs(folder / "world.yaml", cats)
    return world, library, parse_goal("(taken_from lab_table)", world, library)


@pytest.mark.slow
def test_a_run_whose_mug_is_out_of_reach_takes_the_other_one(tmp_path) -> None:
    # real planner, Drake and MuJoCo: the mug the planner picks stands 1.3 m from the arm's
    # base; its pre-grasp cannot be planned, the state fails at once, and the replan
    # (excluding that grasp) takes the other mug
    from costeer.geometry import Pose
    from costeer.pipeline import plan_task
    from costeer.run import RunSetup, run_task

    world, library, goal = _two_mugs(tmp_path)
    (step,) = plan_task(world, library, goal).result.steps
    chosen = step.args[1]
    other = ({"red_mug", "blue_mug"} - {chosen}).pop()
    far = world.with_instance_pose(chosen, Pose.from_xyz_rpy([1.05, 0.5, 0.72]))
    report = run_task(RunSetup(autonomy="auto"), far, library, goal,
                      log_path=str(tmp_path / "l"))
    r = report.result
    # the far mug's grasp, then each of its variants (the handle grasps), then the other mug
    assert r.success and r.recoveries >= 1, r.fault
    bad = f"_container.grasp(lab_table, {chosen}, edan_arm)"
    assert r.failures and all(f.action.startswith(bad) for f in r.failures)
    for failure in r.failures:
        assert failure.fault.kind == "motion_not_planned" and failure.excluded
        assert "out of reach" in failure.fault.message or "taken" in failure.fault.message
    assert f"(grasped {other} edan_arm)" in r.final_facts


def test_with_no_alternative_at_all_the_error_says_what_was_avoided() -> None:
    robot = press_robot()
    planner = RefusingPlanner(robot, set(GROUNDINGS))
    recovery = CallbackRecovery(lambda believed: believed.facts, lambda state, exclude: None)
    ex = Executor(_sct(GROUNDINGS[0]), robot, Arbiter(None, Automaton(), initial="auto"),
                  log=EventLog(), motion=planner, recovery=recovery)
    result = ex.run()
    assert result.fault is not None and result.fault.state_index == 1
    assert str(result.fault).endswith("stopped: no plan avoiding _box.press(box, bot)")


def _assert_tried_again_then_excluded(robot, planner, recovery, asked):  # type: ignore[no-untyped-def]
    """Run the press SCT with ``recovery``: the refused grounding is planned once more (the
    world changed), then excluded, and the other one reaches the goal."""
    ex = Executor(_sct(GROUNDINGS[0]), robot, Arbiter(None, Automaton(), initial="auto"),
                  log=EventLog(), motion=planner, recovery=recovery)
    result = ex.run()
    assert result.success and result.recoveries == 2, result.fault
    assert asked == [(), ("_box.press(box, bot)",)]
    assert [f.excluded for f in result.failures] == [False, True]


def test_a_world_that_differs_from_the_plan_is_replanned_as_it_is_before_excluding() -> None:
    # the estimate disagrees with the belief (a door that stayed shut): the same grounding
    # may be tried again from the world as it is; failing a second time excludes it
    from costeer.world.facts import Atom

    robot = press_robot()
    planner = RefusingPlanner(robot, {GROUNDINGS[0]})
    asked: list[tuple[str, ...]] = []
    replan = _replanner(planner, asked)

    surprise = Atom("enclosed", ("box",))
    recovery = CallbackRecovery(lambda believed: believed.facts | {surprise}, replan)
    _assert_tried_again_then_excluded(robot, planner, recovery, asked)


def test_a_motion_that_failed_before_perception_refitted_its_object_is_judged_again() -> None:
    # the recovery says the world changed since the plan (an object fitted anew): the same
    # grounding is planned again on the new belief; failing once more excludes it
    robot = press_robot()
    planner = RefusingPlanner(robot, {GROUNDINGS[0]})
    asked: list[tuple[str, ...]] = []
    fits = [True]  # one fit arrives during the first plan's run
    replan = _replanner(planner, asked)

    def changed() -> bool:
        return fits.pop() if fits else False

    recovery = CallbackRecovery(lambda believed: believed.facts, replan, changed)
    _assert_tried_again_then_excluded(robot, planner, recovery, asked)
