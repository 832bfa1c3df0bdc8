"""The robot side's event log: the JSON-lines file as before, and each record on LCM too."""

from __future__ import annotations

import json
import threading
from collections.abc import Callable
from typing import IO, Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.execution import EventLog
from costeer.remote.bus import Bus, now_us

__all__ = ["PublishingEventLog", "SctStatus"]


class SctStatus:
    """The executing SCT as the robot side knows it, published on ``SCT_STATUS``."""

    def __init__(self, bus: Bus):
        self.bus = bus
        self.msg = t.sct_status_t()
        self.msg.state_index, self.msg.phase, self.msg.level = -1, "idle", "supervised"
        self._lock = threading.Lock()  # the guard's link thread republishes it once a second
        self.plan: t.plan_t | None = None
        """The plan being executed (or last executed), as approved: what a station that
        attaches mid-task asks for (``OPERATOR_COMMAND`` ``send_plan``)."""

    def set(self, **fields: Any) -> None:
        with self._lock:
            for k, v in fields.items():
                setattr(self.msg, k, v)
        self.publish()

    def snapshot(self) -> t.sct_status_t:
        """A copy to publish, stamped now (the fields set together stay together)."""
        with self._lock:
            msg = t.sct_status_t.decode(self.msg.encode())
        msg.utime = now_us()
        return msg

    def publish(self) -> None:
        self.bus.publish("SCT_STATUS", self.snapshot())


class PublishingEventLog(EventLog):
    """Writes every event to the file and publishes it on ``SCT_EVENT``; keeps the status."""

    def __init__(self, bus: Bus, status: SctStatus, path: str | None = None,
                 names: dict[int, str] | None = None, stream: IO[str] | None = None):
        super().__init__(path, stream=stream)
        self.bus, self.status = bus, status
        self.state_names = names or {}
        self._seq = 0
        self.listener: Callable[[str, dict[str, Any]], None] | None = None
        """Told of every record (the approval gate learns of a recovery's replan)."""

    def write(self, event: str, t_s: float, tick: int = 0, **fields: Any) -> dict[str, Any]:
        record = super().write(event, t_s, tick, **fields)
        msg = t.sct_event_t()
        msg.utime, msg.seq, msg.kind = now_us(), self._seq, event
        self._seq += 1
        index = record.get("state")
        msg.state_name = self.state_names.get(index, "") if isinstance(index, int) else ""
        msg.detail_json = json.dumps(record)
        self.bus.publish("SCT_EVENT", msg)
        if self.listener is not None:
            self.listener(event, record)
        if event == "state_entered" and isinstance(index, int):
            self.status.set(state_index=index, state_name=msg.state_name, phase="running")
        elif event == "fault":
            self.status.set(phase="failed")
        return record
