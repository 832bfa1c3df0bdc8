"""Option types and output helpers shared by the commands: bad values fail before any work.

A number option is finite and inside its range (``nan``, ``inf`` and ``-1`` seconds are not
durations); an output file's folder must exist and be writable when the command starts, so a
typo in ``--log`` or ``--sct`` is reported before planning, not after a run. Writing an
output that still fails (a full disk) is bad input naming the option, never a traceback.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import click

from costeer.errors import InputError

__all__ = ["FiniteFloat", "InputPath", "OutputFile", "OutputFolder", "save_pddl",
           "write_output"]


class FiniteFloat(click.ParamType):
    """A finite float in ``[low, high]`` (``low_open``: strictly above ``low``)."""

    name = "float"

    def __init__(self, low: float | None = None, high: float | None = None, *,
                 low_open: bool = False):
        self.low, self.high, self.low_open = low, high, low_open

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> float:
        try:
            number = float(value)
        except (TypeError, ValueError, OverflowError):
            self.fail(f"{value!r} is not a number", param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number; {self._range()}", param, ctx)
        low, high = self.low, self.high
        if low is not None and (number < low or (self.low_open and number == low)):
            self.fail(f"{value!r} is out of range; {self._range()}", param, ctx)
        if high is not None and number > high:
            self.fail(f"{value!r} is out of range; {self._range()}", param, ctx)
        return number

    def _range(self) -> str:
        low = "" if self.low is None else f"{self.low:g} {'<' if self.low_open else '<='} "
        high = "" if self.high is None else f" <= {self.high:g}"
        return f"expected {low}x{high}"


class InputPath(click.Path):
    """``click.Path`` that reports a name the OS refuses (a NUL byte) as bad input, not a
    ``ValueError`` traceback (only in-process callers can pass one; a shell cannot)."""

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> Any:
        try:
            return super().convert(value, param, ctx)
        except ValueError as exc:
            self.fail(f"{value!r}: {exc}", param, ctx)


def _writable_folder(folder: Path) -> str | None:
    """Why files cannot be created in ``folder``, or None when they can."""
    if not folder.exists():
        return f"the folder {folder} does not exist"
    if not folder.is_dir():
        return f"{folder} is not a folder"
    if not os.access(folder, os.W_OK | os.X_OK):
        return f"the folder {folder} is not writable"
    return None


class OutputFile(click.ParamType):
    """A file the command will write: its folder exists and is writable (checked at start)."""

    name = "file"

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> str:
        if "\x00" in os.fsdecode(value):  # pathlib's checks answer False, open() raises
            self.fail(f"cannot write {value!r}: a file name has no NUL byte", param, ctx)
        try:
            return self._check(Path(os.fsdecode(value)), param, ctx)
        except (OSError, ValueError) as exc:  # an embedded NUL, a name too long
            self.fail(f"cannot write {value!r}: {exc}", param, ctx)

    def _check(self, path: Path, param: click.Parameter | None,
               ctx: click.Context | None) -> str:
        if path.is_dir():
            self.fail(f"{path} is a folder, not a file", param, ctx)
        if path.exists():
            if not os.access(path, os.W_OK):
                self.fail(f"{path} is not writable", param, ctx)
            return str(path)
        why = _writable_folder(path.parent if str(path.parent) else Path("."))
        if why is not None:
            self.fail(f"cannot write {path}: {why}", param, ctx)
        return str(path)


class OutputFolder(click.ParamType):
    """A folder the command will write into; created if missing, its parent must exist."""

    name = "folder"

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> str:
        if "\x00" in os.fsdecode(value):
            self.fail(f"cannot write into {value!r}: a folder name has no NUL byte", param, ctx)
        path = Path(os.fsdecode(value))
        try:
            if path.exists():
                why = _writable_folder(path)
            else:
                why = _writable_folder(path.parent if str(path.parent) else Path("."))
        except (OSError, ValueError) as exc:
            why = str(exc)
        if why is not None:
            self.fail(f"cannot write into {path}: {why}", param, ctx)
        return str(path)


def write_output(option: str, path: str | Path, text: str) -> None:
    """Write an output file; an OS error (disk full, permissions) is bad input naming it."""
    try:
        Path(path).write_text(text, encoding="utf-8")
    except (OSError, ValueError) as exc:
        raise InputError(f"{option} {path!s}: cannot write: {_why(exc)}") from None


def save_pddl(option: str, task: Any, folder: str) -> None:
    """Write ``domain.pddl`` and ``problem.pddl`` (:meth:`PlanningTask.save`) as an output."""
    try:
        task.save(folder)
    except (OSError, ValueError) as exc:
        raise InputError(f"{option} {folder}: cannot write: {_why(exc)}") from None


def _why(exc: Exception) -> str:
    return getattr(exc, "strerror", None) or str(exc)
