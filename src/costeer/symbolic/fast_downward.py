"""Fast Downward from the ``up-fast-downward`` wheel: translator in-process, search binary.

The translator (``fast_downward.translate``) runs in this process on the rendered texts (no
files); it keeps options in module globals and prints to stdout, so calls are serialised
with a lock and its output is captured. The search binary reads the SAS task on stdin and
writes the plan with ``--internal-plan-file``. A timeout, Ctrl-C or SIGTERM kills the
search's whole process group and removes its folder; the search also dies when its parent
is killed outright (``PR_SET_PDEATHSIG``), and folders such a kill left behind are removed
at the next search.
"""

from __future__ import annotations

import contextlib
import ctypes
import functools
import io
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from costeer.errors import PlannerError, PlannerTimeout

__all__ = ["AXIOM_SEARCH", "DEFAULT_SEARCH", "GOAL_MUTEX", "SearchOutcome", "search",
           "search_binary", "translate"]

DEFAULT_SEARCH = "astar(lmcut())"
"""Optimal A* with the LM-cut heuristic: the shortest plan, found the same way every time."""

AXIOM_SEARCH = "astar(blind())"
"""Optimal A* for tasks with axioms (disjunctive goals and preconditions compile to axioms),
which LM-cut does not support."""

GOAL_MUTEX = "Goal violates a mutex"
"""The translator's reason when goal facts fall in one mutex group (an invariant of the task
says at most one of them holds in any reachable state)."""

_LOCK = threading.Lock()

# Fast Downward's documented search exit codes.
_SUCCESS = 0
_UNSOLVABLE = {11, 12}
_OUT_OF_TIME = 23


@dataclass(frozen=True)
class SearchOutcome:
    """What the search produced: plan lines (lowercase tokens), or why there is none."""

    plan: tuple[tuple[str, ...], ...] | None
    unsolvable: bool
    reason: str
    expanded: int | None
    seconds: float


def search_binary() -> Path:
    """Path of the Fast Downward search executable shipped in the wheel."""
    import importlib.util

    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise PlannerError("Fast Downward is not installed (pip install up-fast-downward)")
    root = Path(next(iter(spec.submodule_search_locations)))
    binary = root / "downward" / "builds" / "release" / "bin" / "downward"
    if not binary.exists():
        raise PlannerError(f"Fast Downward search binary missing at {binary}")
    return binary


def translate(domain: str, problem: str) -> tuple[str | None, str]:
    """PDDL texts -> SAS text, in-process. Returns (None, reason) when trivially unsolvable."""
    with _LOCK, contextlib.redirect_stdout(io.StringIO()) as out:
        from fast_downward.translate import main as fd_main
        from fast_downward.translate import normalize, options, pddl_parser
        from fast_downward.translate.pddl_parser import lisp_parser, parsing_functions

        options.set_options(["domain.pddl", "problem.pddl"])
        try:
            dom = lisp_parser.parse_nested_list(domain.splitlines(keepends=True))
            prob = lisp_parser.parse_nested_list(problem.splitlines(keepends=True))
            task = parsing_functions.parse_task(dom, prob)
            normalize.normalize(task)
            sas = fd_main.pddl_to_sas(task)
        except (pddl_parser.ParseError, SystemExit, AssertionError, KeyError) as exc:
            raise PlannerError(f"Fast Downward's translator rejected the task: {exc}") from None
        text = io.StringIO()
        sas.output(text)
    log = out.getvalue()
    for marker in (GOAL_MUTEX, "No relaxed solution", "Trivially false goal",
                   "Simplified to trivially false goal"):
        if marker in log:
            return None, marker
    return text.getvalue(), ""


def search(sas: str, timeout_s: float = 30.0, config: str = DEFAULT_SEARCH) -> SearchOutcome:
    """Run the search binary on a SAS task; kill its process group on timeout.

    A task with axioms is searched with :data:`AXIOM_SEARCH` when ``config`` is the default.
    """
    if config == DEFAULT_SEARCH and "begin_rule" in sas:
        config = AXIOM_SEARCH
    start = time.perf_counter()
    remove_stale_folders()
    with tempfile.TemporaryDirectory(prefix=f"{TEMP_PREFIX}{os.getpid()}-") as tmp:
        plan_file = Path(tmp) / "plan"
        cmd = [str(search_binary()), "--search", config, "--internal-plan-file", str(plan_file)]
        proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, cwd=tmp,
                                start_new_session=True, preexec_fn=_die_with_parent())
        try:
            stdout, stderr = proc.communicate(sas, timeout=timeout_s)
        except subprocess.TimeoutExpired:
            _kill_group(proc)
            raise PlannerTimeout(f"Fast Downward search timed out after {timeout_s:g} s "
                                 "and was stopped") from None
        except BaseException:
            _kill_group(proc)
            raise
        seconds = time.perf_counter() - start
        expanded = _expanded(stdout)
        code = proc.returncode
        if code == _SUCCESS and plan_file.exists():
            lines = [ln.strip() for ln in plan_file.read_text().splitlines()]
            steps = tuple(tuple(ln.strip("()").split()) for ln in lines
                          if ln and not ln.startswith(";"))
            return SearchOutcome(steps, False, "", expanded, seconds)
        if code in _UNSOLVABLE:
            return SearchOutcome(None, True, "the search space was exhausted: no sequence of "
                                 "actions reaches the goal", expanded, seconds)
        if code == _OUT_OF_TIME:
            raise PlannerTimeout("Fast Downward search ran out of time")
        tail = (stderr or stdout).strip().splitlines()[-3:]
        raise PlannerError(f"Fast Downward search failed with exit code {code}: "
                           + " | ".join(tail))


TEMP_PREFIX = "costeer-fd-"
"""Search folders are ``costeer-fd-<pid>-<random>`` in the temporary directory."""

_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> Callable[[], None] | None:
    """A ``preexec_fn`` that makes the search get SIGKILL when its parent dies (Linux).

    The kernel sends the signal when the *thread* that forked the child ends, not the
    process: :func:`search` waits for the child in the thread that started it, so that
    thread outlives the child unless the whole process dies -- which is the case to cover
    (SIGKILL of ``costeer plan``; the search is in its own session, so the terminal's
    signals do not reach it). ``prctl`` is looked up here, before the fork; the child only
    calls it and checks that the parent did not die in between.
    """
    if not sys.platform.startswith("linux"):
        return None
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
    parent = os.getpid()

    def preexec() -> None:
        prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        if os.getppid() != parent:  # the parent died before prctl took effect
            os._exit(1)

    return preexec


@functools.cache
def remove_stale_folders() -> tuple[str, ...]:
    """Remove search folders left by runs that were killed (their process is gone); once
    per process. Returns the folders removed."""
    removed = []
    root = Path(tempfile.gettempdir())
    for folder in root.glob(f"{TEMP_PREFIX}*"):
        pid_text = folder.name[len(TEMP_PREFIX):].split("-", 1)[0]
        if not pid_text.isdigit() or not folder.is_dir():
            continue
        pid = int(pid_text)
        if pid == os.getpid() or _alive(pid):
            continue
        shutil.rmtree(folder, ignore_errors=True)
        removed.append(str(folder))
    return tuple(removed)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _kill_group(proc: subprocess.Popen[str]) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(proc.pid, signal.SIGKILL)
    with contextlib.suppress(Exception):
        proc.communicate(timeout=5)


def _expanded(stdout: str) -> int | None:
    for line in reversed(stdout.splitlines()):
        if line.startswith("Expanded ") and "state" in line:
            try:
                return int(line.split()[1])
            except (IndexError, ValueError):
                return None
    return None
