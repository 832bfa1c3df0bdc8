"""``costeer plan`` as a user runs it: output, JSON, files, exit codes, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from costeer.cli import main


def run(capsys, *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_plan_prints_the_table_ii_plan_and_the_sct(capsys, kitchen, cats_dir) -> None:
    code, out, err = run(capsys, "plan", "--world", str(kitchen / "demo1.yaml"),
                         "--cats", str(cats_dir))
    assert code == 0, err
    lines = out.splitlines()
    assert lines[1:4] == ["  _microwave.open(lab_microwave, edan_arm)",
                          "  _container.grasp(lab_table, red_mug, edan_arm)",
                          "  _microwave.place(lab_microwave, red_mug, edan_arm)"]
    assert "SCT: 16 states" in out and "cone(z" in out and "force z >= 4 N" in out


def test_plan_json_and_output_files(capsys, kitchen, cats_dir, tmp_path) -> None:
    sct, dot, mmd = tmp_path / "s.json", tmp_path / "s.dot", tmp_path / "s.mmd"
    code, out, _ = run(capsys, "plan", "--world", str(kitchen / "demo2.yaml"), "--cats",
                       str(cats_dir), "--json", "--sct", str(sct), "--dot", str(dot),
                       "--mermaid", str(mmd), "--pddl", str(tmp_path / "pddl"))
    assert code == 0
    data = json.loads(out)
    assert data["plan"][2] == {"action": "_table.place",
                               "args": ["lab_table", "red_mug", "edan_arm"]}
    assert len(data["sct"]["states"]) == 16
    assert set(data["timings"]) == {"domain_s", "search_s", "sct_s", "total_s"}
    assert json.loads(sct.read_text())["schema"] == "costeer.sct/1"
    assert dot.read_text().startswith("digraph") and mmd.read_text().startswith("stateDiagram")
    assert (tmp_path / "pddl" / "domain.pddl").exists()


def test_goal_option_and_no_plan_exit_code(capsys, kitchen, cats_dir) -> None:
    code, out, _ = run(capsys, "plan", "--world", str(kitchen / "demo3.yaml"), "--cats",
                       str(cats_dir), "--goal", "(grasped red_mug edan_arm)")
    assert code == 0 and "_container.grasp(lab_table, red_mug, edan_arm)" in out
    code, out, _ = run(capsys, "plan", "--world", str(kitchen / "demo3.yaml"), "--cats",
                       str(cats_dir), "--goal", "(grasped lab_table edan_arm)", "--json")
    assert code == 3
    data = json.loads(out)
    assert data["plan"] is None and "no action of the library can add" in data["reason"]


def _bad_cat_dir(tmp_path, cats_dir, old: str, new: str):
    folder = tmp_path / "cats"
    folder.mkdir()
    for f in cats_dir.glob("*.cat"):
        text = f.read_text()
        if f.name == "_microwave.open.cat":
            assert old in text
            text = text.replace(old, new)
        (folder / f.name).write_text(text)
    return folder


@pytest.mark.parametrize(
    ("mutate", "goal", "code", "words"),
    [
        (("use micro.sets.open[rob] as rmset", "use micro.sets.open[rob] as"), None, 2,
         ["_microwave.open.cat:10:", "syntax error"]),
        (("?micro - _microwave", "?micro - _microwav"), None, 2,
         ["_microwave.open.cat:6:", "unknown type '_microwav'"]),
        (None, "(on red_mug lab_tabel)", 2, ["--goal:1:13", "did you mean 'lab_table'"]),
        (("micro.frames.button_approach", "micro.frames.button_aproach"), None, 2,
         ["_microwave.open.cat:17:", "button_aproach", "block 'push_button'"]),
        (None, "(grasped lab_table edan_arm)", 3, ["no plan"]),
    ],
)
def test_bad_input_gives_one_line_and_the_documented_code(capsys, kitchen, cats_dir, tmp_path,
                                                          mutate, goal, code, words) -> None:
    folder = _bad_cat_dir(tmp_path, cats_dir, *mutate) if mutate else cats_dir
    args = ["plan", "--world", str(kitchen / "demo1.yaml"), "--cats", str(folder)]
    if goal:
        args += ["--goal", goal]
    got, out, err = run(capsys, *args)
    text = (err or out).strip()
    assert got == code, text
    assert len(text.splitlines()) == 1 and "Traceback" not in text
    for w in words:
        assert w in text, text


def test_planner_timeout_exit_code(capsys, kitchen, cats_dir) -> None:
    got, _, err = run(capsys, "plan", "--world", str(kitchen / "demo1.yaml"), "--cats",
                      str(cats_dir), "--timeout", "0.0001")
    assert got == 4 and "timed out" in err and len(err.strip().splitlines()) == 1


def test_the_installed_command_never_prints_a_traceback(kitchen, tmp_path) -> None:
    bad = tmp_path / "w.yaml"
    bad.write_text("classes: {_a: null}\ninstances:\n  x: {class: _b}\n")
    proc = subprocess.run([sys.executable, "-m", "costeer", "plan", "--world", str(bad),
                           "--cats", str(kitchen / "cats")], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith(f"costeer: error: {bad}:3:")
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    proc = subprocess.run([sys.executable, "-m", "costeer", "plan", "--world", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr


def test_the_readme_main_job_runs_with_no_arguments(capsys) -> None:
    code, out, err = run(capsys, "plan")
    assert code == 0, err
    assert out.startswith("plan for (on red_mug lab_microwave) (3 CATs;")
