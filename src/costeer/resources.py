"""Where the shipped data lives: the kitchen library (world files, CATs) and benchmarks.

They are the repository's ``library/`` and ``benchmarks/`` folders, used in place by the
editable install of the README; ``COSTEER_LIBRARY`` points elsewhere.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["default_cats", "default_world", "library_dir"]

_PACKAGE = Path(__file__).resolve().parent


def library_dir() -> Path:
    """The shipped scenario library (``COSTEER_LIBRARY`` overrides it)."""
    env = os.environ.get("COSTEER_LIBRARY")
    if env:
        return Path(env)
    return _PACKAGE.parents[1] / "library"


def default_world() -> Path:
    """Demo 1 of the CATs paper: the main job's world."""
    return library_dir() / "kitchen" / "demo1.yaml"


def default_cats() -> Path:
    return library_dir() / "kitchen" / "cats"
