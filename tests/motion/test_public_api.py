"""Every exported name exists; importing costeer.motion does not import Drake."""

from __future__ import annotations

import subprocess
import sys

import costeer.motion
import costeer.motion.constraints
import costeer.motion.planners


def test_exported_names_exist():
    for module in (costeer.motion, costeer.motion.constraints, costeer.motion.planners):
        for name in module.__all__:
            assert hasattr(module, name), f"{module.__name__}.{name}"


def test_import_is_lazy():
    code = "import sys, costeer.motion; print('pydrake' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
