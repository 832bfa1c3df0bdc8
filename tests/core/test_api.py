"""Every name a package exports exists (mink once exported names that did not)."""

from __future__ import annotations

import importlib

import pytest

PACKAGES = ["costeer", "costeer.geometry", "costeer.world", "costeer.cat", "costeer.symbolic",
            "costeer.sct", "costeer.errors", "costeer.pipeline", "costeer.objects",
            "costeer.humanoid", "costeer.humanoid.footsteps", "costeer.humanoid.walking",
            "costeer.comms", "costeer.comms.link", "costeer.comms.shaper", "costeer.remote",
            "costeer.run"]


@pytest.mark.parametrize("name", PACKAGES)
def test_all_exports_exist(name: str) -> None:
    module = importlib.import_module(name)
    for export in module.__all__:
        assert hasattr(module, export), f"{name}.{export}"


def test_the_pure_core_imports_no_heavy_backend() -> None:
    import subprocess
    import sys

    code = ("import sys, costeer.world, costeer.cat, costeer.symbolic, costeer.sct, "
            "costeer.geometry, costeer.pipeline, costeer.objects, costeer.objects.shapes, "
            "costeer.objects.state\n"
            "bad = [m for m in ('mujoco', 'pydrake', 'viser', 'lcm', 'mink', 'trimesh') "
            "if m in sys.modules]\n"
            "print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
