"""The deployment file: which processes run on each side, on which host, how they restart.

As the DRC's procman configuration: one file lists every process of the robot side and of the
operator station (command, host, group, restart policy). ``costeer launch`` turns each
(side, host) of it into a supervisord configuration (:mod:`costeer.remote.supervisord`) and
adds a process agent to it (:mod:`costeer.remote.agent`), so nothing here supervises anything.
docs/remote.md describes the keys.
"""

from __future__ import annotations

import shlex
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from costeer.errors import InputError, SourceLocation, format_choices

__all__ = ["RESTART", "Deployment", "ProcessSpec", "SideSpec", "load_deployment",
           "parse_deployment"]

SIDES = ("robot", "station")
RESTART = ("always", "on-failure", "never")
"""always: restart whenever it exits; on-failure: when it exits non-zero; never."""
AGENT = "agent"
"""The name the launcher gives each host's process agent (not to be used in the file)."""

_TOP = {"name", "run_dir", "sides"}
_SIDE = {"lcm", "processes"}
_PROCESS = {"command", "host", "group", "restart", "start", "start_s", "stop_s"}
_PLACEHOLDERS = ("lcm", "run_dir", "log_dir", "side", "host")


@dataclass(frozen=True)
class ProcessSpec:
    """One process of one side."""

    name: str
    command: str
    """A shell-like command line; ``costeer ...`` runs with the launcher's Python, and
    ``{lcm}``, ``{run_dir}``, ``{log_dir}``, ``{side}``, ``{host}`` are filled in."""
    host: str = "localhost"
    group: str = ""
    """The supervisord group (default: the process's own name)."""
    restart: str = "on-failure"
    start: bool = True
    """Started with its supervisord (false: only when asked)."""
    start_s: float = 1.0
    """It must stay up this long to count as started (supervisord's ``startsecs``)."""
    stop_s: float = 10.0
    """After SIGTERM, wait this long before SIGKILL (``stopwaitsecs``)."""

    def argv(self, values: dict[str, str]) -> list[str]:
        """The command as an argument list, placeholders filled in."""
        words = [w.format(**values) for w in shlex.split(self.command)]
        if words and words[0] == "costeer":
            words = [sys.executable, "-m", "costeer", *words[1:]]
        return words


@dataclass(frozen=True)
class SideSpec:
    name: str
    lcm_url: str
    processes: tuple[ProcessSpec, ...]

    def hosts(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(p.host for p in self.processes))


@dataclass(frozen=True)
class Deployment:
    name: str
    run_dir: Path
    """Where supervisord's files and the logs go (relative paths: to the current folder)."""
    sides: dict[str, SideSpec]

    def side(self, name: str) -> SideSpec:
        try:
            return self.sides[name]
        except KeyError:
            raise InputError(f"deployment {self.name!r} has no side {name!r}; "
                             + format_choices(name, self.sides, "sides")) from None


def load_deployment(path: str | Path) -> Deployment:
    """Read and validate a deployment file; errors name the file, line, column and key."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read deployment: {exc.strerror or exc}",
                         SourceLocation.of(path)) from None
    return parse_deployment(text, str(path))


def parse_deployment(text: str, source: str = "<string>") -> Deployment:
    from costeer.comms.channels import DEFAULT_LCM_URLS
    from costeer.world.load import load_yaml

    data, marks = load_yaml(text, source)

    def fail(message: str, *path: Any) -> InputError:
        return InputError(message, SourceLocation.of(source, *marks.get(tuple(path))))

    def mapping(value: Any, what: str, *path: Any) -> dict:
        if not isinstance(value, dict):
            raise fail(f"{what}: expected a mapping, got {type(value).__name__}", *path)
        return value

    def keys(value: dict, valid: set[str], *path: Any) -> None:
        for key in value:
            if key not in valid:
                raise fail(f"unknown key {key!r}; " + format_choices(str(key), valid, "keys"),
                           *path, key, "__key__")

    def text_of(value: Any, what: str, *path: Any) -> str:
        if not isinstance(value, str) or not value.strip():
            raise fail(f"{what}: expected a non-empty string, got {value!r}", *path)
        return value

    def seconds(value: Any, what: str, *path: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
            raise fail(f"{what}: expected a number of seconds >= 0, got {value!r}", *path)
        return float(value)

    top = mapping(data, "a deployment file", )
    keys(top, _TOP)
    if "sides" not in top:
        raise fail("a deployment needs 'sides' (robot and/or station)")
    sides_in = mapping(top["sides"], "sides", "sides")
    sides: dict[str, SideSpec] = {}
    for side, body in sides_in.items():
        if side not in SIDES:
            raise fail(f"unknown side {side!r}; " + format_choices(str(side), SIDES, "sides"),
                       "sides", side, "__key__")
        body = mapping(body, f"side {side}", "sides", side)
        keys(body, _SIDE, "sides", side)
        url = text_of(body.get("lcm", DEFAULT_LCM_URLS[side]), "lcm", "sides", side, "lcm")
        procs_in = mapping(body.get("processes", {}), "processes", "sides", side, "processes")
        procs = []
        for name, spec in procs_in.items():
            at = ("sides", side, "processes", name)
            if not isinstance(name, str) or not name.replace("-", "_").isidentifier() \
                    or name == AGENT:
                raise fail(f"process name {name!r}: expected letters, digits, '_' or '-' "
                           f"(and not {AGENT!r}, the launcher's)", *at, "__key__")
            spec = mapping(spec, f"process {name}", *at)
            keys(spec, _PROCESS, *at)
            if "command" not in spec:
                raise fail(f"process {name}: 'command' is required", *at)
            command = text_of(spec["command"], "command", *at, "command")
            try:
                ProcessSpec(name, command).argv({k: "" for k in _PLACEHOLDERS})
            except KeyError as exc:
                raise fail(f"command: unknown placeholder {{{exc.args[0]}}}; placeholders are "
                           + ", ".join("{" + p + "}" for p in _PLACEHOLDERS),
                           *at, "command") from None
            except (IndexError, ValueError) as exc:
                raise fail(f"command: {exc}; placeholders are "
                           + ", ".join("{" + p + "}" for p in _PLACEHOLDERS),
                           *at, "command") from None
            restart = spec.get("restart", "on-failure")
            if restart not in RESTART:
                raise fail(f"restart: {restart!r}; "
                           + format_choices(str(restart), RESTART, "policies"), *at, "restart")
            start = spec.get("start", True)
            if not isinstance(start, bool):
                raise fail(f"start: expected true or false, got {start!r}", *at, "start")
            procs.append(ProcessSpec(
                name, command,
                host=text_of(spec.get("host", "localhost"), "host", *at, "host"),
                group=text_of(spec.get("group", name), "group", *at, "group"),
                restart=restart, start=start,
                start_s=seconds(spec.get("start_s", 1.0), "start_s", *at, "start_s"),
                stop_s=seconds(spec.get("stop_s", 10.0), "stop_s", *at, "stop_s")))
        sides[side] = SideSpec(side, url, tuple(procs))
    name = text_of(top.get("name", Path(source).stem), "name", "name")
    run_dir = Path(text_of(top.get("run_dir", f"runs/{name}"), "run_dir", "run_dir"))
    return Deployment(name, run_dir, sides)
