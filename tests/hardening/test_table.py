"""Issue 11's table, row by row: each bad input gets its documented answer (in-process).

Rows needing real processes (signals, a missing EGL) are in ``test_signals.py`` and
``test_backends.py``; the station's rows are in ``test_station.py``.
"""

from __future__ import annotations

import math
import shutil

import pytest

from costeer.errors import InputError

from .contract import CATS, KITCHEN, assert_contract, invoke

DEMO3 = str(KITCHEN / "demo3.yaml")


def _nested(depth: int, inner: str = "(enclosed lab_microwave)") -> str:
    return "(not " * depth + inner + ")" * depth


def _world(tmp_path, text: str | bytes):  # type: ignore[no-untyped-def]
    path = tmp_path / "world.yaml"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return str(path)


# -- world files (the planning branch's rows) --------------------------------------------------
@pytest.mark.parametrize("content", [bytes(range(256)) * 4, b"classes:\n  _a\x07: null\n",
                                     "instances:\n  x\x00y: {}\n"])
def test_binary_and_control_characters_in_a_world_file(tmp_path, content) -> None:
    assert_contract(invoke("plan", "--world", _world(tmp_path, content)), 2, "world.yaml")


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "1e999"])
def test_a_pose_with_nan_or_inf(tmp_path, value) -> None:
    text = (KITCHEN / "demo3.yaml").read_text().replace(
        "pose: {xyz: [0.72, -0.40, 0.72]", f"pose: {{xyz: [{value}, -0.40, 0.72]", 1)
    assert_contract(invoke("plan", "--world", _world(tmp_path, text)), 2, "world.yaml")


def test_an_unknown_robot_name_is_bad_input_in_plan_too(tmp_path) -> None:
    text = (KITCHEN / "demo3.yaml").read_text().replace("robot: panda_wheelchair",
                                                          "robot: panda_wheelchiar", 1)
    assert_contract(invoke("plan", "--world", _world(tmp_path, text)), 2, "panda_wheelchair")


# -- nesting and length limits ---------------------------------------------------------------
def test_a_goal_nested_3000_deep_is_bad_input_with_the_limit() -> None:
    answer = invoke("plan", "--world", DEMO3, "--goal", _nested(3000))
    assert_contract(answer, 2, "--goal:1:", "nested deeper than 100")
    assert len(answer.err) < 600  # the goal is quoted clipped, not whole


def test_a_goal_at_the_nesting_limit_is_planned() -> None:
    # 99 (not ...) around an atom: 100 levels, the limit. Fast Downward's translator (which
    # recurses) gets it too.
    goal = _nested(98, "(not (enclosed lab_microwave))")
    answer = invoke("plan", "--world", DEMO3, "--goal", goal)
    assert_contract(answer, 0)
    assert "_microwave.open" in answer.out


def test_a_goal_longer_than_the_limit_is_bad_input() -> None:
    goal = "(and " + "(enclosed lab_microwave) " * 1000 + ")"
    answer = invoke("plan", "--world", DEMO3, "--goal", goal)
    assert_contract(answer, 2, "the limit is 20000")


def _cats_with_precondition(tmp_path, precondition: str):  # type: ignore[no-untyped-def]
    folder = tmp_path / "cats"
    shutil.copytree(CATS, folder)
    path = folder / "_microwave.open.cat"
    text = path.read_text().replace("(and (free ?rob) (enclosed ?micro))", precondition, 1)
    path.write_text(text)
    return str(folder)


@pytest.mark.parametrize("depth", [500, 3000])
def test_a_cat_precondition_nested_500_deep_is_bad_input_with_file_line_col(tmp_path,
                                                                            depth) -> None:
    cats = _cats_with_precondition(tmp_path, _nested(depth, "(free ?rob)"))
    answer = invoke("plan", "--world", DEMO3, "--cats", cats)
    assert_contract(answer, 2, "_microwave.open.cat:8:", "nested deeper than 100")


def test_cat_values_nested_3000_deep_are_bad_input(tmp_path) -> None:
    folder = tmp_path / "cats"
    shutil.copytree(CATS, folder)
    path = folder / "_microwave.open.cat"
    path.write_text(path.read_text().replace(
        "force_button = {", "deep = " + "[" * 3000 + "]" * 3000 + "\nforce_button = {", 1))
    answer = invoke("plan", "--world", DEMO3, "--cats", str(folder))
    assert_contract(answer, 2, "_microwave.open.cat:", "nested deeper than 100")


