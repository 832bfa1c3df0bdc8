"""The station's perception tools: views on request, and fitting an object from a click.

Each browser gets its own: the views it asks for (the head image, the range map, the point
cloud, with their size in bytes and their age) show in its panel and in its own 3-D scene,
so a viewer changes nothing for the others. Fitting needs control: pick the object, press
"Fit from a click", click the object in the 3-D view; the fitted shape is drawn over the
points; "Accept" puts it into the world (the next plan uses it), "Discard" drops it.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

import numpy as np

from costeer.geometry import Pose

if TYPE_CHECKING:
    from costeer.ui.app import OperatorStation

__all__ = ["PerceptionPanel"]

_FIT_RGB = (40, 200, 90)


class PerceptionPanel:
    """The "Perception" folder of one browser's panel."""

    def __init__(self, station: OperatorStation, client: Any, guard: Any):
        self.station = station
        self.client = client
        self.cid: int = client.client_id
        self._fit: tuple[str, Any] | None = None
        gui = client.gui
        with gui.add_folder("Perception", expand_by_default=False):
            gui.add_button("Head image").on_click(guard(self.show_image))
            gui.add_button("Range map").on_click(guard(self.show_range_map))
            gui.add_button("Point cloud").on_click(guard(self.show_cloud))
            self.views = gui.add_markdown("")
            self.image = gui.add_image(np.zeros((136, 256, 3), np.uint8), label="view")
            names = station.fittable() or ("(none)",)
            self.target = gui.add_dropdown("Fit object", names, initial_value=names[0])
            gui.add_button("Fit from a click").on_click(guard(self.arm_click))
            gui.add_button("Accept fit").on_click(guard(self.accept))
            gui.add_button("Discard fit").on_click(guard(self.discard))
            self.fit_text = gui.add_markdown("")
        self._guard = guard
        self._shown: dict[str, tuple[int, float]] = {}

    # -- views ---------------------------------------------------------------------------
    def _note_view(self, name: str, view: Any) -> None:
        self._shown[name] = (view.bytes, view.time_s)
        now = self.station.session.sim.time_s
        self.views.content = "\n".join(
            f"- {n}: {b:,} B, {max(0.0, now - t):.1f} s old" for n, (b, t) in self._shown.items())

    def show_image(self) -> None:
        from costeer.perception.server import decode_view
        from costeer.perception.views import ImageRequest

        view = self.station.request_view(self.cid, ImageRequest("head", 512, 272, 50))
        self.image.image = decode_view(view)
        self._note_view("head image 512x272 q50", view)

    def show_range_map(self) -> None:
        from costeer.perception import codecs
        from costeer.perception.mounts import look_at
        from costeer.perception.views import RangeMapRequest

        view = self.station.request_view(
            self.cid, RangeMapRequest(look_at((0.0, 0.0, 1.4), (0.8, -0.1, 0.75))))
        q = codecs.decompress(view.payload, view.codec, view.shape)
        self.image.image = np.repeat(q[:, :, None], 3, axis=2)
        self._note_view("range map 200x200", view)

    def show_cloud(self) -> None:
        from costeer.perception.server import decode_view
        from costeer.perception.views import CloudRequest

        view = self.station.request_view(self.cid, CloudRequest((0.2, -0.9, 0.5),
                                                                (1.4, 0.9, 1.4)))
        pts = decode_view(view)
        z = (pts[:, 2] - pts[:, 2].min()) / max(1e-6, float(np.ptp(pts[:, 2])))
        colors = np.column_stack([z, 0.4 * np.ones_like(z), 1 - z]) * 255
        self.client.scene.add_point_cloud("/perception/cloud", pts, colors.astype(np.uint8),
                                          point_size=0.008)
        self._note_view(f"point cloud ({len(pts):,} points)", view)

    # -- fitting -------------------------------------------------------------------------
    def arm_click(self) -> None:
        self.station.require_control(self.cid)
        name = str(self.target.value)
        self.fit_text.content = f"Click **{name}** in the 3-D view."
        scene = self.client.scene

        @scene.on_click()
        def _clicked(event: Any) -> None:
            scene.remove_click_callback(_clicked)
            self._guard(lambda: self.fit_at(name, event.ray_origin, event.ray_direction))()

    def fit_at(self, name: str, origin: Any, direction: Any) -> Any:
        t0 = time.perf_counter()
        fit = self.station.fit(self.cid, name, origin, direction)
        self._fit = (name, fit)
        self._draw(name, fit)
        x, y, z = fit.T_world_object.translation_m
        params = ", ".join(f"{k} {v:.3f}" for k, v in fit.params.items())
        yaw = "" if fit.observed.get("yaw", True) else " (yaw not observed)"
        self.fit_text.content = (f"**{name}** at ({x:.3f}, {y:.3f}, {z:.3f}) m, yaw "
                                 f"{np.degrees(fit.T_world_object.rpy[2]):.1f} deg{yaw}; "
                                 f"{params}; {fit.inliers} inliers, "
                                 f"{(time.perf_counter() - t0) * 1e3:.0f} ms. Accept or discard.")
        return fit

    def _draw(self, name: str, fit: Any) -> None:
        T: Pose = fit.T_world_object
        p = fit.params
        scene = self.client.scene
        if "radius" in p:
            centre = T @ Pose.from_xyz_rpy([0, 0, p["height"] / 2])
            scene.add_cylinder("/perception/fit", p["radius"], p["height"], _FIT_RGB,
                               wireframe=True, wxyz=centre.quat_wxyz,
                               position=centre.translation_m)
        else:
            size = (p.get("depth", 0.5), p.get("width", 0.5), p.get("height", 0.3))
            centre = T @ Pose.from_xyz_rpy([0, 0, size[2] / 2])
            scene.add_box("/perception/fit", _FIT_RGB, size, wireframe=True,
                          wxyz=centre.quat_wxyz, position=centre.translation_m)

    def accept(self) -> None:
        if self._fit is None:
            self.fit_text.content = "No fit to accept: fit an object first."
            return
        self.station.accept_fit(self.cid, *self._fit)
        self.fit_text.content = f"Accepted: **{self._fit[0]}** moved; plan again."
        self.discard(keep_text=True)

    def discard(self, keep_text: bool = False) -> None:
        self._fit = None
        self.client.scene.remove_by_name("/perception/fit")
        if not keep_text:
            self.fit_text.content = "Fit discarded."
