"""Every name ``costeer.ui`` exports exists; importing it stays light."""

from __future__ import annotations

import subprocess
import sys

import costeer.ui


def test_every_exported_name_exists() -> None:
    for name in costeer.ui.__all__:
        assert getattr(costeer.ui, name) is not None, name


def test_import_does_not_load_viser_or_mujoco() -> None:
    code = ("import sys, costeer.ui; "
            "print(any(m in sys.modules for m in ('viser', 'mujoco', 'costeer.sim')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"
