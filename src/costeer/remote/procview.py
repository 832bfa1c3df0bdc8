"""The station's view of every host's processes, and its start/stop/restart commands.

:class:`ProcessView` follows ``PROCESS_STATUS`` on the station's LCM network (the station's own
agents publish there; the robot side's arrive through the shaper) and sends
``PROCESS_COMMAND`` -- repeated with the same id, as Stop is, until the agent reports that id
done, because a command may be lost on the link. Any operator side (``costeer processes``,
the viser station) uses it; it needs only a :class:`~costeer.remote.bus.Bus`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.errors import InputError, format_choices
from costeer.remote.agent import ACTIONS
from costeer.remote.bus import Bus, now_us

__all__ = ["HostView", "ProcessView"]

STALE_S = 3.0
"""A host not heard from for this long is shown as unreachable (its agent, or the link)."""


@dataclass
class HostView:
    """The last process list of one (side, host) and when it arrived (station clock)."""

    side: str
    host: str
    last: t.process_list_t
    received_s: float

    def reachable(self, now_s: float | None = None) -> bool:
        return (now_s if now_s is not None else time.monotonic()) - self.received_s < STALE_S \
            and self.last.supervisor_up


@dataclass
class _Pending:
    cmd: t.process_command_t
    sent_s: float = 0.0
    error: str | None = None
    done: bool = False


@dataclass
class ProcessView:
    bus: Bus
    repeat_s: float = 0.5
    hosts: dict[tuple[str, str], HostView] = field(default_factory=dict)
    _pending: dict[int, _Pending] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.bus.on("PROCESS_STATUS", self._on_list)

    def _on_list(self, msg: t.process_list_t) -> None:
        self.hosts[(msg.side, msg.host)] = HostView(msg.side, msg.host, msg, time.monotonic())
        p = self._pending.get(msg.command_id)
        if p is not None and (p.cmd.side, p.cmd.host) == (msg.side, msg.host):
            p.done, p.error = True, msg.command_error

    def rows(self) -> list[tuple[str, str, str, str, str]]:
        """(side, host, group:name, state, description), unreachable hosts' as UNREACHABLE."""
        now = time.monotonic()
        out = []
        for (side, host), view in sorted(self.hosts.items()):
            for p in view.last.processes:
                state = p.state if view.reachable(now) else f"UNREACHABLE (was {p.state})"
                out.append((side, host, f"{p.group}:{p.name}", state, p.description))
        return out

    def find(self, name: str) -> tuple[str, str, str]:
        """(side, host, group:name) of ``SIDE/HOST/NAME``, ``HOST/NAME`` or a unique ``NAME``."""
        parts = name.split("/")
        candidates = []
        for (side, host), view in self.hosts.items():
            for p in view.last.processes:
                full = f"{p.group}:{p.name}"
                want = parts[-1]
                if want not in (full, p.name, p.group):
                    continue
                if len(parts) >= 2 and parts[-2] != host:
                    continue
                if len(parts) == 3 and parts[0] != side:
                    continue
                candidates.append((side, host, full if want != p.group else p.group))
        candidates = list(dict.fromkeys(candidates))
        if len(candidates) == 1:
            return candidates[0]
        known = sorted({f"{s}/{h}/{g}" for s, h, g, *_ in self.rows()})
        if not candidates:
            raise InputError(f"no process {name!r} on any host heard from; "
                             + format_choices(name, known, "processes"))
        raise InputError(f"process {name!r} is on several hosts: "
                         + ", ".join(f"{s}/{h}/{n}" for s, h, n in candidates))

    def command(self, side: str, host: str, name: str, action: str) -> int:
        """Send a command (repeated by :meth:`pump` until done); return its id."""
        if action not in ACTIONS:
            raise InputError(f"unknown action {action!r}; "
                             + format_choices(action, ACTIONS, "actions"))
        cmd = t.process_command_t()
        cmd.utime = cmd.command_id = now_us()
        cmd.side, cmd.host, cmd.name, cmd.action = side, host, name, action
        self._pending[cmd.command_id] = _Pending(cmd)
        self.pump()
        return cmd.command_id

    def pump(self) -> None:
        """Send again every command not yet reported done (call it from the UI's loop)."""
        now = time.monotonic()
        for p in self._pending.values():
            if not p.done and now - p.sent_s >= self.repeat_s:
                self.bus.publish("PROCESS_COMMAND", p.cmd)
                p.sent_s = now

    def outcome(self, command_id: int) -> str | None:
        """None while pending; '' when done, else the agent's reason it failed."""
        p = self._pending[command_id]
        return p.error if p.done else None
