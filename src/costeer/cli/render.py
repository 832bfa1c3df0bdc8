"""``costeer render --world FILE --out scene.png``: draw a world's simulated scene offscreen.

Uses EGL unless ``MUJOCO_GL`` says otherwise (``osmesa`` for a software-only machine). The
scene is built, optionally randomised (``--seed``) and settled for ``--settle`` seconds with
the robot holding its home configuration, then drawn from a named camera.
"""

from __future__ import annotations

import os
from pathlib import Path

import click

from costeer.cli.options import FiniteFloat, InputPath

os.environ.setdefault("MUJOCO_GL", "egl")  # before anything imports mujoco


@click.command(name="render")
@click.option("--world", "world_path", required=True, type=InputPath(path_type=Path),
              help="World file (YAML).")
@click.option("--out", "out_path", required=True, type=InputPath(path_type=Path),
              help="PNG file to write.")
@click.option("--camera", default="overview", show_default=True,
              help="Camera of the scene: overview, front or side.")
@click.option("--width", default=1280, show_default=True, type=click.IntRange(16, 1600))
@click.option("--height", default=960, show_default=True, type=click.IntRange(16, 1200))
@click.option("--seed", default=None, type=click.IntRange(min=0),
              help="Randomise object poses with this seed.")
@click.option("--settle", "settle_s", default=0.5, show_default=True,
              type=FiniteFloat(0.0, 60.0), help="Simulated seconds before drawing.")
def command(world_path: Path, out_path: Path, camera: str, width: int, height: int,
            seed: int | None, settle_s: float) -> int:
    """Render the world's scene to a PNG."""
    from costeer.errors import InputError
    from costeer.sim import open_world, render_png

    try:
        if not world_path.is_file():
            raise InputError(f"--world: no such file {world_path}")
    except ValueError as exc:  # a NUL in the name
        raise InputError(f"--world {str(world_path)!r}: {exc}") from None
    sim = open_world(world_path, seed=seed)
    sim.step(settle_s)
    try:
        path = render_png(sim, out_path, camera=camera, width=width, height=height)
    except (OSError, ValueError) as exc:  # a full disk, a file for a folder, a NUL
        text = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise InputError(f"--out {str(out_path)!r}: cannot write: {text}") from None
    click.echo(f"wrote {path} ({width}x{height}, camera {camera}, t={sim.time_s:.2f} s)")
    return 0
