"""A demo 1 simulation and its sensors, shared by the perception tests (built once)."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DEMO1 = ROOT / "library" / "kitchen" / "demo1.yaml"


@pytest.fixture(scope="module")
def sim():
    from costeer.sim import open_world

    return open_world(DEMO1)
