"""The event log: one JSON object per line, flushed as it is written.

Every event carries ``t`` (robot clock [s]), ``tick`` and ``event``; the rest depends on the
event (``state_entered``, ``state_left``, ``source_switched``, ``constraint_active``,
``constraint_released``, ``block_effect``, ``stale_command``, ``fault``, ``recovery``,
``finished`` ...). The file is written line by line and flushed after each, so a run that
stops on a fault, or is killed, keeps everything up to its last tick. A write that fails (a
full disk) raises :class:`~costeer.errors.ExecutionError` once -- the executor stops the
robot on it -- and the events stay in memory.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import IO, Any

import numpy as np

from costeer.errors import ExecutionError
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
        self._path = path if path is not None else "stream"
        self._stream: IO[str] | None = open(path, "w", encoding="utf-8") if path else stream
        self.keep = keep
        self.events: list[dict[str, Any]] = []
        self.error: str | None = None
        """Why the file could not be written (the first write that failed raised
        :class:`~costeer.errors.ExecutionError`: the executor stops on it); None when fine."""

    def write(self, event: str, t_s: float, tick: int = 0, **fields: Any) -> dict[str, Any]:
        record = {"t": round(float(t_s), 6), "tick": int(tick), "event": event}
        record.update({k: jsonable(v) for k, v in fields.items()})
        if self.keep:
            self.events.append(record)
        if self._stream is not None:
            try:
                self._stream.write(json.dumps(record) + "\n")
                self._stream.flush()
            except OSError as exc:  # a full disk: stop writing, keep the events in memory
                self.error = f"the event log {self._path} cannot be written: " \
                             f"{exc.strerror or exc}"
                self._drop_stream()
                raise ExecutionError(self.error) from None
        return record

    def _drop_stream(self) -> None:
        stream, self._stream = self._stream, None
        if self._own and stream is not None:
            try:
                stream.close()
            except OSError:
                pass

    def of(self, event: str) -> list[dict[str, Any]]:
        """The kept events named ``event``, in order."""
        return [e for e in self.events if e["event"] == event]

    def close(self) -> None:
        if self._own and self._stream is not None:
            try:
                self._stream.close()
            except OSError as exc:
                self.error = self.error or f"the event log {self._path} cannot be written: " \
                                           f"{exc.strerror or exc}"
        self._stream = None

    def __enter__(self) -> EventLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
