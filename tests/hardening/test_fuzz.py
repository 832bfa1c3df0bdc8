"""Fuzzing the public entry points with random and adversarial values (hypothesis).

World loader, CAT loader, goal parser, planner and every option of every command. The
contract: a valid result, or a :class:`~costeer.errors.CosteerError` (the CLI: exit
0/2/3/4/5 and one line, never a traceback). Examples per test are bounded (see
``conftest.py``: ``COSTEER_FUZZ_EXAMPLES``); hypothesis's database (``.hypothesis/``, not
committed) replays what an earlier run found first.
"""

from __future__ import annotations

import contextlib
import math
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st

import costeer.ui.app  # noqa: F401 -- imported before any tripwire is set (it binds build_scene)
from costeer.cat import CatLibrary, for_world, validate
from costeer.cat.load import parse_cat
from costeer.errors import CosteerError, InputError
from costeer.pipeline import load_inputs, parse_goal, plan_task
from costeer.sct import known_operations
from costeer.world import parse_world

from .contract import CATS, KITCHEN, assert_contract, invoke
from .strategies import FUZZ, NAMES, mutated, pddl_texts

DEMO3 = str(KITCHEN / "demo3.yaml")
WORLD, LIBRARY, _ = load_inputs(DEMO3, CATS)
CAT_TEXTS = {p.name[:-4]: p.read_text() for p in sorted(CATS.glob("*.cat"))}
WORLD_TEXT = (KITCHEN / "demo3.yaml").read_text()
OUT = Path(tempfile.mkdtemp(prefix="costeer-fuzz-"))
"""Where the fuzzed output options may write (removed at the end of the module)."""

BENCHMARKS = {"plan", "sim", "ik", "execute"}


@pytest.fixture(scope="module", autouse=True)
def _cleanup():  # type: ignore[no-untyped-def]
    yield
    shutil.rmtree(OUT, ignore_errors=True)


# -- parsers and loaders --------------------------------------------------------------------
@FUZZ
@given(text=pddl_texts)
@example(text="(not " * 3000 + "(enclosed lab_microwave)" + ")" * 3000)
@example(text="(" * 100_000)
def test_goal_parser(text) -> None:
    try:
        goal = parse_goal(text, WORLD, LIBRARY)
    except InputError as exc:
        assert len(str(exc)) < 1000 and exc.location is not None
        return
    assert str(goal)


DEEP_PRECONDITION = CAT_TEXTS["_microwave.open"].replace(
    "(and (free ?rob) (enclosed ?micro))", "(not " * 500 + "(free ?rob)" + ")" * 500)
cat_cases = st.sampled_from(sorted(CAT_TEXTS)).flatmap(
    lambda name: mutated(CAT_TEXTS[name]).map(lambda text: (name, text)))


@FUZZ
@given(case=cat_cases)
@example(case=("_microwave.open", DEEP_PRECONDITION))
def test_cat_loader(case) -> None:
    name, text = case
    try:
        action = parse_cat(text, name, f"{name}.cat")
        library = CatLibrary.of([*(a for n, a in LIBRARY.actions.items() if n != name),
                                 action])
        library, _ = for_world(library, WORLD)
        validate(library, WORLD, known_operations())
    except InputError as exc:
        assert len(str(exc)) < 2000, str(exc)
        return


NAN_POSE = WORLD_TEXT.replace("xyz: [0.72, -0.40, 0.72]", "xyz: [.nan, -0.40, 0.72]", 1)


@FUZZ
@given(text=mutated(WORLD_TEXT))
@example(text=NAN_POSE)
@example(text="classes:\n  _a\x07: null\n")
def test_world_loader(text) -> None:
    try:
        parse_world(text, "world.yaml")
    except InputError as exc:
        assert str(exc).startswith("world.yaml"), str(exc)


atoms = st.builds(lambda p, args: f"({p} {' '.join(args)})",
                  st.sampled_from(["on", "open", "enclosed", "free", "grasped", "in"]),
                  st.lists(st.sampled_from(sorted(WORLD.instances)), min_size=1, max_size=3))
