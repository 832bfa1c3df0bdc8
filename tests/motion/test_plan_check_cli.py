"""``costeer plan --check`` through the CLI: a feasible demo and a world out of reach."""

from __future__ import annotations

import json

import pytest

from costeer.cli import main


@pytest.mark.parametrize("demo", ["demo1.yaml", "demo2.yaml", "demo3.yaml"])
def test_check_accepts_the_demos(capsys, kitchen, cats_dir, demo) -> None:
    code = main(["plan", "--world", str(kitchen / demo), "--cats", str(cats_dir),
                 "--check", "--json"])
    out = capsys.readouterr().out
    assert code == 0
    data = json.loads(out)
    assert data["check"]["ok"] is True
    states = data["check"]["attempts"][-1]["check"]["states"]
    assert len(states) == len(data["sct"]["states"]) and all(s["ok"] for s in states)


def test_check_reports_a_target_out_of_reach(capsys, kitchen, cats_dir, tmp_path) -> None:
    text = (kitchen / "demo3.yaml").read_text()
    import re

    far, n = re.subn(r"(lab_microwave:\n    class: _microwave\n    pose: \{xyz: )\[[^\]]*\]",
                     r"\1[2.5, 0.05, 0.72]", text)
    assert n == 1
    world = tmp_path / "far.yaml"
    world.write_text(far)
    code = main(["plan", "--world", str(world), "--cats", str(cats_dir), "--check"])
    out = capsys.readouterr().out
    assert code == 3
    assert "check attempt 1" in out and "target out of reach" in out
    assert "no feasible plan" in out
