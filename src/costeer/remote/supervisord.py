"""supervisord as the process supervisor of one (side, host) of a deployment.

:func:`write_config` makes the supervisord configuration (its XML-RPC interface on a Unix
socket in the run folder, every process of the host, and the host's process agent);
:func:`start` runs supervisord in the foreground as a child; :func:`rpc` is its XML-RPC API
(``supervisor.getAllProcessInfo``, ``startProcess``, ...), which the agent and the launcher use.
Supervising -- starting, restarting with back-off, stopping with SIGTERM then SIGKILL, the
processes' output logs -- is supervisord's.
"""

from __future__ import annotations

import hashlib
import shlex
import subprocess
import sys
import tempfile
import time
import xmlrpc.client
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from costeer.errors import InputError
from costeer.remote.deployment import AGENT, Deployment, ProcessSpec

__all__ = ["HostRun", "plan_host", "rpc", "start", "wait_ready", "write_config"]

_AUTORESTART = {"always": "true", "on-failure": "unexpected", "never": "false"}
_SOCKET_MAX = 100  # sun_path is 108 bytes on Linux


@dataclass(frozen=True)
class HostRun:
    """The files of one (side, host)'s supervisord."""

    side: str
    host: str
    lcm_url: str
    folder: Path
    socket: Path
    log_dir: Path

    @property
    def config(self) -> Path:
        return self.folder / "supervisord.conf"

    @property
    def url(self) -> str:
        return f"unix://{self.socket}"


def plan_host(deployment: Deployment, side: str, host: str) -> HostRun:
    """Where one (side, host)'s files go: ``RUN_DIR/SIDE-HOST/``, logs in ``RUN_DIR/logs``."""
    run_dir = deployment.run_dir.resolve()
    folder = run_dir / f"{side}-{host}"
    socket = folder / "supervisor.sock"
    if len(str(socket)) > _SOCKET_MAX:  # too long for a Unix socket: a short one in /tmp
        digest = hashlib.sha1(str(socket).encode()).hexdigest()[:12]
        socket = Path(tempfile.gettempdir()) / f"costeer-{digest}.sock"
    return HostRun(side, host, deployment.side(side).lcm_url, folder, socket, run_dir / "logs")


def _esc(text: str) -> str:
    return text.replace("%", "%%")  # supervisord expands %(name)s in values


def write_config(deployment: Deployment, run: HostRun) -> Path:
    """Write the supervisord configuration of ``run`` and return its path."""
    run.folder.mkdir(parents=True, exist_ok=True)
    run.log_dir.mkdir(parents=True, exist_ok=True)
    values = {"lcm": run.lcm_url, "run_dir": str(deployment.run_dir.resolve()),
              "log_dir": str(run.log_dir), "side": run.side, "host": run.host}
    procs = [p for p in deployment.side(run.side).processes if p.host == run.host]
    agent = ProcessSpec(AGENT, "costeer agent", host=run.host, group=AGENT, restart="always",
                        stop_s=3.0)
    agent_argv = [sys.executable, "-m", "costeer", "agent", "--side", run.side,
                  "--host", run.host, "--supervisor", run.url, "--lcm", run.lcm_url]
    lines = [
        "; made by costeer launch from the deployment " + _esc(deployment.name),
        "[unix_http_server]", f"file={_esc(str(run.socket))}", "chmod=0700", "",
        "[supervisord]", "nodaemon=true", f"logfile={_esc(str(run.folder / 'supervisord.log'))}",
        f"pidfile={_esc(str(run.folder / 'supervisord.pid'))}",
        f"childlogdir={_esc(str(run.folder))}", f"identifier=costeer-{run.side}-{run.host}",
        "silent=true", "",
        "[rpcinterface:supervisor]",
        "supervisor.rpcinterface_factory = supervisor.rpcinterface:make_main_rpcinterface", "",
        "[supervisorctl]", f"serverurl={_esc(run.url)}", "",
    ]
    groups: dict[str, list[str]] = {}
    for spec, argv in [(p, p.argv(values)) for p in procs] + [(agent, agent_argv)]:
        groups.setdefault(spec.group, []).append(spec.name)
        lines += [
            f"[program:{spec.name}]", f"command={_esc(shlex.join(argv))}",
            f"autostart={'true' if spec.start else 'false'}",
            f"autorestart={_AUTORESTART[spec.restart]}", "exitcodes=0",
            f"startsecs={spec.start_s:g}", "startretries=3",
            f"stopwaitsecs={spec.stop_s:g}", "stopasgroup=true", "killasgroup=true",
            f"stdout_logfile={_esc(str(run.folder / (spec.name + '.log')))}",
            "redirect_stderr=true", "stdout_logfile_maxbytes=10MB",
            'environment=PYTHONUNBUFFERED="1"', "",
        ]
    for group, names in groups.items():
        lines += [f"[group:{group}]", "programs=" + ",".join(names), ""]
    run.config.write_text("\n".join(lines), encoding="utf-8")
    return run.config


def start(run: HostRun) -> subprocess.Popen:
    """Run supervisord on ``run``'s configuration, in the foreground, as a child process."""
    if run.socket.exists():
        try:
            rpc(run.url).getState()
        except OSError:
            run.socket.unlink()  # left by a supervisord that was killed
        else:
            raise InputError(f"a supervisord already serves {run.side}-{run.host} "
                             f"({run.socket}): stop it, or give another --run-dir")
    log = open(run.folder / "supervisord.out", "ab")
    return subprocess.Popen([sys.executable, "-m", "supervisor.supervisord", "-c",
                             str(run.config)], stdout=log, stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL)


def wait_ready(run: HostRun, proc: subprocess.Popen, timeout_s: float = 20.0) -> None:
    """Return once supervisord answers on its socket (raise if it exits or never does)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        if proc.poll() is not None:
            out = (run.folder / "supervisord.out").read_text(errors="replace")[-400:]
            raise InputError(f"supervisord for {run.side}-{run.host} exited "
                             f"({proc.returncode}): {' '.join(out.split())}")
        try:
            if rpc(run.url).getState()["statename"] == "RUNNING":
                return
        except OSError:
            pass
        time.sleep(0.1)
    raise InputError(f"supervisord for {run.side}-{run.host} did not answer in "
                     f"{timeout_s:g} s")


def rpc(url: str) -> Any:
    """The ``supervisor`` namespace of supervisord's XML-RPC API at ``unix://PATH``."""
    from supervisor.xmlrpc import SupervisorTransport

    proxy = xmlrpc.client.ServerProxy("http://127.0.0.1",
                                      transport=SupervisorTransport(None, None, url))
    return proxy.supervisor
