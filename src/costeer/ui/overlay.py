"""What the operator station draws over the simulated scene.

- **Affordances** (``/affordances``): the operator's world model -- each object's frame, a
  wireframe of its extents and a label, and (toggle "Show frames") the world file's frames.
  When the model and the scene disagree, the operator drags the affordance into place
  (transform controls, added per client by the panels).
- **The SCT overlay** (``/sct``): the current state's target frame and its active constraint
  as geometry (:mod:`costeer.ui.shapes`): a cone, a line, a plane, a box or a sphere.
- **The end-effector trail** (``/trail``): where the hand has been.
- **A replanned motion** (``/replan``): the path of the hand the robot side planned anew and
  holds for the operator's approval (over the link, supervised autonomy).
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.sct import SCTState
from costeer.ui.shapes import constraint_shape
from costeer.world import World, frame_in_world

__all__ = ["Overlay", "instance_extents"]

_CONSTRAINT_RGB = (255, 140, 0)
_TARGET_RGB = (255, 60, 200)
_TRAIL_RGB = (20, 160, 255)
_REPLAN_RGB = (230, 30, 30)


def instance_extents(props: Any) -> tuple[float, float, float] | None:
    """(x, y, z) extents [m] of an object from its properties (frame at the bottom centre)."""
    if all(k in props for k in ("depth", "width", "height")):
        return float(props["depth"]), float(props["width"]), float(props["height"])
    if "radius" in props and "height" in props:
        d = 2 * float(props["radius"])
        return d, d, float(props["height"])
    return None


def _wxyz(pose: Pose) -> tuple[float, ...]:
    return tuple(float(v) for v in pose.quat_wxyz)


def _xyz(pose: Pose) -> tuple[float, ...]:
    return tuple(float(v) for v in pose.translation_m)


class Overlay:
    """Affordances, the SCT target and constraint, and the trail, in one viser scene."""

    def __init__(self, server: Any, trail_points: int = 400):
        self.server = server
        self.show_frames = True
        self._world: World | None = None
        self._frame_nodes: list[Any] = []
        """Root nodes only: removing or hiding a node does the same to its children."""
        self._state_key: tuple[Any, ...] | None = None
        self._sct_nodes: list[Any] = []
        self._trail_added = 0
        self._trail: deque[np.ndarray] = deque(maxlen=trail_points)
        self._trail_sent = 0
        self._replan: tuple[tuple[float, float, float], ...] = ()
        self._replan_nodes: list[Any] = []

    # -- affordances ----------------------------------------------------------------------
    def set_world(self, world: World) -> None:
        """Redraw the affordances when the world model changed (a correction, a refit)."""
        if world is self._world:
            return
        self._world = world
        scene = self.server.scene
        for node in self._frame_nodes:
            node.remove()
        self._frame_nodes = []
        for inst in world.instances.values():
            if inst.is_robot or inst.pose is None:
                continue
            root = f"/affordances/{inst.name}"
            self._frame_nodes.append(scene.add_frame(
                root, axes_length=0.08, axes_radius=0.004, wxyz=_wxyz(inst.pose),
                position=_xyz(inst.pose), visible=self.show_frames))
            scene.add_label(f"{root}/label", inst.name, position=(0.0, 0.0, 0.02))
            extents = instance_extents(inst.properties)
            if extents is not None:
                scene.add_box(f"{root}/extent", color=(0, 200, 220), dimensions=extents,
                              wireframe=True, position=(0.0, 0.0, extents[2] / 2))
            for spec in inst.frames.values():
                if spec.link is not None:
                    continue
                T = frame_in_world(world, inst, spec)
                self._frame_nodes.append(scene.add_frame(
                    f"/frames/{inst.name}/{spec.name}", axes_length=0.05, axes_radius=0.002,
                    wxyz=_wxyz(T), position=_xyz(T), visible=self.show_frames))

    def set_frames_visible(self, visible: bool) -> None:
        self.show_frames = visible
        for node in self._frame_nodes:
            node.visible = visible

    # -- the SCT state ----------------------------------------------------------------------
    def set_state(self, state: SCTState | None, T_w_target: Pose | None) -> None:
        """Draw the current state's target frame and active constraint (None: clear)."""
        key = None if state is None or T_w_target is None else (
            state.index, id(state), tuple(np.round(T_w_target.translation_m, 3)))
        if key == self._state_key:
            return
        self._state_key = key
        for node in self._sct_nodes:
            node.remove()
        self._sct_nodes = []
        if state is None or T_w_target is None:
            return
        scene = self.server.scene
        self._sct_nodes.append(scene.add_frame(
            "/sct/target", axes_length=0.07, axes_radius=0.005, origin_color=_TARGET_RGB,
            wxyz=_wxyz(T_w_target), position=_xyz(T_w_target)))
        self._sct_nodes.append(scene.add_label(
            "/sct/label", f"#{state.index} {state.operation}",
            position=tuple(T_w_target.translation_m + np.array([0.0, 0.0, 0.05]))))
        shape = constraint_shape(state.constraint, T_w_target)
        if shape is None:
            return
        if len(shape.faces):
            self._sct_nodes.append(scene.add_mesh_simple(
                "/sct/constraint", shape.vertices, shape.faces, color=_CONSTRAINT_RGB,
                opacity=0.45, side="double"))
        if len(shape.segments):
            self._sct_nodes.append(scene.add_line_segments(
                "/sct/constraint_edges", shape.segments, colors=_CONSTRAINT_RGB,
                thickness=0.006))

    # -- a replanned motion -----------------------------------------------------------------
    @property
    def replan_m(self) -> tuple[tuple[float, float, float], ...]:
        """The replanned motion's path drawn now (empty: none)."""
        return self._replan if self._replan_nodes else ()

    def set_replan(self, path_m: tuple[tuple[float, float, float], ...]) -> None:
        """Draw the link's path of the motion waiting for approval (empty: clear it)."""
        if path_m == self._replan:
            return
        self._replan = path_m
        for node in self._replan_nodes:
            node.remove()
        self._replan_nodes = []
        if len(path_m) < 2:
            return
        scene, pts = self.server.scene, np.array(path_m)
        self._replan_nodes.append(scene.add_line_segments(
            "/replan/path", np.stack([pts[:-1], pts[1:]], axis=1), colors=_REPLAN_RGB,
            thickness=0.01))
        self._replan_nodes.append(scene.add_label(
            "/replan/label", "replanned: approve?", position=tuple(pts[-1] + [0.0, 0.0, 0.05])))

    # -- trail ------------------------------------------------------------------------------
    def add_trail_point(self, p_w: np.ndarray) -> None:
        """Remember a hand position when it moved more than 2 mm."""
        p = np.asarray(p_w, dtype=float)
        if not self._trail or np.linalg.norm(p - self._trail[-1]) > 0.002:
            self._trail.append(p)
            self._trail_added += 1

    def draw_trail(self) -> None:
        if len(self._trail) < 2 or self._trail_added == self._trail_sent:
            return
        pts = np.array(self._trail)
        self._trail_sent = self._trail_added
        self.server.scene.add_line_segments("/trail", np.stack([pts[:-1], pts[1:]], axis=1),
                                            colors=_TRAIL_RGB, thickness=0.007)
