"""Shared fixtures: paths of the shipped kitchen library."""

from __future__ import annotations

import os
from pathlib import Path

# MuJoCo picks its OpenGL backend when first imported, by whichever test imports it first:
# offscreen rendering needs EGL chosen before that.
os.environ.setdefault("MUJOCO_GL", "egl")

import pytest

ROOT = Path(__file__).resolve().parents[1]
KITCHEN = ROOT / "library" / "kitchen"
CATS = KITCHEN / "cats"


@pytest.fixture(scope="session")
def kitchen() -> Path:
    return KITCHEN


@pytest.fixture(scope="session")
def cats_dir() -> Path:
    return CATS
