"""``costeer ui`` on the command line: remote needs a token, loopback serves and exits."""

from __future__ import annotations

import pytest

from costeer.cli import main
from costeer.cli.ui import is_loopback


def test_remote_host_without_token_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ui", "--host", "0.0.0.0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--token" in err[0]


def test_bad_world_exits_2(capsys: pytest.CaptureFixture[str], tmp_path) -> None:  # type: ignore[no-untyped-def]
    assert main(["ui", "--world", str(tmp_path / "missing.yaml")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_loopback_addresses() -> None:
    assert is_loopback("127.0.0.1") and is_loopback("localhost") and is_loopback("::1")
    assert not is_loopback("0.0.0.0") and not is_loopback("192.168.1.5")


def test_serves_on_loopback_and_exits(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ui", "--port", "0", "--duration", "0.5", "--token", "auto"]) == 0
    out = capsys.readouterr().out
    assert "http://127.0.0.1:" in out and "?token=" in out


def test_station_ui_remote_host_without_token_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["station", "--ui", "--host", "0.0.0.0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--token" in err[0]


def test_station_ui_serves_over_lcm_and_exits(capsys: pytest.CaptureFixture[str]) -> None:
    import os

    url = f"udpm://239.255.76.68:{28000 + os.getpid() % 500}?ttl=0"
    assert main(["station", "--ui", "--lcm", url, "--port", "0", "--duration", "0.5"]) == 0
    out = capsys.readouterr().out
    assert "operator station (over LCM" in out and "http://127.0.0.1:" in out


@pytest.mark.slow
def test_serves_the_humanoid_station_and_refuses_bad_terrain(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ui", "--humanoid", "--terrain", "stairs", "--port", "0"]) == 2
    assert "stairs" in capsys.readouterr().err
    assert main(["ui", "--humanoid", "--terrain", "step", "--port", "0",
                 "--duration", "0.5"]) == 0
    assert "humanoid station at http://127.0.0.1:" in capsys.readouterr().out


@pytest.mark.slow
def test_a_humanoid_world_serves_the_humanoid_station(
        capsys: pytest.CaptureFixture[str]) -> None:
    from costeer.resources import library_dir

    world = library_dir() / "kitchen" / "humanoid" / "demo1.yaml"
    assert main(["ui", "--world", str(world), "--port", "0", "--duration", "0.5"]) == 0
    assert "humanoid station at http://127.0.0.1:" in capsys.readouterr().out


def test_sigterm_stops_the_station_over_lcm_cleanly() -> None:
    """A real ``costeer station --ui`` process: SIGTERM (supervisord's stop) closes the
    station and exits 0 with one line, as Ctrl-C does."""
    import os
    import signal
    import subprocess
    import sys

    url = f"udpm://239.255.76.68:{28600 + os.getpid() % 500}?ttl=0"
    proc = subprocess.Popen([sys.executable, "-m", "costeer", "station", "--ui", "--lcm", url,
                             "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        assert proc.stdout is not None
        assert any(line.startswith("costeer: operator station (over LCM")
                   for line in proc.stdout)  # serving (after viser's banner)
        proc.send_signal(signal.SIGTERM)
        _out, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    assert err.strip().splitlines() == ["costeer: stopping the operator station"], err
