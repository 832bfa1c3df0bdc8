"""Shared fixtures: paths of the shipped kitchen library."""

from __future__ import annotations

from pathlib import Path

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
