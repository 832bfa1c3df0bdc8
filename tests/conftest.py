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


_GROUPS = {"comms": "net", "hardening": "net"}
"""Test folders that run processes on LCM networks, loopback ports or signals: under
``pytest -n 2 --dist loadgroup`` they run one after another on one worker."""
_REALTIME = {"test_shaper_network.py", "test_burst.py", "test_netns.py", "test_link.py"}
"""Tests that measure the wall clock (link rates and latencies) besides the browser folder:
marked ``realtime``, which the full test command runs alone, after the parallel part."""


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark the real-time tests (``tests/ui``, :data:`_REALTIME`) and group the others for
    pytest-xdist: the network/process folders and the Ray sweep in one group, every other
    module in its own (its module fixtures are built once)."""
    for item in items:
        rel = item.path.relative_to(ROOT / "tests")
        if rel.parts[0] == "ui" or rel.name in _REALTIME:
            item.add_marker(pytest.mark.realtime)
        group = "net" if rel.name == "test_spread.py" else _GROUPS.get(rel.parts[0], str(rel))
        item.add_marker(pytest.mark.xdist_group(group))