formulas = st.recursive(atoms, lambda inner: st.one_of(
    inner.map(lambda f: f"(not {f})"),
    st.lists(inner, min_size=1, max_size=3).map(lambda fs: f"(and {' '.join(fs)})"),
    st.lists(inner, min_size=1, max_size=3).map(lambda fs: f"(or {' '.join(fs)})"),
    st.tuples(inner, inner).map(lambda ab: f"(imply {ab[0]} {ab[1]})")), max_leaves=6)


@FUZZ
@given(goal=formulas)
def test_planner_on_random_goals_over_the_world(goal) -> None:
    try:
        task = plan_task(WORLD, LIBRARY, goal, timeout_s=20.0)
    except CosteerError as exc:
        assert exc.exit_code in (2, 3, 4), exc
        return
    if task.found:
        assert task.sct is not None and len(task.sct.states) >= 0
    else:
        assert task.result.reason


# -- every option of every command -----------------------------------------------------------
numbers = st.one_of(st.sampled_from(["nan", "inf", "-inf", "-1", "0", "1e999", "0.001", "1",
                                     "1e6", "abc", "", "0x10", "1_000", " 2 "]),
                    st.floats(allow_nan=True, allow_infinity=True).map(repr),
                    st.integers(-10**30, 10**30).map(str), st.text(max_size=8))
seeds = st.one_of(st.integers(-5, 2**70).map(str), st.sampled_from(["x", "", "1.5", "-0"]))


def _paths(kind: str) -> st.SearchStrategy[str]:
    good = st.text(alphabet="abc_-.", min_size=1, max_size=10).map(lambda n: str(OUT / n))
    return st.one_of(good, st.sampled_from([
        str(OUT / "missing" / f"x.{kind}"), "/dev/full", "/proc/costeer-x", str(OUT), "",
        "/", "a\x00b", "x" * 5000, str(OUT / ("y" * 300))]))


goal_values = st.one_of(pddl_texts, formulas)
PLAN_OPTIONS = {
    "--goal": goal_values, "--json": None, "--sct": _paths("json"), "--dot": _paths("dot"),
    "--mermaid": _paths("mmd"), "--pddl": _paths("pddl"), "--timeout": numbers,
    "--world": st.sampled_from([DEMO3, str(KITCHEN / "demo1.yaml"), "/nonexistent.yaml", "/",
                                str(CATS), "/dev/null"]),
    "--cats": st.sampled_from([str(CATS), "/nonexistent", str(KITCHEN), "/dev/null",
                               "/proc/self/fdinfo", "a\x00b"]),
}


def _argv(options: dict, chosen: dict) -> list[str]:
    argv = []
    for name, value in chosen.items():
        argv += [name] if options[name] is None else [name, value]
    return argv


@st.composite
def option_sets(draw: st.DrawFn, options: dict) -> dict:
    names = draw(st.lists(st.sampled_from(sorted(options)), unique=True, max_size=4))
    return {n: (None if options[n] is None else draw(options[n])) for n in names}


@FUZZ
@given(chosen=option_sets(PLAN_OPTIONS))
@example(chosen={"--timeout": "nan"})
@example(chosen={"--sct": "/dev/full"})
@example(chosen={"--mermaid": str(OUT / "missing" / "x.mmd")})
@example(chosen={"--goal": "(not " * 3000 + "(enclosed lab_microwave)" + ")" * 3000})
def test_plan_options(chosen) -> None:
    answer = invoke("plan", *_argv(PLAN_OPTIONS, chosen))
    assert_contract(answer)
    if answer.code == 0:
        timeout = float(chosen.get("--timeout", 30))
        assert math.isfinite(timeout) and timeout > 0


class _Reached(BaseException):
    """Raised where the fuzzed command would start its real work (a simulation, a server)."""


RUN_OPTIONS = {
    "--goal": goal_values, "--autonomy": st.sampled_from(["shared", "auto", "mixed", "x", ""]),
    "--seed": seeds, "--randomize": seeds, "--device": st.sampled_from(["sim", "joystick"]),
    "--auto-states": st.one_of(st.sampled_from(["3-5,8", "999", "0-6", "2-999", "-1", "5-3",
                                                "", ",", "1-2-3", "9" * 5000]),
                               st.text(max_size=10)),
    "--log": _paths("jsonl"), "--rate": numbers, "--no-recover": None, "--cartesian": None,
    "--max-time": numbers, "--json": None,
}


