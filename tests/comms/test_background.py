"""Slow work off the live loop (costeer.remote.background): a thread's value and error, a
child process's answers, its error and its death, each reported to the caller."""

from __future__ import annotations

import os
import threading

import pytest

from costeer.remote.background import ChildProcess, in_thread, run_in_child, serve


def test_in_thread_gives_the_value_and_reports_an_error_to_on_error() -> None:
    assert in_thread(lambda: 6 * 7, "t").result(timeout=5) == 42
    seen: list[BaseException] = []
    done = threading.Event()

    def fail() -> None:
        raise ValueError("no plan")

    work = in_thread(fail, "t", on_error=lambda exc: (seen.append(exc), done.set()))
    with pytest.raises(ValueError, match="no plan"):
        work.result(timeout=5)
    assert done.wait(5) and isinstance(seen[0], ValueError)


def test_run_in_child_returns_the_value_computed_in_another_process() -> None:
    assert run_in_child(os.getpid, name="pid") != os.getpid()


def test_an_error_in_the_child_is_raised_here_with_its_traceback() -> None:
    def fail() -> None:
        raise KeyError("lab_table")

    with pytest.raises(RuntimeError, match=r"(?s)check: .*KeyError: 'lab_table'"):
        run_in_child(fail, name="check")


def _double_or_die(conn, *_args) -> None:  # type: ignore[no-untyped-def]
    def handle(x: int) -> int:
        if x < 0:
            os._exit(3)  # the worker dies without answering
        return 2 * x

    serve(conn, handle)


def test_a_served_child_answers_each_request_and_its_death_names_the_exit_code() -> None:
    child = ChildProcess(_double_or_die, method="fork", name="doubler")
    try:
        child.send(21)
        assert child.receive() == ("ok", 42)
        child.send(-1)
        kind, why = child.receive()
        assert kind == "error" and "doubler process ended (exit code 3)" in why
    finally:
        child.close()
