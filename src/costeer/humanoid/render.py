"""Pictures of the humanoid: the simulation's state with the planned footsteps drawn on it.

Offscreen through EGL unless ``MUJOCO_GL`` says otherwise (see :mod:`costeer.sim.render`).
Footsteps are extra scene geoms (thin translucent soles: blue left, orange right), so they
are drawn without being part of the physics.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from costeer.humanoid.footsteps.types import FootstepPlan
from costeer.humanoid.g1 import G1, HumanoidSpec

__all__ = ["render_walk"]

_COLOURS = {"left": (0.2, 0.45, 0.95, 0.6), "right": (0.95, 0.55, 0.15, 0.6)}


def render_walk(model: Any, data: Any, path: str | Path, plan: FootstepPlan | None = None,
                camera: str = "follow", width: int = 1280, height: int = 960,
                spec: HumanoidSpec = G1) -> Path:
    """Draw the current state (and ``plan``'s footsteps) from ``camera`` into a PNG."""
    from costeer.sim.render import _write_png, ensure_gl_backend

    ensure_gl_backend()
    import mujoco

    renderer = mujoco.Renderer(model, height=height, width=width)
    try:
        options = mujoco.MjvOption()
        options.geomgroup[:] = [1, 1, 1, 0, 0, 0]
        renderer.update_scene(data, camera=camera, scene_option=options)
        if plan is not None:
            corners = np.asarray(spec.sole_corners_m)
            centre = corners.mean(axis=0)
            half = (corners.max(axis=0) - corners.min(axis=0)) / 2
            scene = renderer.scene
            for step in plan.steps:
                if scene.ngeom >= scene.maxgeom:
                    break
                c, s = np.cos(step.yaw_rad), np.sin(step.yaw_rad)
                R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
                pos = np.array([step.x_m, step.y_m, step.z_m + 0.003]) + R @ [*centre, 0.0]
                mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_BOX,
                                    np.array([half[0], half[1], 0.002]), pos, R.flatten(),
                                    np.array(_COLOURS[step.foot], dtype=np.float32))
                scene.ngeom += 1
        image = renderer.render().copy()
    finally:
        renderer.close()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    _write_png(path, image)
    return path
