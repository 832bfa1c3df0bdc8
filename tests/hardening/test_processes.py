"""Exit codes of real ``costeer`` processes: what a shell script sees (one line, no traceback)."""

from __future__ import annotations

import ctypes.util
import subprocess
import sys
from pathlib import Path

import pytest

from .contract import KITCHEN, costeer_cmd, costeer_env

DEMO3 = str(KITCHEN / "demo3.yaml")
SLOW_SEARCH = str(Path(__file__).with_name("slow_search.py"))
pytestmark = pytest.mark.slow  # real processes: each starts Python, most import MuJoCo


def _run(cmd: list[str], **env: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, env=costeer_env(**env), capture_output=True, text=True,
                          timeout=300)


def _one_line(done: subprocess.CompletedProcess[str], code: int, *words: str) -> None:
    assert done.returncode == code, (done.returncode, done.stderr[-2000:])
    assert "Traceback" not in done.stderr + done.stdout, done.stderr[-2000:]
    lines = [ln for ln in done.stderr.splitlines()
             if ln.strip() and not ln.startswith("costeer: warning:")]
    assert len(lines) == 1 and lines[0].startswith("costeer: "), lines
    for word in words:
        assert word in lines[0], (word, lines[0])


def test_bad_input_no_plan_and_no_command() -> None:
    _one_line(_run(costeer_cmd("plan", "--world", DEMO3, "--goal", "(not")), 2, "--goal:1:")
    done = _run(costeer_cmd("plan", "--world", DEMO3, "--goal", "(grasped lab_table edan_arm)"))
    assert done.returncode == 3 and "no plan" in done.stdout, done.stderr
    _one_line(_run(costeer_cmd()), 2, "no command given")


def test_a_search_over_its_time_limit_exits_4() -> None:
    done = _run([sys.executable, SLOW_SEARCH, "plan", "--world", DEMO3, "--timeout", "0.5"])
    _one_line(done, 4, "timed out after 0.5 s")


def test_a_run_stopped_by_its_time_limit_exits_5() -> None:
    done = _run(costeer_cmd("run", "--world", DEMO3, "--autonomy", "auto", "--max-time", "0.3",
                            "--no-recover"))
    _one_line(done, 5, "max_time", "run exceeded 0.3 s")


def test_render_without_egl_exits_4_with_one_line(tmp_path) -> None:
    fake = tmp_path / "no-egl"
    fake.mkdir()
    for name in ("libEGL.so.1", "libEGL.so"):  # found first, and not a library
        (fake / name).write_bytes(b"")
    done = _run(costeer_cmd("render", "--world", DEMO3, "--out", str(tmp_path / "x.png")),
                MUJOCO_GL="egl", PYOPENGL_PLATFORM="egl", LD_LIBRARY_PATH=str(fake))
    _one_line(done, 4, "MUJOCO_GL=egl", "libegl1")
    assert not (tmp_path / "x.png").exists()


@pytest.mark.skipif(ctypes.util.find_library("OSMesa") is not None,
                    reason="OSMesa is installed here: this checks a machine without it")
def test_render_with_a_missing_osmesa_exits_4_with_one_line(tmp_path) -> None:
    done = _run(costeer_cmd("render", "--world", DEMO3, "--out", str(tmp_path / "x.png")),
                MUJOCO_GL="osmesa", PYOPENGL_PLATFORM="osmesa")
    _one_line(done, 4, "MUJOCO_GL=osmesa", "libosmesa6")
