"""The event log: one JSON object per line, flushed as it is written.

Every event carries ``t`` (robot clock [s]), ``tick`` and ``event``; the rest depends on the
event (``state_entered``, ``state_left``, ``source_switched``, ``constraint_active``,
``constraint_released``, ``block_effect``, ``stale_command``, ``fault``, ``recovery``,
``finished`` ...). The file is written line by line and flushed after each, so a run that
stops on a fault, or is killed, keeps everything up to its last tick.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import IO, Any

import numpy as np

from costeer.geometry import Pose

__all__ = ["EventLog", "jsonable"]


def jsonable(value: Any) -> Any:
    """Plain JSON values for numpy arrays, poses, sets, tuples and literals."""
    if isinstance(value, Pose):
        return value.to_dict()
    if isinstance(value, np.ndarray):
        return [round(float(v), 9) for v in value.ravel()]
    if isinstance(value, np.floating | np.integer):
        return value.item()
    if isinstance(value, float):
        return round(value, 9)
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple | set | frozenset):
        items = [jsonable(v) for v in value]
        return sorted(items, key=str) if isinstance(value, set | frozenset) else items
    if value is None or isinstance(value, bool | int | str):
        return value
    return str(value)


class EventLog:
    """Collects events in memory and, when given a path or stream, writes JSON lines."""

    def __init__(self, path: str | Path | None = None, stream: IO[str] | None = None,
                 keep: bool = True):
        self._own = path is not None
        self._stream: IO[str] | None = open(path, "w", encoding="utf-8") if path else stream
        self.keep = keep
        self.events: list[dict[str, Any]] = []

    def write(self, event: str, t_s: float, tick: int = 0, **fields: Any) -> dict[str, Any]:
        record = {"t": round(float(t_s), 6), "tick": int(tick), "event": event}
        record.update({k: jsonable(v) for k, v in fields.items()})
        if self.keep:
            self.events.append(record)
        if self._stream is not None:
            self._stream.write(json.dumps(record) + "\n")
            self._stream.flush()
        return record

    def of(self, event: str) -> list[dict[str, Any]]:
        """The kept events named ``event``, in order."""
        return [e for e in self.events if e["event"] == event]

    def close(self) -> None:
        if self._own and self._stream is not None:
            self._stream.close()
        self._stream = None

    def __enter__(self) -> EventLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
