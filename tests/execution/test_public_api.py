"""Every name exported by the execution and geometry packages exists."""

from __future__ import annotations

import importlib

import pytest


@pytest.mark.parametrize("module", ["costeer.execution", "costeer.execution.sources",
                                    "costeer.execution.mappings", "costeer.geometry",
                                    "costeer.geometry.constraints"])
def test_all_names_exist(module: str) -> None:
    mod = importlib.import_module(module)
    missing = [name for name in mod.__all__ if not hasattr(mod, name)]
    assert not missing


def test_execution_does_not_import_the_simulator() -> None:
    import subprocess
    import sys

    code = ("import sys, costeer.execution; "
            "print(any(m.startswith(('costeer.sim', 'mujoco')) for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"
