"""The planning benchmark runs and writes the JSON the issue asks for (not a timing test)."""

from __future__ import annotations

import json

from costeer.cli import main


def test_bench_plan_writes_its_json(tmp_path, capsys) -> None:
    out = tmp_path / "plan.json"
    assert main(["bench", "plan", "--runs", "2", "--sizes", "1,12", "--no-plan-mugs", "3",
                 "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    rows = data["results"]
    assert [r["objects"] for r in rows] == [1, 12]
    for r in rows:
        assert r["runs"] == 2
        for key in ("plan_s", "sct_s", "total_s", "baseline_total_s"):
            assert {"mean", "sd", "median"} <= set(r[key]) and r[key]["median"] > 0
        assert r["speedup"] == r["baseline_total_s"]["median"] / r["total_s"]["median"]
        assert r["plan"][0] == "_microwave.open(lab_microwave, edan_arm)"
    assert "speedup" in capsys.readouterr().out


def test_unknown_benchmark_lists_the_known_ones(capsys) -> None:
    assert main(["bench", "plann"]) == 2
    err = capsys.readouterr().err
    assert "did you mean 'plan'" in err and len(err.strip().splitlines()) == 1
