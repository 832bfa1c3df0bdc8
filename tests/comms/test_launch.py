"""costeer launch: the deployment file, supervisord per (side, host) with its agent, and the
station's process table and commands through the link (real supervisord, link and shapers)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from costeer.cli import main
from costeer.errors import InputError
from costeer.remote import Bus
from costeer.remote.deployment import load_deployment, parse_deployment
from costeer.remote.procview import ProcessView
from costeer.remote.supervisord import plan_host, write_config
from costeer.resources import library_dir

from .conftest import _PORTS, free_udp_port

SLEEPER = "python3 -c 'import time; time.sleep(600)'"


@pytest.mark.parametrize(("text", "where", "what"), [
    ("sides: {robot: {processes: {a: {command: x, restrat: always}}}}", "1:45", "restrat"),
    ("sides: {robot: {processes: {a: {command: x, restart: sometimes}}}}", "1:54", "always"),
    ("sides: {robot: {processes: {a: {command: 'x {lcmurl}'}}}}", "1:42",
     "unknown placeholder {lcmurl}"),
    ("sides: {robot: {processes: {agent: {command: x}}}}", "1:29", "launcher"),
    ("sides: {robots: {}}", "1:9", "robot"),
    ("sides: {robot: {processes: {a: {host: h}}}}", "1:32", "'command' is required"),
])
def test_a_bad_deployment_names_the_place_and_the_choices(text, where, what) -> None:
    with pytest.raises(InputError) as info:
        parse_deployment(text, "d.yaml")
    assert f"d.yaml:{where}" in str(info.value) and what in str(info.value), str(info.value)


def test_launch_exits_2_with_one_line_on_a_bad_file(tmp_path, capsys) -> None:
    bad = tmp_path / "d.yaml"
    bad.write_text("sides: {robot: {processes: {a: {command: x, restart: maybe}}}}\n")
    assert main(["launch", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "d.yaml:1:" in err[0]


def test_the_shipped_one_machine_deployment_gives_every_host_its_processes_and_agent(
        tmp_path) -> None:
    dep = load_deployment(library_dir() / "remote" / "one-machine.yaml")
    assert set(dep.sides) == {"robot", "station"}
    for side in dep.sides.values():
        for host in side.hosts():
            run = plan_host(dep, side.name, host)
            run = type(run)(run.side, run.host, run.lcm_url, tmp_path / f"{side.name}-{host}",
                            tmp_path / f"{side.name}.sock", tmp_path / "logs")
            text = write_config(dep, run).read_text()
            names = [p.name for p in side.processes if p.host == host] + ["agent"]
            assert all(f"[program:{n}]" in text for n in names)
            assert side.lcm_url in text  # the agent's and the processes' {lcm}


@pytest.mark.slow
def test_the_station_sees_and_restarts_robot_side_processes_through_the_link(tmp_path) -> None:
    port = next(_PORTS)
    robot = f"udpm://239.255.76.67:{port}?ttl=0"
    station = f"udpm://239.255.76.68:{port + 1}?ttl=0"
    a, b, sr, ss = (free_udp_port() for _ in range(4))
    dep = tmp_path / "d.yaml"
    dep.write_text(f"""
name: launch-test
run_dir: {tmp_path / 'run'}
sides:
  robot:
    lcm: "{robot}"
    processes:
      link: {{command: "costeer link --a 127.0.0.1:{a} --b 127.0.0.1:{b} --band 1mbps-50ms
              --quiet", host: r, group: comms}}
      shaper: {{command: "costeer shaper --side robot --lcm {{lcm}} --listen 127.0.0.1:{sr}
                --peer 127.0.0.1:{a} --quiet", host: r, group: comms}}
      sleeper: {{command: "{SLEEPER}", host: r, restart: always}}
  station:
    lcm: "{station}"
    processes:
      shaper: {{command: "costeer shaper --side station --lcm {{lcm}} --listen 127.0.0.1:{ss}
                --peer 127.0.0.1:{b} --quiet", host: s, group: comms}}
""")
    launch = subprocess.Popen([sys.executable, "-m", "costeer", "launch", str(dep), "--quiet"],
                              stderr=subprocess.DEVNULL)
    view = ProcessView(Bus(station))
    try:
        def wait(predicate, timeout_s: float = 60.0) -> bool:
            t0 = time.monotonic()
            while time.monotonic() - t0 < timeout_s:
                view.bus.poll(0.05)
                view.pump()
                if predicate():
                    return True
            return False

        def state(side: str, name: str) -> tuple[str, int]:
            for (s, _h), host in view.hosts.items():
                for p in host.last.processes if s == side else ():
                    if p.name == name:
                        return p.state, p.pid
            return "", 0

        assert wait(lambda: state("robot", "sleeper")[0] == "RUNNING" and
                    state("station", "shaper")[0] == "RUNNING"), view.rows()
        rows = {(r[0], r[1], r[2]) for r in view.rows()}
        assert {("robot", "r", "agent:agent"), ("robot", "r", "comms:link"),
                ("robot", "r", "comms:shaper"), ("station", "s", "agent:agent")} <= rows
        pid = state("robot", "sleeper")[1]
        cid = view.command(*view.find("robot/r/sleeper"), "restart")  # across the link
        assert wait(lambda: view.outcome(cid) is not None)
        assert view.outcome(cid) == ""
        assert wait(lambda: state("robot", "sleeper")[0] == "RUNNING" and
                    state("robot", "sleeper")[1] not in (0, pid))
        cid = view.command("robot", "r", "sleeper:sleeper", "stop")
        assert wait(lambda: state("robot", "sleeper")[0] == "STOPPED")
        cid = view.command("robot", "r", "agent", "stop")
        assert wait(lambda: view.outcome(cid) is not None)
        assert "does not stop itself" in view.outcome(cid)
        pids = [p.pid for h in view.hosts.values() for p in h.last.processes if p.pid]
    finally:
        launch.send_signal(signal.SIGTERM)
        launch.wait(timeout=40)
    for p in pids:  # every supervised process is gone with its supervisord
        with pytest.raises(ProcessLookupError):
            os.kill(p, 0)
