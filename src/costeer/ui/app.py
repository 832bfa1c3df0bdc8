"""The operator station: a viser server around a :class:`~costeer.ui.session.Session`.

It composes the shared 3-D scene (:class:`~costeer.ui.sim_view.SimView` for the simulated
robot and objects, :class:`~costeer.ui.overlay.Overlay` for affordances, the SCT target and
constraint, the trail), one :class:`~costeer.ui.panels.ClientPanel` and one input shim per
browser, and the control lock. Every browser request goes through a method here that checks
the lock first: Stop for any authorised client, the rest for the control holder only. A
viewer thread pushes the scene and the guide line (20 Hz) and the other panels (5 Hz).
"""

from __future__ import annotations

import threading
import time
import traceback
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from costeer.errors import InputError
from costeer.geometry import Pose
from costeer.ui.control import ControlLock
from costeer.ui.input import InputSample, input_to_command, tapped_buttons
from costeer.ui.overlay import Overlay
from costeer.ui.panels import ClientPanel
from costeer.ui.session import Session
from costeer.ui.shim import install_shim
from costeer.ui.sim_view import SimView
from costeer.ui.view import guide_line

__all__ = ["OperatorStation"]

SCENE_PERIOD_S = 0.05
PANEL_EVERY = 4
"""Panels are refreshed every this many scene updates."""
JOG_HOLD_S = 0.25
"""A jog button press lasts this long unless its hold callback repeats it [s]."""


