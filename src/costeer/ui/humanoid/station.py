"""The humanoid operator station: a viser server around a :class:`WalkSession`.

Like :class:`~costeer.ui.app.OperatorStation` for the arms: a shared 3-D scene (the G1
posed from the live physics by :class:`~costeer.ui.sim_view.SimView`, the terrain, the
walking goal and the planned footsteps), one :class:`HumanoidPanel` per browser, and the
control lock of :class:`~costeer.ui.control.ControlLock` (the server and client bookkeeping
are :class:`~costeer.ui.station_base.StationServer`'s). Every request goes through a
method here that checks the lock: Stop (which cancels a walk at the next stand) for any
authorised client, moving the goal, Plan, Approve, Cancel and Reset for the holder only.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from costeer.ui.humanoid.drawing import FootstepsView, draw_terrain
from costeer.ui.humanoid.panel import HumanoidPanel
from costeer.ui.humanoid.session import WalkSession
from costeer.ui.sim_view import SimView
from costeer.ui.station_base import StationServer

__all__ = ["HumanoidStation"]


class HumanoidStation(StationServer):
    """Serve ``session`` on ``host:port`` (port 0: any free port)."""

    session: WalkSession
    panels: dict[int, HumanoidPanel]

    def __init__(self, session: WalkSession, *, host: str = "127.0.0.1", port: int = 8080,
                 token: str | None = None, shadows: bool = True):
        super().__init__(session, host=host, port=port, token=token, shadows=shadows)
        scene = self.server.scene
        scene.add_grid("/floor", width=7.0, height=5.0, cell_size=0.25, section_size=1.0,
                       position=(1.5, 0.0, 0.0))
        # Behind and left of the robot, looking along its walk (the panel is on the right).
        self.server.initial_camera.position = (-1.7, 1.4, 1.7)
        self.server.initial_camera.look_at = (1.2, -0.2, 0.2)
        model = session.walker.model
        self.sim_view = SimView(self.server, model, shadows=shadows)
        draw_terrain(scene, model)
        self.footsteps = FootstepsView(scene)
        self.start_viewer("costeer-humanoid-viewer")

    def make_panel(self, client: Any) -> HumanoidPanel:
        return HumanoidPanel(self, client)

    # -- requests (each checks the lock) ----------------------------------------------------
    def stop(self, cid: int) -> None:
        self.require_authorised(cid)
        if self.session.walking:
            self.session.cancel()

    def set_goal(self, cid: int, x_m: float, y_m: float, yaw_rad: float) -> Any:
        self.require_control(cid)
        return self.session.set_goal(x_m, y_m, yaw_rad)

    def plan(self, cid: int) -> Any:
        self.require_control(cid)
        return self.session.replan()

    def approve(self, cid: int) -> None:
        self.require_control(cid)
        self.session.approve()

    def cancel(self, cid: int) -> None:
        self.require_control(cid)
        self.session.cancel()

    def reset(self, cid: int) -> None:
        self.require_control(cid)
        self.session.reset()

    # -- the viewer loop ----------------------------------------------------------------------
    def redraw(self, n: int) -> None:
        self.sim_view.update(*self.session.body_poses())
        view = self.session.view()
        x, y, _ = view.goal
        self.footsteps.draw(view.plan, view.goal, self.session.terrain.height_at(np.array([x, y])))
        for panel in self.listed_panels():
            panel.refresh(view)
