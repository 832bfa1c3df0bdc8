"""``costeer bench NAME``: run ``benchmarks/NAME.py`` (each defines a click ``command``).

Benchmarks live in the repository's ``benchmarks/`` folder. In a checkout (editable install)
it is found next to ``src/``; ``COSTEER_BENCHMARKS`` may point elsewhere.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import click

from costeer.errors import InputError, format_choices


def benchmarks_dir() -> Path:
    env = os.environ.get("COSTEER_BENCHMARKS")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[3] / "benchmarks"


def _available() -> list[str]:
    folder = benchmarks_dir()
    if not folder.is_dir():
        return []
    return sorted(p.stem for p in folder.glob("*.py") if not p.stem.startswith("_"))


def _load(name: str) -> click.Command:
    names = _available()
    if name not in names:
        where = benchmarks_dir()
        raise InputError(f"unknown benchmark {name!r} (in {where}); {format_choices(name, names)}")
    path = benchmarks_dir() / f"{name}.py"
    if str(path.parent) not in sys.path:  # benchmarks import their shared _common module
        sys.path.insert(0, str(path.parent))
    spec = importlib.util.spec_from_file_location(f"costeer_benchmarks.{name}", path)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.command


class _BenchGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return _available()

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        return _load(name)


@click.group(cls=_BenchGroup, name="bench")
def command() -> None:
    """Run a benchmark: prints a table and writes JSON with --json OUT."""