class OperatorStation:
    """Serve ``session`` on ``host:port`` (port 0: any free port).

    ``shadows=False`` lightens rendering for browsers without a GPU (software WebGL).
    """

    def __init__(self, session: Session, *, host: str = "127.0.0.1", port: int = 8080,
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
        scene.add_grid("/floor", width=4.0, height=4.0, cell_size=0.25, section_size=1.0)
        # Behind and left of the user's shoulder, looking at the table (the panel is right).
        self.server.initial_camera.position = (-0.35, -1.35, 1.55)
        self.server.initial_camera.look_at = (0.75, 0.1, 0.8)
        self.sim_view = SimView(self.server, session.sim.model, shadows=shadows)
        self.overlay = Overlay(self.server)
        self.panels: dict[int, ClientPanel] = {}
        self._pressed: dict[int, frozenset[str]] = {}
        self._samples: dict[int, InputSample] = {}
        self._taps: dict[int, dict[str, int]] = {}
        self._input_lock = threading.Lock()
        self._jog: dict[int, tuple[tuple[float, float, float], float]] = {}
        self._panel_lock = threading.Lock()
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        self._alive = True
        self._loop = threading.Thread(target=self._viewer_loop, name="costeer-viewer",
                                      daemon=True)
        self._loop.start()

    @property
    def port(self) -> int:
        return int(self.server.get_port())

    # -- clients --------------------------------------------------------------------------
    def _connect(self, client: Any) -> None:
        panel = ClientPanel(self, client)
        install_shim(client, lambda sample: self._input(client.client_id, sample))
        with self._panel_lock:
            self.panels[client.client_id] = panel
        panel.refresh(self.session.view())

    def _disconnect(self, client: Any) -> None:
        with self._panel_lock:
            self.panels.pop(client.client_id, None)
        if self.lock.holds(client.client_id):
            self.session.source.clear()
            self.session.note(f"client {client.client_id} disconnected: control released")
        self.lock.forget(client.client_id)
        for table in (self._pressed, self._samples, self._jog, self._taps):
            table.pop(client.client_id, None)

    def _panel(self, cid: int) -> ClientPanel | None:
        with self._panel_lock:
            return self.panels.get(cid)

    # -- requests (each checks the lock) ----------------------------------------------------
    def _require_control(self, cid: int) -> None:
        self.lock.require(cid)

    def take(self, cid: int) -> None:
        self.lock.take_or_refuse(cid)
        self.session.source.clear()
        self.session.note(f"client {cid} took control")

    def release(self, cid: int) -> None:
        if self.lock.release(cid):
            self.session.source.clear()
            self.session.note(f"client {cid} released control")

    def stop(self, cid: int) -> None:
        if not self.lock.is_authorised(cid):
            raise InputError("not authorised: enter the access token first")
        self.session.stop()

    def plan(self, cid: int, goal_text: str) -> None:
        self._require_control(cid)
        task = self.session.plan(goal_text)
        panel = self._panel(cid)
        if panel is not None:
            panel.say(f"Planned: {len(task.result.steps)} CATs." if task.found
                      else f"**No plan:** {task.result.reason}")

    def execute(self, cid: int) -> None:
        self._require_control(cid)
        self.session.execute()

    def set_mode(self, cid: int, mode: str) -> None:
        self._require_control(cid)
        self.session.set_mode(mode)

    def remote_command(self, cid: int, kind: str) -> None:
        """Pause, resume or take over, on a station over the link (control holder only)."""
        self._require_control(cid)
        command = getattr(self.session, "command", None)
        if command is None:
            raise InputError(f"{kind}: only a station over the link sends commands")
        if kind == "take_over":
            self.session.set_mode("shared")
        else:
            command(kind)

    def decide_motion(self, cid: int, approve: bool) -> None:
        """Approve or reject the motion the robot replanned (control holder only)."""
        self._require_control(cid)
        decide = getattr(self.session, "decide_motion", None)
        if decide is None:
            raise InputError("only a station over the link approves replanned motions")
        decide(approve)

    def set_local_replan(self, cid: int, allowed: bool) -> None:
        """Let the robot side replan without asking, or not (control holder only)."""
        self._require_control(cid)
        setter = getattr(self.session, "set_local_replan", None)
        if setter is None:
            raise InputError("only a station over the link sets local replanning")
        setter(allowed)

    def reset(self, cid: int) -> None:
        self._require_control(cid)
        self.session.reset()

    # -- perception (views for anyone authorised; fits for the control holder) ------------
    def require_control(self, cid: int) -> None:
        self._require_control(cid)

    def fittable(self) -> tuple[str, ...]:
        from costeer.perception.fitting.affordance import fittable

        world = self.session.world
        return tuple(n for n in world.instances if fittable(world, n))

    def request_view(self, cid: int, request: Any) -> Any:
        if not self.lock.is_authorised(cid):
            raise InputError("not authorised: enter the access token first")
        return self.session.request_view(request)

    def fit(self, cid: int, name: str, origin: Any, direction: Any) -> Any:
        self._require_control(cid)
        return self.session.fit(name, origin, direction)

    def accept_fit(self, cid: int, name: str, fit: Any) -> None:
        self._require_control(cid)
        self.session.accept_fit(name, fit)

    def set_frames_visible(self, cid: int, visible: bool) -> None:
        """Show or hide the object frames: the 3-D scene is shared, so only the holder may."""
        self._require_control(cid)
        self.overlay.set_frames_visible(bool(visible))

    def move_instance(self, cid: int, name: str, pose: Pose) -> None:
        self._require_control(cid)
        self.session.move_instance(name, pose)

    def jog(self, cid: int, direction: tuple[float, float, float]) -> None:
        """An on-screen jog button is held (called at 10 Hz while it is)."""
        if self.lock.holds(cid):
            self._jog[cid] = (direction, time.monotonic() + JOG_HOLD_S)
            self._apply(cid)

    def _input(self, cid: int, sample: InputSample) -> None:
        """A browser's held input: commands from the holder, Stop from anyone authorised."""
        if sample.token is not None and not self.lock.is_authorised(cid):
            self.lock.authorise(cid, sample.token)
        self._samples[cid] = sample
        self._apply(cid)

    def device_input(self, cid: int, sample: InputSample) -> None:
        """Input from a local device (:mod:`costeer.ui.devices`), treated like a browser's."""
        self._input(cid, sample)

    def _apply(self, cid: int) -> None:
        with self._input_lock:
            self._apply_locked(cid)

    def _apply_locked(self, cid: int) -> None:
        sample = self._samples.get(cid, InputSample())
        jog = self._jog.get(cid)
        if jog is not None and jog[1] > time.monotonic():
            sample = replace(sample, jog=jog[0])
        axes, buttons = input_to_command(sample)
        # One-shot buttons: gamepad buttons by their rising edge, keys by their tap counters
        # (the browser's field updates may be coalesced, so a short tap has no edge here).
        rising = buttons - self._pressed.get(cid, frozenset())
        rising |= tapped_buttons(self._taps.get(cid, sample.taps), sample.taps)
        self._pressed[cid] = buttons
        self._taps[cid] = dict(sample.taps)
        if "stop" in rising and self.lock.is_authorised(cid):
            self.session.stop()
        if not self.lock.holds(cid):
            return
        if "autonomy" in rising:
            self.session.set_mode("auto")
        if "manual" in rising:
            self.session.set_mode("shared")
        self.session.source.update(axes, buttons - {"autonomy", "manual", "stop"})

    # -- the viewer loop ----------------------------------------------------------------------
    def _target_pose(self, state: Any) -> Pose | None:
        frame = state.target.frame if state is not None else None
        if frame is None:
            return None
        try:
            return self.session.frame_pose(frame.name)
        except Exception:
            return frame.pose_world

    def _viewer_loop(self) -> None:
        session, hand = self.session, self.session.relay.info.hand_frame
        n = 0
        while self._alive:
            t0 = time.perf_counter()
            try:
                with session.sim_lock:
                    xpos = np.array(session.sim.data.xpos)
                    xquat = np.array(session.sim.data.xquat)
                    p_hand = session.sim.frame_pose(hand).translation_m
                self.sim_view.update(xpos, xquat)
                self.overlay.add_trail_point(p_hand)
                line = guide_line(session)
                with self._panel_lock:
                    panels = list(self.panels.values())
                for panel in panels:
                    panel.set_guide(line)
                if n % PANEL_EVERY == 0:
                    view = session.view()
                    self.overlay.set_world(session.world)
                    self.overlay.set_state(view.state, self._target_pose(view.state))
                    self.overlay.draw_trail()
                    self.overlay.set_replan(view.remote.replan_path_m
                                            if view.remote is not None else ())
                    for panel in panels:
                        panel.refresh(view)
            except Exception as exc:  # keep the station alive; the log shows what happened
                # (seen: viser 1.1's message buffer sets an asyncio.Event from this thread,
                # which races with its event loop: "deque mutated during iteration")
                where = traceback.extract_tb(exc.__traceback__)[-1]
                session.note(f"viewer error: {type(exc).__name__}: {exc} "
                             f"({Path(where.filename).name}:{where.lineno})", headline=False)
                time.sleep(0.5)
            n += 1
            time.sleep(max(0.0, SCENE_PERIOD_S - (time.perf_counter() - t0)))

    def close(self) -> None:
        self._alive = False
        self._loop.join(timeout=2.0)
        self.session.close()
        self.server.stop()
