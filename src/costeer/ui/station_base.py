"""What every viser operator station shares: the server, the clients, the control lock, the
viewer thread.

:class:`~costeer.ui.app.OperatorStation` (the arms, embedded or over the link) and
:class:`~costeer.ui.humanoid.station.HumanoidStation` differ in their scene and panels; the
bookkeeping around them is this: a viser server with the station theme, one panel per
connected browser (made by :meth:`StationServer.make_panel`), the control lock
(:class:`~costeer.ui.control.ControlLock`) and the requests every station answers (take,
release, the holder check), and a viewer thread that redraws every ``SCENE_PERIOD_S`` and
keeps serving when a redraw fails.
"""

from __future__ import annotations

import threading
import time
import traceback
from pathlib import Path
from typing import Any

from costeer.errors import InputError
from costeer.ui.control import ControlLock

__all__ = ["SCENE_PERIOD_S", "StationServer"]

SCENE_PERIOD_S = 0.05
"""The viewer thread redraws the scene this often [s]."""


class StationServer:
    """The shared part of a station serving ``session`` on ``host:port`` (0: any free port).

    A subclass builds its scene after ``__init__`` and then calls :meth:`start_viewer`; it
    implements :meth:`make_panel` and :meth:`redraw`, and may extend the client hooks.
    """

    def __init__(self, session: Any, *, host: str, port: int, token: str | None,
                 shadows: bool):
        import viser

        self.session = session
        self.lock = ControlLock(token)
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.server.gui.configure_theme(control_width="large", dark_mode=False,
                                        show_logo=False)
        self.server.scene.set_up_direction("+z")
        self.server.scene.configure_default_lights(cast_shadow=shadows)
        self.panels: dict[int, Any] = {}
        self._panel_lock = threading.Lock()
        self._alive = True
        self._loop: threading.Thread | None = None

    def start_viewer(self, name: str) -> None:
        """Serve browsers and start the viewer thread (once the scene is built)."""
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        self._loop = threading.Thread(target=self._viewer_loop, name=name, daemon=True)
        self._loop.start()

    @property
    def port(self) -> int:
        return int(self.server.get_port())

    # -- what a subclass provides -----------------------------------------------------------
    def make_panel(self, client: Any) -> Any:
        """The panel of a newly connected browser (it has ``refresh(view)``)."""
        raise NotImplementedError

    def redraw(self, n: int) -> None:
        """The viewer thread's ``n``-th redraw of the scene and the panels."""
        raise NotImplementedError

    def client_connected(self, client: Any) -> None:
        """A browser's panel was made (before it is listed)."""

    def client_gone(self, cid: int) -> None:
        """A browser left: forget what was kept for it."""

    def control_changed(self) -> None:
        """Someone took or released control, or left holding it."""

    # -- clients ----------------------------------------------------------------------------
    def _connect(self, client: Any) -> None:
        panel = self.make_panel(client)
        self.client_connected(client)
        with self._panel_lock:
            self.panels[client.client_id] = panel
        panel.refresh(self.session.view())

    def _disconnect(self, client: Any) -> None:
        cid = client.client_id
        with self._panel_lock:
            self.panels.pop(cid, None)
        if self.lock.holds(cid):
            self.control_changed()
            self.session.note(f"client {cid} disconnected: control released")
        self.lock.forget(cid)
        self.client_gone(cid)

    def panel(self, cid: int) -> Any:
        """The panel of client ``cid`` (None once it left)."""
        with self._panel_lock:
            return self.panels.get(cid)

    def listed_panels(self) -> list[Any]:
        with self._panel_lock:
            return list(self.panels.values())

    # -- requests every station answers ------------------------------------------------------
    def require_control(self, cid: int) -> None:
        self.lock.require(cid)

    def require_authorised(self, cid: int) -> None:
        """Stop and looking are for anyone with the token (or everyone without one)."""
        if not self.lock.is_authorised(cid):
            raise InputError("not authorised: enter the access token first")

    def take(self, cid: int) -> None:
        self.lock.take_or_refuse(cid)
        self.control_changed()
        self.session.note(f"client {cid} took control")

    def release(self, cid: int) -> None:
        if self.lock.release(cid):
            self.control_changed()
            self.session.note(f"client {cid} released control")

    # -- the viewer loop --------------------------------------------------------------------
    def _viewer_loop(self) -> None:
        n = 0
        while self._alive:
            t0 = time.perf_counter()
            try:
                self.redraw(n)
            except Exception as exc:  # keep the station alive; the log shows what happened
                # (seen: viser 1.1's message buffer sets an asyncio.Event from this thread,
                # which races with its event loop: "deque mutated during iteration")
                where = traceback.extract_tb(exc.__traceback__)[-1]
                self.viewer_error(f"viewer error: {type(exc).__name__}: {exc} "
                                  f"({Path(where.filename).name}:{where.lineno})")
                time.sleep(0.5)
            n += 1
            time.sleep(max(0.0, SCENE_PERIOD_S - (time.perf_counter() - t0)))

    def viewer_error(self, text: str) -> None:
        """A redraw failed: say so in the event log."""
        self.session.note(text)

    def close(self) -> None:
        self._alive = False
        if self._loop is not None:
            self._loop.join(timeout=2.0)
        self.session.close()
        self.server.stop()
