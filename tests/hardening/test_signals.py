"""Signals sent to real ``costeer`` processes: run, plan (with its search child) and ui."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from .contract import KITCHEN, costeer_cmd, costeer_env

DEMO3 = str(KITCHEN / "demo3.yaml")
SLOW_SEARCH = str(Path(__file__).with_name("slow_search.py"))
pytestmark = pytest.mark.slow  # real processes: each starts Python, most import MuJoCo
WAIT_S = 180.0
"""Generous: imports and the first plan take long on a loaded 2-core machine. Every wait is
for an event (a log line, a process gone), so this bounds a hang and is not a speed."""


def _wait_for(what, predicate, timeout_s: float = WAIT_S, proc=None):  # type: ignore[no-untyped-def]
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        if proc is not None and proc.poll() is not None:
            _out, err = proc.communicate()
            raise AssertionError(f"process ended ({proc.returncode}) before {what}: {err[-2000:]}")
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def _events(path: Path) -> list[dict]:
    if not path.exists():
        return []
    lines = path.read_text().splitlines()
    return [json.loads(line) for line in lines if line.endswith("}")]


def _children(pid: int) -> list[tuple[int, str]]:
    """(pid, command name) of the live processes whose parent is ``pid``."""
    out = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        name = stat[stat.index("(") + 1: stat.rindex(")")]
        fields = stat[stat.rindex(")") + 2:].split()
        if int(fields[1]) == pid and fields[0] != "Z":
            out.append((int(entry.name), name))
    return out


def _alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rindex(")") + 2] != "Z"


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_during_run_holds_logs_stopped_and_finished(tmp_path, signum) -> None:
    log = tmp_path / "run.jsonl"
    proc = subprocess.Popen(costeer_cmd("run", "--world", DEMO3, "--autonomy", "auto",
                                        "--log", str(log)),
                            env=costeer_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        _wait_for("the second state", lambda: any(
            e["event"] == "state_entered" and e["state"] >= 1 for e in _events(log)), proc=proc)
        proc.send_signal(signum)
        _out, err = proc.communicate(timeout=WAIT_S)
    finally:
        proc.kill()
    assert proc.returncode == 128 + signum, err
    name = signal.Signals(signum).name
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert lines == [f"costeer: stopped by {name}: the robot was held; log: {log}"], err
    events = _events(log)
    assert [e["event"] for e in events][-2:] == ["stopped", "finished"]
    assert name in events[-2]["message"] and events[-1]["success"] is False


def _start_slow_plan(tmp_path):  # type: ignore[no-untyped-def]
    env = costeer_env(TMPDIR=str(tmp_path))
    proc = subprocess.Popen([sys.executable, SLOW_SEARCH, "plan", "--world", DEMO3,
                             "--timeout", "600"], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    search = _wait_for("the search process", lambda: [
        pid for pid, name in _children(proc.pid) if name == "downward"], proc=proc)[0]
    folders = list(tmp_path.glob(f"costeer-fd-{proc.pid}-*"))
    assert len(folders) == 1
    return proc, search, folders[0], env


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_during_plan_kills_the_search_and_removes_its_folder(tmp_path,
                                                                     signum) -> None:
    proc, search, folder, _env = _start_slow_plan(tmp_path)
    try:
        time.sleep(0.5)
        assert _alive(search)
        proc.send_signal(signum)
        _out, err = proc.communicate(timeout=WAIT_S)
    finally:
        proc.kill()
    assert proc.returncode == 128 + signum, err
    assert f"stopped by {signal.Signals(signum).name}" in err and "Traceback" not in err
    _wait_for("the search to end", lambda: not _alive(search))
    assert not folder.exists()


def test_sigkill_of_plan_takes_the_search_along_and_the_next_start_cleans_up(tmp_path) -> None:
    proc, search, folder, env = _start_slow_plan(tmp_path)
    try:
        proc.kill()  # SIGKILL: no handler runs
        proc.communicate(timeout=WAIT_S)
        # The search is in its own session (no terminal signal reaches it): only the
        # parent-death signal ends it.
        _wait_for("the search to die with its parent", lambda: not _alive(search))
    finally:
        if _alive(search):
            os.kill(search, signal.SIGKILL)
    assert folder.exists()  # nobody could remove it ...
    done = subprocess.run(costeer_cmd("plan", "--world", DEMO3), env=env,
                          capture_output=True, text=True, timeout=WAIT_S)
    assert done.returncode == 0, done.stderr
    assert not folder.exists()  # ... until the next search started
    assert not list(tmp_path.glob("costeer-fd-*"))


def test_sigterm_stops_the_operator_station_as_ctrl_c(tmp_path) -> None:
    proc = subprocess.Popen(costeer_cmd("ui", "--world", DEMO3, "--port", "0"),
                            env=costeer_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        def address() -> str | None:
            line = proc.stdout.readline()  # type: ignore[union-attr]
            return line if "operator station at http://127.0.0.1:" in line else None

        _wait_for("the station's address", address, proc=proc)
        proc.send_signal(signal.SIGTERM)
        _out, err = proc.communicate(timeout=WAIT_S)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    assert "stopping the operator station" in err and "Traceback" not in err
