"""The documented commands: ``costeer render`` and ``costeer bench sim``."""

from __future__ import annotations

import json

from costeer.cli import main

from .motions import LIBRARY


def test_render_command_writes_a_png(tmp_path):
    out = tmp_path / "scene.png"
    code = main(["render", "--world", str(LIBRARY / "demo1.yaml"), "--out", str(out),
                 "--width", "160", "--height", "120", "--settle", "0.1"])
    assert code == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_render_command_reports_bad_input(tmp_path, capsys):
    code = main(["render", "--world", str(tmp_path / "missing.yaml"), "--out",
                 str(tmp_path / "x.png")])
    assert code == 2
    assert "missing.yaml" in capsys.readouterr().err
    code = main(["render", "--world", str(LIBRARY / "demo1.yaml"), "--out",
                 str(tmp_path / "x.png"), "--camera", "ceiling", "--width", "32",
                 "--height", "32"])
    assert code == 2
    assert "valid cameras: front, overview, side" in capsys.readouterr().err


def test_bench_sim_writes_the_real_time_factor(tmp_path):
    out = tmp_path / "sim.json"
    code = main(["bench", "sim", "--seconds", "0.2", "--repeats", "1", "--json", str(out)])
    assert code == 0
    data = json.loads(out.read_text())
    assert data["real_time_factor"] > 0 and data["raw_physics_rtf"] > 0
    assert data["ik_failed_ticks"] == 0
