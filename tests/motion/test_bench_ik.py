"""``costeer bench ik`` runs as documented and reports every method's figures."""

from __future__ import annotations

import json

from costeer.cli import main


def test_bench_ik_reports_each_method_against_the_goals(tmp_path, capsys) -> None:
    out = tmp_path / "ik.json"
    assert main(["bench", "ik", "--targets", "3", "--robot", "panda", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    assert data["goals"]["ik"] == {"median_ms": 2.0, "success_rate": 0.995}
    panda = data["robots"]["panda"]
    assert set(panda) == {"ik", "trajectory5", "baseline_drake_ik", "mink"}
    for figures in panda.values():
        assert 0.0 <= figures["success_rate"] <= 1.0
        assert figures["median_ms"] > 0.0 and figures["cpu_median_ms"] > 0.0
    assert "cpu median ms" in capsys.readouterr().out