# -- options -----------------------------------------------------------------------------------
@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "-1", "0", "1e999"])
def test_timeout_must_be_a_finite_positive_number(value) -> None:
    assert_contract(invoke("plan", "--world", DEMO3, "--timeout", value), 2, "--timeout")


@pytest.mark.parametrize("option", ["--sct", "--dot", "--mermaid"])
def test_outputs_into_a_missing_folder_fail_before_planning(tmp_path, option,
                                                            monkeypatch) -> None:
    import costeer.pipeline

    monkeypatch.setattr(costeer.pipeline, "plan_task", _must_not_plan)
    answer = invoke("plan", "--world", DEMO3, option, str(tmp_path / "missing" / "out"))
    assert_contract(answer, 2, option, "does not exist")


@pytest.mark.parametrize("option", ["--sct", "--dot", "--mermaid"])
def test_outputs_onto_a_full_disk_are_bad_input_naming_the_option(option) -> None:
    answer = invoke("plan", "--world", DEMO3, option, "/dev/full")
    assert_contract(answer, 2, option, "No space left on device")


@pytest.mark.parametrize("option", ["--sct", "--pddl"])
def test_outputs_where_nothing_can_be_created(option) -> None:
    # /proc refuses new files even to root (a read-only folder does not stop root).
    answer = invoke("plan", "--world", DEMO3, option, "/proc/costeer-out")
    assert_contract(answer, 2, option, "cannot write")


def _must_not_plan(*_a, **_k):  # type: ignore[no-untyped-def]
    raise AssertionError("planned although the options were bad")


def test_run_log_into_a_missing_folder_fails_before_planning(tmp_path, monkeypatch) -> None:
    import costeer.pipeline

    monkeypatch.setattr(costeer.pipeline, "plan_task", _must_not_plan)
    answer = invoke("run", "--world", DEMO3, "--log", str(tmp_path / "no" / "run.jsonl"))
    assert_contract(answer, 2, "--log", "does not exist")


@pytest.mark.parametrize("args", [("--rate", "0"), ("--rate", "nan"), ("--rate", "-1"),
                                  ("--rate", "inf"), ("--rate", "1e6"),
                                  ("--max-time", "-1"), ("--max-time", "nan"),
                                  ("--max-time", "0"), ("--seed", "-1"),
                                  ("--randomize", "-3"), ("--auto-states", "3-x"),
                                  ("--auto-states", "5-3")])
def test_run_options_out_of_range_fail_before_planning(monkeypatch, args) -> None:
    import costeer.pipeline

    monkeypatch.setattr(costeer.pipeline, "plan_task", _must_not_plan)
    answer = invoke("run", "--world", DEMO3, *args)
    assert_contract(answer, 2, args[0] if args[0] != "--auto-states" else "schedule")


def test_auto_states_beyond_the_sct_are_bad_input_before_the_simulation(monkeypatch) -> None:
    import costeer.sim

    def no_sim(*_a, **_k):  # type: ignore[no-untyped-def]
        raise AssertionError("the simulation was built although --auto-states was bad")

    monkeypatch.setattr(costeer.sim, "build_scene", no_sim)
    answer = invoke("run", "--world", DEMO3, "--autonomy", "mixed", "--auto-states", "2-999")
    assert_contract(answer, 2, "--auto-states 2-999", "7 states (0-6)")


@pytest.mark.parametrize("args", [("--settle", "nan"), ("--settle", "-1"), ("--seed", "-1"),
                                  ("--width", "0")])
def test_render_options_out_of_range(tmp_path, args) -> None:
    answer = invoke("render", "--world", DEMO3, "--out", str(tmp_path / "x.png"), *args)
    assert_contract(answer, 2, args[0])


@pytest.mark.parametrize("args", [("--duration", "nan"), ("--duration", "-1"),
                                  ("--port", "70000"), ("--perturb", "-1")])
def test_ui_options_out_of_range(args) -> None:
    assert_contract(invoke("ui", "--world", DEMO3, *args), 2, args[0])


