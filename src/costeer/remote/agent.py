"""A host's process agent: its supervisord's process table on LCM, and commands from the station.

As the DRC's procman deputy, but the supervising is supervisord's: the agent reads
``getAllProcessInfo`` twice a second and publishes a :class:`process_list_t` on
``PROCESS_STATUS`` when something changed and at least once a second (the robot side's shaper
carries it to the station). It carries out a ``PROCESS_COMMAND`` (start, stop, restart) meant
for its side and host through the XML-RPC API, once per command id (the station repeats a
command until it sees the id reported), and reports the outcome in the next list.
"""

from __future__ import annotations

import threading
import time
import xmlrpc.client
from collections import deque
from dataclasses import dataclass
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import Bus, now_us
from costeer.remote.deployment import AGENT
from costeer.remote.supervisord import rpc

__all__ = ["ACTIONS", "AgentConfig", "run_agent"]

ACTIONS = ("start", "stop", "restart")


@dataclass(frozen=True)
class AgentConfig:
    side: str
    host: str
    supervisor_url: str
    """``unix://PATH`` of the supervisord's XML-RPC socket."""
    lcm_url: str
    read_period_s: float = 0.5
    publish_period_s: float = 1.0


def run_agent(config: AgentConfig, stop: threading.Event | None = None) -> None:
    """Publish the process table until ``stop`` is set (or for ever)."""
    stop = stop or threading.Event()
    bus = Bus(config.lcm_url)
    api = rpc(config.supervisor_url)
    pending: deque[t.process_command_t] = deque(maxlen=32)
    done: deque[int] = deque(maxlen=64)
    last: dict[str, Any] = {"id": 0, "error": ""}

    def on_command(msg: t.process_command_t) -> None:
        if msg.side == config.side and msg.host == config.host and msg.command_id not in done:
            done.append(msg.command_id)
            pending.append(msg)

    def worker() -> None:  # a stop waits for the process to exit: not in the publishing loop
        api_w = rpc(config.supervisor_url)
        while not stop.is_set():
            if not pending:
                time.sleep(0.05)
                continue
            cmd = pending.popleft()
            error = _carry_out(api_w, cmd)
            last["id"], last["error"] = cmd.command_id, error

    bus.on("PROCESS_COMMAND", on_command)
    threading.Thread(target=worker, name="agent-commands", daemon=True).start()
    seq, t_pub, previous = 0, 0.0, None
    while not stop.is_set():
        wall = time.monotonic()
        bus.poll(0.0)
        table, up = _read(api, config.host)
        key = (up, [(p.group, p.name, p.state, p.pid) for p in table], last["id"])
        if key != previous or wall - t_pub >= config.publish_period_s:
            msg = t.process_list_t()
            msg.utime, msg.seq, msg.side, msg.host = now_us(), seq, config.side, config.host
            msg.supervisor_up = up
            msg.processes, msg.num_processes = table, len(table)
            msg.command_id, msg.command_error = last["id"], last["error"]
            bus.publish("PROCESS_STATUS", msg)
            seq, t_pub, previous = seq + 1, wall, key
        while not stop.is_set() and time.monotonic() - wall < config.read_period_s:
            bus.poll(min(0.05, config.read_period_s))


def _read(api: Any, host: str) -> tuple[list[t.process_status_t], bool]:
    try:
        infos = api.getAllProcessInfo()
    except (OSError, xmlrpc.client.Error):
        return [], False
    table = []
    for info in infos:
        p = t.process_status_t()
        p.utime = int(info.get("now", 0)) * 1_000_000
        p.host, p.name, p.group = host, info["name"], info["group"]
        p.state, p.pid = info["statename"], int(info["pid"])
        p.exit_code, p.description = int(info["exitstatus"]), info.get("description", "")
        table.append(p)
    return table, True


def _carry_out(api: Any, cmd: t.process_command_t) -> str:
    """Do one command; '' when it went through, else why not."""
    if cmd.action not in ACTIONS:
        return f"unknown action {cmd.action!r} (start, stop, restart)"
    name = cmd.name if ":" in cmd.name else f"{cmd.name}:*"
    if name.split(":")[0] == AGENT and cmd.action != "start":
        return "the agent does not stop itself (it is how the station reaches this host)"
    try:
        if cmd.action in ("stop", "restart"):
            api.stopProcessGroup(name[:-2], True) if name.endswith(":*") \
                else api.stopProcess(name, True)
        if cmd.action in ("start", "restart"):
            api.startProcessGroup(name[:-2], False) if name.endswith(":*") \
                else api.startProcess(name, False)
    except xmlrpc.client.Fault as exc:
        if exc.faultString.startswith(("NOT_RUNNING", "ALREADY_STARTED")):
            return ""  # already as asked
        return f"supervisord: {exc.faultString}"
    except OSError as exc:
        return f"supervisord unreachable: {exc}"
    return ""
