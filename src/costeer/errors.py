"""One error hierarchy for costeer.

Every error a user can cause derives from :class:`InputError` and carries, where it applies,
the file, line and column (:class:`SourceLocation`). The CLI maps each family to a documented
exit code (``exit_code``) and prints ``str(error)`` as one line.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "CatError",
    "CosteerError",
    "ExecutionError",
    "GoalError",
    "GroundingError",
    "InputError",
    "InternalError",
    "Interrupted",
    "MotionError",
    "PlannerError",
    "PlannerTimeout",
    "RobotError",
    "RobotSpecError",
    "SourceLocation",
    "WorldError",
    "format_choices",
    "read_source",
]


@dataclass(frozen=True)
class SourceLocation:
    """A place in a user file: 1-based line and column (0 when unknown)."""

    path: str
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.line and self.column:
            return f"{self.path}:{self.line}:{self.column}"
        if self.line:
            return f"{self.path}:{self.line}"
        return self.path

    @classmethod
    def of(cls, path: str | Path, line: int = 0, column: int = 0) -> SourceLocation:
        return cls(str(path), int(line), int(column))


def read_source(path: str | Path, what: str, error: type[CosteerError] | None = None,
                form: str = "text") -> str:
    """The UTF-8 text of a user's file (``what``: ``world file``, ``CAT file`` ...).

    A file that cannot be read raises ``error`` (default :class:`InputError`) naming it; one
    that is not UTF-8 names the line and column of the first bad byte (``form``: what the
    file should be, e.g. ``YAML text``). Every loader reads its file through this.
    """
    error = error or InputError
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise error(f"cannot read {what}: {exc.strerror or exc}",
                    SourceLocation.of(path)) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        col = len(data[data.rfind(b"\n", 0, exc.start) + 1:exc.start].decode(
            "utf-8", "replace")) + 1
        raise error(f"not a text file: byte 0x{data[exc.start]:02x} is not UTF-8 "
                    f"(a {what} is {form} in UTF-8)",
                    SourceLocation.of(path, line, col)) from None


def format_choices(name: str, valid: Iterable[str], what: str = "names") -> str:
    """``valid NAMES: a, b, c`` plus a did-you-mean hint when one is close to ``name``."""
    names = sorted(set(valid))
    if not names:
        return f"there are no {what}"
    text = f"valid {what}: " + ", ".join(names)
    close = difflib.get_close_matches(name, names, n=1)
    if close:
        text = f"did you mean {close[0]!r}? " + text
    return text


class CosteerError(Exception):
    """Base of every costeer error."""

    exit_code = 1

    def __init__(self, message: str, location: SourceLocation | None = None):
        self.message = message
        self.location = location
        super().__init__(f"{location}: {message}" if location else message)


class InputError(CosteerError):
    """Bad user input (files, goals, options): exit code 2."""

    exit_code = 2


class WorldError(InputError):
    """A world file (ODB) that breaks the world format."""


class CatError(InputError):
    """A CAT file that breaks the CAT format (syntax or validation)."""


class GoalError(InputError):
    """A goal that is not valid PDDL over the world's instances and predicates."""


class GroundingError(InputError):
    """A CAT reference that cannot be resolved against the world for a grounded plan."""


class PlannerError(CosteerError):
    """The symbolic planner failed to run (not: found no plan): exit code 4."""

    exit_code = 4


class PlannerTimeout(PlannerError):
    """The planner exceeded its time limit; its process was killed."""


class MotionError(CosteerError):
    """The motion engine could not build or solve a request."""

    exit_code = 4


class RobotError(CosteerError):
    """A robot model or robot backend could not be prepared or used."""

    exit_code = 4


class RobotSpecError(InputError, RobotError):
    """A robot spec file that breaks the robot format, or an unknown robot name: exit 2
    (bad input), though it is a :class:`RobotError` too."""


class ExecutionError(CosteerError):
    """Execution of an SCT stopped on a fault."""

    exit_code = 5


class InternalError(CosteerError):
    """A bug in costeer caught where it could be reported (the robot was stopped): exit 1."""

    exit_code = 1


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived: work stops as on Ctrl-C; exit code 128 + the signal.

    A :class:`KeyboardInterrupt`, so every place that stops cleanly on Ctrl-C stops the same
    way on SIGTERM (the executor holds the robot and closes its log, a search is killed).
    """

    def __init__(self, signum: int):
        import signal

        self.signum = int(signum)
        self.name = signal.Signals(self.signum).name
        self.detail = ""
        """What the interrupted command did about it (set by the command), for the CLI line."""
        super().__init__(self.name)

    @property
    def exit_code(self) -> int:
        return 128 + self.signum