def test_finite_float_rejects_what_is_not_a_duration() -> None:
    import click

    from costeer.cli.options import FiniteFloat

    t = FiniteFloat(0.0, 10.0, low_open=True)
    assert t.convert("2.5", None, None) == 2.5 and t.convert(10, None, None) == 10.0
    for bad in ("nan", "inf", "-inf", "0", "-1e-9", "10.0001", "x", None, 10**400):
        with pytest.raises(click.BadParameter):
            t.convert(bad, None, None)
    assert math.isfinite(FiniteFloat().convert("1e308", None, None))


def test_the_goal_parser_reports_limits_as_goal_errors() -> None:
    from costeer.pipeline import load_inputs, parse_goal

    world, library, _ = load_inputs(DEMO3, CATS)
    for text in (_nested(150), "(" * 5000, "(enclosed " + "x" * 30000 + ")"):
        with pytest.raises(InputError) as err:
            parse_goal(text, world, library)
        assert len(str(err.value)) < 700


# -- a bug inside the executor (real planner and simulator) -------------------------------------
@pytest.mark.slow
def test_an_exception_in_the_executor_exits_1_asking_for_a_report(tmp_path,
                                                                   monkeypatch) -> None:
    import json

    from costeer.execution import ticks

    original = ticks.Tick.once
    calls = [0]

    def once(self):  # type: ignore[no-untyped-def]
        calls[0] += 1
        if calls[0] == 40:
            raise ZeroDivisionError("injected bug")
        return original(self)

    monkeypatch.setattr(ticks.Tick, "once", once)
    log = tmp_path / "run.jsonl"
    answer = invoke("run", "--world", DEMO3, "--autonomy", "auto", "--log", str(log))
    assert_contract(answer, 1, "internal error in the executor: ZeroDivisionError: injected bug",
                    "please report", str(log))
    events = [json.loads(line) for line in log.read_text().splitlines()]
    names = [e["event"] for e in events]
    assert "internal_error" in names and names[names.index("internal_error") + 1] == "finished"
    assert "_run_sct" in events[names.index("internal_error")]["traceback"]


@pytest.mark.slow
def test_a_log_onto_a_full_disk_stops_the_run_as_a_fault() -> None:
    answer = invoke("run", "--world", DEMO3, "--autonomy", "auto", "--log", "/dev/full",
                    "--max-time", "5")
    assert_contract(answer, 5, "log_error", "/dev/full cannot be written",
                    "No space left on device")


# -- scene size --------------------------------------------------------------------------------
def _many_mugs(tmp_path, n: int) -> str:  # type: ignore[no-untyped-def]
    text = (KITCHEN / "demo3.yaml").read_text()
    mugs = "".join(f"  mug_{k:04d}:\n    class: _mug\n    pose: {{xyz: [{3 + (k % 70) * 0.15:.2f}, "
                   f"{-5 + (k // 70) * 0.15:.2f}, 0.0], rpy: [0, 0, 0]}}\n" for k in range(n))
    text = text.replace("\ninit:", "\n" + mugs + "\ninit:", 1)
    return _world(tmp_path, text)


@pytest.mark.slow
def test_a_world_of_5000_instances_is_refused_by_the_simulator_with_the_limit(
        tmp_path, monkeypatch) -> None:
    world = _many_mugs(tmp_path, 4996)
    answer = invoke("run", "--world", world, "--autonomy", "auto")
    assert_contract(answer, 2, "world.yaml", "5000 instances", "at most 1000")
    # Planning takes it (only the objects the goal involves are searched over).
    assert_contract(invoke("plan", "--world", world), 0)


@pytest.mark.slow
def test_mujocos_automatic_arena_failing_is_retried_with_an_explicit_one() -> None:
    import mujoco

    from costeer.sim.scene import _compile
    from costeer.world import load_world

    spec = mujoco.MjSpec()
    for i in range(5000):  # plain free bodies: MuJoCo's automatic arena fails to allocate
        body = spec.worldbody.add_body(pos=[(i % 70) * 0.1, (i // 70) * 0.1, 0.1])
        body.add_freejoint()
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.03, 0, 0])
    model = _compile(spec, load_world(DEMO3))
    assert model.nbody == 5001 and spec.memory > 0
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data)


@pytest.mark.parametrize("option", ["--sct", "--pddl", "--mermaid"])
def test_a_nul_byte_in_an_output_name_is_bad_input(option) -> None:
    # Only in-process callers can pass one (found by the fuzz suite): pathlib's checks say
    # "no such file", open() raises ValueError.
    assert_contract(invoke("plan", "--world", DEMO3, option, "a\x00b"), 2, option, "NUL")
