"""Compile the ``.lcm`` message definitions with the ``lcm`` wheel's ``lcm-gen``.

The generated Python is committed (``lcmtypes/costeer_lcm/``) so that a user needs no code
generator at install time; ``python -m costeer.comms.lcmgen`` regenerates it after a ``.lcm``
file changes, and a test checks that the committed code is what ``lcm-gen`` makes today.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

__all__ = ["LCMTYPES_DIR", "LCM_PACKAGE", "generate", "lcm_gen_path"]

LCMTYPES_DIR = Path(__file__).resolve().parent / "lcmtypes"
LCM_PACKAGE = "costeer_lcm"
_PREFIX = "costeer.comms.lcmtypes"


def lcm_gen_path() -> Path:
    """The ``lcm-gen`` binary that ships inside the ``lcm`` wheel."""
    import lcm

    path = Path(lcm.__file__).resolve().parent.parent / "bin" / "lcm-gen"
    if not path.is_file():
        found = shutil.which("lcm-gen")
        if found is None:
            raise FileNotFoundError("lcm-gen: not in the lcm wheel and not on PATH")
        path = Path(found)
    return path


def generate(out_dir: Path = LCMTYPES_DIR) -> Path:
    """Generate Python for every ``lcmtypes/*.lcm`` into ``out_dir/costeer_lcm``; return it."""
    sources = sorted(LCMTYPES_DIR.glob("*.lcm"))
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([str(lcm_gen_path()), "--python", "--ppath", tmp,
                        "--package-prefix", _PREFIX, *map(str, sources)],
                       check=True, capture_output=True, text=True)
        built = Path(tmp).joinpath(*_PREFIX.split("."), LCM_PACKAGE)
        target = Path(out_dir) / LCM_PACKAGE
        if target.exists():
            shutil.rmtree(target)
        shutil.copytree(built, target)
    return target


if __name__ == "__main__":  # pragma: no cover
    print(generate())