@FUZZ
@given(chosen=option_sets(RUN_OPTIONS))
@example(chosen={"--rate": "0"})
@example(chosen={"--max-time": "-1"})
@example(chosen={"--autonomy": "mixed", "--auto-states": "999"})
@example(chosen={"--log": str(OUT / "missing" / "run.jsonl")})
def test_run_options_reach_the_simulator_only_when_valid(chosen) -> None:
    try:
        with tripwires():
            answer = invoke("run", "--world", DEMO3, *_argv(RUN_OPTIONS, chosen))
    except _Reached:
        rate = float(chosen.get("--rate", 100))
        max_time = float(chosen.get("--max-time", 600))
        assert math.isfinite(rate) and 1 <= rate <= 1000, chosen
        assert math.isfinite(max_time) and max_time > 0, chosen
        assert int(chosen.get("--seed", 0)) >= 0 and int(chosen.get("--randomize", 0)) >= 0
        if "--log" in chosen:
            assert Path(chosen["--log"]).parent.is_dir()
        return
    assert_contract(answer)
    assume(answer.code != 0)


RENDER_OPTIONS = {
    "--camera": st.one_of(st.sampled_from(["overview", "front", "side"]), st.text(max_size=8)),
    "--width": numbers, "--height": numbers, "--seed": seeds, "--settle": numbers,
    "--out": _paths("png"),
}
UI_OPTIONS = {
    "--host": st.sampled_from(["127.0.0.1", "0.0.0.0", "::1", "example.org", "", "300.1.1.1"]),
    "--port": numbers, "--token": st.one_of(st.none(), st.text(max_size=5)).map(str),
    "--perturb": seeds, "--device": st.sampled_from(["spacemouse", "joystick", "x"]),
    "--duration": numbers,
}


@FUZZ
@given(chosen=option_sets(RENDER_OPTIONS))
def test_render_options(chosen) -> None:
    chosen.setdefault("--out", str(OUT / "x.png"))
    try:
        with tripwires():
            answer = invoke("render", "--world", DEMO3, *_argv(RENDER_OPTIONS, chosen))
    except _Reached:
        assert 0.0 <= float(chosen.get("--settle", 0.5)) <= 60.0
        return
    assert_contract(answer)


@FUZZ
@given(chosen=option_sets(UI_OPTIONS))
def test_ui_options(chosen) -> None:
    try:
        with tripwires():
            answer = invoke("ui", "--world", DEMO3, *_argv(UI_OPTIONS, chosen))
    except _Reached:
        assert 0 <= int(chosen.get("--port", 8080)) <= 65535
        assert math.isfinite(float(chosen.get("--duration", 0)))
        return
    assert_contract(answer)


@FUZZ
@given(argv=st.lists(st.one_of(st.sampled_from(["plan", "run", "render", "ui", "bench", "-h",
                                                 "--version", "--nope", "plan-x", "sim"]),
                               st.text(max_size=6)), min_size=1, max_size=3))
def test_commands_and_unknown_options(argv) -> None:
    # Not the benchmarks themselves (minutes each): their names, and their options
    assume(not (argv[0] == "bench" and len(argv) > 1 and argv[1] in BENCHMARKS))
    try:
        with tripwires():
            answer = invoke(*argv)
    except _Reached:
        return
    assert_contract(answer)


@contextlib.contextmanager
def tripwires():  # type: ignore[no-untyped-def]
    """The simulator, the renderer and the station's server are replaced by a tripwire:
    these tests are about the options; the real work is tested elsewhere."""
    import costeer.sim
    import costeer.ui

    def reached(*_a, **_k):  # type: ignore[no-untyped-def]
        raise _Reached

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(costeer.sim, "build_scene", reached)
        mp.setattr(costeer.sim, "open_world", reached)
        mp.setattr(costeer.ui, "Session", reached)
        yield


def test_names_used_by_the_strategies_exist() -> None:
    assert {"red_mug", "lab_microwave", "edan_arm"} <= set(WORLD.instances)
    assert "enclosed" in LIBRARY.predicates() and "open" in NAMES
