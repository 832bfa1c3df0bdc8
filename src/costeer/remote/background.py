"""Slow work off the thread that reads the network and keeps the heartbeat going.

Planning (Fast Downward, seconds), the motion check and motion planning (seconds of Python
and C extensions that hold the interpreter lock) must not stop a side's live loop: its robot
states, heartbeat and Stop. Two ways, one module:

- :func:`in_thread`: ``fn`` in a daemon thread, its value or error in a
  :class:`~concurrent.futures.Future` (the live loop goes on and looks at it; the station's
  task plan, the operator station's motion check and goal list). Enough for work that
  releases the lock (a planner's subprocess) or is short.
- A child process over a pipe, for work that holds the lock: in a thread it starved the live
  loop (gaps of 3 s in ``ROBOT_STATE`` on the robot side; at a load average of 30 the
  station's solvers held the lock for up to 1.7 s at a time). :class:`ChildProcess` starts a
  child with one end of a pipe; the child answers each request with ``("ok", value)`` or
  ``("error", text)`` (:func:`answer`, :func:`serve`), and a child that died is read as an
  error naming its exit code. The robot side's
  :class:`~costeer.remote.planner_process.PlannerProcess` is one (spawned, serving requests
  until closed); :func:`run_in_child` is one call in a forked child (the station's motion
  check for review, whose inputs are closures and large frozen values: forking copies them).
"""

from __future__ import annotations

import functools
import multiprocessing
import threading
import traceback
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any, Literal

__all__ = ["ChildProcess", "answer", "in_thread", "run_in_child", "serve"]


def in_thread(fn: Callable[[], Any], name: str,
              on_error: Callable[[BaseException], None] | None = None) -> Future[Any]:
    """Start ``fn()`` in a daemon thread named ``name``; its value or exception lands in the
    returned future (``result()`` raises it again), and an exception goes to ``on_error``
    too (work nobody waits for: its error would be seen nowhere)."""
    future: Future[Any] = Future()

    def work() -> None:
        future.set_running_or_notify_cancel()
        try:
            future.set_result(fn())
        except BaseException as exc:  # the caller's: raised again by result()
            future.set_exception(exc)
            if on_error is not None:
                on_error(exc)

    threading.Thread(target=work, name=name, daemon=True).start()
    return future


class ChildProcess:
    """A child process and this side's end of its pipe (see the module docstring).

    ``target(conn, *args)`` runs in the child with the other end; ``method`` is
    multiprocessing's start method (``spawn``: no fork of a process with threads and an open
    GL context; ``fork``: the child shares what this process built, closures included)."""

    def __init__(self, target: Callable[..., None], args: tuple[Any, ...] = (), *,
                 method: Literal["spawn", "fork"], name: str):
        ctx: Any = multiprocessing.get_context(method)
        self.name = name
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=target, args=(child, *args), daemon=True,
                                 name="costeer-" + name.replace(" ", "-"))
        self._proc.start()
        child.close()

    @property
    def pid(self) -> int | None:
        """The child's process id."""
        return self._proc.pid

    def send(self, item: Any) -> None:
        self._conn.send(item)

    def receive(self) -> tuple[str, Any]:
        """The child's next answer, ``(kind, value)``; ``("error", why)`` if it died."""
        try:
            return self._conn.recv()
        except EOFError:
            self._proc.join(timeout=5.0)
            return "error", f"the {self.name} process ended (exit code {self._proc.exitcode})"

    def close(self, timeout_s: float = 5.0) -> None:
        """Ask the child to end (``None`` on the pipe), wait, terminate it if it does not."""
        try:
            self._conn.send(None)
        except (OSError, ValueError):
            pass
        self._proc.join(timeout=timeout_s)
        if self._proc.is_alive():
            self._proc.terminate()
            self._proc.join(timeout=timeout_s)
        self._conn.close()


def answer(conn: Any, fn: Callable[[], Any]) -> None:
    """In the child: send ``("ok", fn())``, or ``("error", the traceback's end)``."""
    try:
        value = fn()
    except Exception:  # reported in the parent, which raises it
        conn.send(("error", traceback.format_exc(limit=3).rstrip()))
        return
    conn.send(("ok", value))


def serve(conn: Any, handle: Callable[[Any], Any]) -> None:
    """In the child: answer every request with ``handle(request)`` until ``None`` or EOF."""
    while True:
        try:
            item = conn.recv()
        except (EOFError, KeyboardInterrupt):
            return
        if item is None:
            return
        answer(conn, functools.partial(handle, item))


def run_in_child(fn: Callable[[], Any], *, name: str) -> Any:
    """``fn()`` in a forked child, its value sent back (it must pickle); an error there is
    raised here as a RuntimeError. Without ``fork`` (not Linux) it runs in this process."""
    try:
        multiprocessing.get_context("fork")
    except ValueError:
        return fn()
    child = ChildProcess(_once, (fn,), method="fork", name=name)
    try:
        kind, value = child.receive()
    finally:
        child.close()
    if kind == "error":
        raise RuntimeError(f"{name}: {value}")
    return value


def _once(conn: Any, fn: Callable[[], Any]) -> None:
    answer(conn, fn)
