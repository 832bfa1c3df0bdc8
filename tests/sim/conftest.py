"""Shared fixtures of the simulation tests; MuJoCo renders offscreen with EGL unless told."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco

import pytest

from costeer.world import load_world

from .motions import LIBRARY


@pytest.fixture(scope="session")
def demo1():
    return load_world(LIBRARY / "demo1.yaml")


@pytest.fixture(scope="session")
def demo2():
    return load_world(LIBRARY / "demo2.yaml")
