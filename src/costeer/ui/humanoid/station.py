"""The humanoid operator station: a viser server around a :class:`WalkSession`.

Like :class:`~costeer.ui.app.OperatorStation` for the arms: a shared 3-D scene (the G1
posed from the live physics by :class:`~costeer.ui.sim_view.SimView`, the terrain, the
walking goal and the planned footsteps), one :class:`HumanoidPanel` per browser, and the
control lock of :class:`~costeer.ui.control.ControlLock`. Every request goes through a
method here that checks the lock: Stop (which cancels a walk at the next stand) for any
authorised client, moving the goal, Plan, Approve, Cancel and Reset for the holder only.
"""

from __future__ import annotations

import threading
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np

from costeer.errors import InputError
from costeer.ui.control import ControlLock
from costeer.ui.humanoid.drawing import FootstepsView, draw_terrain
from costeer.ui.humanoid.panel import HumanoidPanel
from costeer.ui.humanoid.session import WalkSession
from costeer.ui.sim_view import SimView

__all__ = ["HumanoidStation"]

SCENE_PERIOD_S = 0.05


class HumanoidStation:
    """Serve ``session`` on ``host:port`` (port 0: any free port)."""

    def __init__(self, session: WalkSession, *, host: str = "127.0.0.1", port: int = 8080,
                 token: str | None = None, shadows: bool = True):
        import viser

        self.session = session
        self.lock = ControlLock(token)
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.server.gui.configure_theme(control_width="large", dark_mode=False,
                                        show_logo=False)
        scene = self.server.scene
        scene.set_up_direction("+z")
        scene.configure_default_lights(cast_shadow=shadows)
        scene.add_grid("/floor", width=7.0, height=5.0, cell_size=0.25, section_size=1.0,
                       position=(1.5, 0.0, 0.0))
        # Behind and left of the robot, looking along its walk (the panel is on the right).
        self.server.initial_camera.position = (-1.7, 1.4, 1.7)
        self.server.initial_camera.look_at = (1.2, -0.2, 0.2)
        model = session.walker.model
        self.sim_view = SimView(self.server, model, shadows=shadows)
        draw_terrain(scene, model)
        self.footsteps = FootstepsView(scene)
        self.panels: dict[int, HumanoidPanel] = {}
        self._panel_lock = threading.Lock()
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        self._alive = True
        self._loop = threading.Thread(target=self._viewer_loop, name="costeer-humanoid-viewer",
                                      daemon=True)
        self._loop.start()

    @property
    def port(self) -> int:
        return int(self.server.get_port())

    # -- clients --------------------------------------------------------------------------
    def _connect(self, client: Any) -> None:
        panel = HumanoidPanel(self, client)
        with self._panel_lock:
            self.panels[client.client_id] = panel
        panel.refresh(self.session.view())

    def _disconnect(self, client: Any) -> None:
        with self._panel_lock:
            self.panels.pop(client.client_id, None)
        if self.lock.holds(client.client_id):
            self.session.note(f"client {client.client_id} disconnected: control released")
        self.lock.forget(client.client_id)

    def panel(self, cid: int) -> HumanoidPanel | None:
        with self._panel_lock:
            return self.panels.get(cid)

    # -- requests (each checks the lock) ----------------------------------------------------
    def require_control(self, cid: int) -> None:
        self.lock.require(cid)

    def take(self, cid: int) -> None:
        self.lock.take_or_refuse(cid)
        self.session.note(f"client {cid} took control")

    def release(self, cid: int) -> None:
        if self.lock.release(cid):
            self.session.note(f"client {cid} released control")

    def stop(self, cid: int) -> None:
        if not self.lock.is_authorised(cid):
            raise InputError("not authorised: enter the access token first")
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
    def _draw(self) -> None:
        view = self.session.view()
        x, y, _ = view.goal
        self.footsteps.draw(view.plan, view.goal, self.session.terrain.height_at(np.array([x, y])))
        with self._panel_lock:
            panels = list(self.panels.values())
        for panel in panels:
            panel.refresh(view)

    def _viewer_loop(self) -> None:
        while self._alive:
            t0 = time.perf_counter()
            try:
                self.sim_view.update(*self.session.body_poses())
                self._draw()
            except Exception as exc:  # keep the station alive; the log shows what happened
                where = traceback.extract_tb(exc.__traceback__)[-1]
                self.session.note(f"viewer error: {type(exc).__name__}: {exc} "
                                  f"({Path(where.filename).name}:{where.lineno})")
                time.sleep(0.5)
            time.sleep(max(0.0, SCENE_PERIOD_S - (time.perf_counter() - t0)))

    def close(self) -> None:
        self._alive = False
        self._loop.join(timeout=2.0)
        self.session.close()
        self.server.stop()
