"""Offscreen pictures of a simulation (EGL by default, OSMesa if ``MUJOCO_GL=osmesa``).

MuJoCo picks its OpenGL backend when it is first imported, from ``MUJOCO_GL``;
:func:`ensure_gl_backend` sets ``egl`` unless the caller chose, and must run before that.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from costeer.errors import CosteerError, InputError, format_choices

if TYPE_CHECKING:
    from costeer.sim.simulation import Simulation

__all__ = ["RenderError", "ensure_gl_backend", "render_image", "render_png"]


_HINTS = {
    "egl": "EGL comes with the graphics driver: install libegl1, or use software rendering "
           "with MUJOCO_GL=osmesa and libosmesa6",
    "osmesa": "install libosmesa6, or use EGL with MUJOCO_GL=egl and libegl1",
    "glfw": "GLFW needs a display: use MUJOCO_GL=egl (libegl1) on a machine without one",
}


class RenderError(CosteerError):
    """No offscreen OpenGL backend on this machine: exit code 4 (a backend failure)."""

    exit_code = 4


def ensure_gl_backend() -> str:
    """Set ``MUJOCO_GL`` to ``egl`` when unset; return the backend in use."""
    return os.environ.setdefault("MUJOCO_GL", "egl")


def render_image(sim: Simulation, *, camera: str = "overview", width: int = 1280,
                 height: int = 960) -> np.ndarray:
    """An RGB image (height x width x 3, uint8) of the simulation's current state."""
    ensure_gl_backend()
    import mujoco

    m = sim.model
    cameras = [m.camera(i).name for i in range(m.ncam)]
    if camera not in cameras:
        raise InputError(f"unknown camera {camera!r}; {format_choices(camera, cameras, 'cameras')}")
    width = min(width, m.vis.global_.offwidth)
    height = min(height, m.vis.global_.offheight)
    try:
        renderer = mujoco.Renderer(m, height=height, width=width)
    except Exception as exc:  # ImportError, PyOpenGL's NullFunctionError, a GL error ...
        backend = os.environ.get("MUJOCO_GL", "")
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise RenderError(f"cannot render offscreen with MUJOCO_GL={backend}: {first} "
                          f"({_HINTS.get(backend, _HINTS['egl'])})") from None
    try:
        options = mujoco.MjvOption()
        options.geomgroup[:] = [1, 1, 1, 0, 0, 0]  # solid and visual geoms; no collision meshes
        renderer.update_scene(sim.data, camera=camera, scene_option=options)
        return renderer.render().copy()
    finally:
        renderer.close()


def render_png(sim: Simulation, path: str | Path, *, camera: str = "overview",
               width: int = 1280, height: int = 960) -> Path:
    """Render the current state to a PNG file; return its path."""
    image = render_image(sim, camera=camera, width=width, height=height)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _write_png(path, image)
    return path


def _write_png(path: Path, image: np.ndarray) -> None:
    """A minimal PNG writer (zlib), so rendering needs no imaging library."""
    import struct
    import zlib

    h, w, _ = image.shape
    raw = b"".join(b"\x00" + image[row].astype(np.uint8).tobytes() for row in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + tag + data
                + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
    path.write_bytes(png)
