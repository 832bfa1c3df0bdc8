"""The README's first command is the main job: it must run as written (after the install)."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest

from costeer.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _first_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```sh\n(.*?)\n```", text, flags=re.S)[:2]


def test_readme_starts_with_install_and_run_then_install_and_test() -> None:
    main_job, tests = _first_commands()
    assert "pip install" in main_job and ".venv/bin/costeer " in main_job
    assert "pip install" in tests and "pytest" in tests
    ci = (ROOT / ".ci" / "run").read_text()
    assert tests.strip() in ci


@pytest.mark.slow
def test_the_main_job_reaches_the_goal(capsys) -> None:
    main_job = _first_commands()[0]
    args = shlex.split(main_job.split(".venv/bin/costeer ", 1)[1])
    assert main([*args, "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["success"] and result["goal_satisfied"] and result["physics_agrees"]
    assert result["plan"][0] == "_microwave.open(lab_microwave, edan_arm)"
