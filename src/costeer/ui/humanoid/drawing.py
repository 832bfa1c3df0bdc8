"""What the humanoid station draws besides the robot: the terrain, the walking goal and the
planned footsteps (sole boxes, blue left and orange right, as ``costeer walk --png``).

The terrain's patches and obstacles are geoms of MuJoCo's world body, which
:class:`~costeer.ui.sim_view.SimView` leaves to the viewer's grid; here they are boxes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from costeer.humanoid.footsteps import FootstepPlan
from costeer.humanoid.g1 import G1, HumanoidSpec

__all__ = ["FOOT_RGB", "FootstepsView", "draw_terrain", "sole_box", "yaw_quat"]

FOOT_RGB = {"left": (51, 115, 242), "right": (242, 140, 38)}
_GOAL_RGB = (40, 180, 90)


def yaw_quat(yaw_rad: float) -> tuple[float, float, float, float]:
    """The wxyz quaternion of a heading about +Z."""
    return (float(np.cos(yaw_rad / 2)), 0.0, 0.0, float(np.sin(yaw_rad / 2)))


def sole_box(x_m: float, y_m: float, z_m: float, yaw_rad: float,
             spec: HumanoidSpec = G1) -> tuple[np.ndarray, tuple[float, float, float]]:
    """Centre and size of a sole whose frame stands at (x, y, z) facing ``yaw_rad``."""
    corners = np.asarray(spec.sole_corners_m)
    centre = corners.mean(axis=0)
    size = corners.max(axis=0) - corners.min(axis=0)
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    offset = np.array([c * centre[0] - s * centre[1], s * centre[0] + c * centre[1]])
    return (np.array([x_m + offset[0], y_m + offset[1], z_m + 0.006]),
            (float(size[0]), float(size[1]), 0.008))


def draw_terrain(scene: Any, model: Any) -> None:
    """The world body's box geoms (raised patches, obstacles) as boxes under ``/terrain``."""
    import mujoco

    for g in range(model.ngeom):
        if model.geom_bodyid[g] != 0 or model.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX:
            continue
        rgb = tuple(int(255 * c) for c in model.geom_rgba[g][:3])
        scene.add_box(f"/terrain/{model.geom(g).name or g}", rgb, 2 * model.geom_size[g],
                      position=tuple(model.geom_pos[g]),
                      wxyz=tuple(model.geom_quat[g]))


class FootstepsView:
    """The planned steps and the goal in the shared scene, redrawn when the plan changes."""

    def __init__(self, scene: Any):
        self.scene = scene
        self._count = 0
        self._drawn: object = None

    def draw(self, plan: FootstepPlan | None, goal: tuple[float, float, float],
             goal_z_m: float) -> None:
        key = (id(plan), goal)
        if key == self._drawn:
            return
        self._drawn = key
        steps = plan.steps if plan is not None else ()
        for i, step in enumerate(steps):
            centre, size = sole_box(step.x_m, step.y_m, step.z_m, step.yaw_rad)
            self.scene.add_box(f"/footsteps/{i}", FOOT_RGB[step.foot], size, opacity=0.8,
                               position=tuple(centre), wxyz=yaw_quat(step.yaw_rad),
                               cast_shadow=False)
        for i in range(len(steps), self._count):
            self.scene.remove_by_name(f"/footsteps/{i}")
        self._count = len(steps)
        x, y, yaw = goal
        self.scene.add_frame("/walk_goal", axes_length=0.25, axes_radius=0.008,
                             position=(x, y, goal_z_m + 0.01), wxyz=yaw_quat(yaw))
        self.scene.add_box("/walk_goal/pad", _GOAL_RGB, (0.3, 0.4, 0.004), opacity=0.35,
                           cast_shadow=False)

    @property
    def count(self) -> int:
        """Steps drawn now."""
        return self._count
