"""The operator station: a viser server around a :class:`~costeer.ui.session.Session`.

It composes the shared 3-D scene (:class:`~costeer.ui.sim_view.SimView` for the simulated
robot and objects, :class:`~costeer.ui.overlay.Overlay` for affordances, the SCT target and
constraint, the trail), one :class:`~costeer.ui.panels.ClientPanel` and one input shim per
browser, and the control lock (the server, clients and lock bookkeeping are
:class:`~costeer.ui.station_base.StationServer`'s, shared with the humanoid station). Every
browser request goes through a method here that checks the lock first: Stop for any
authorised client, the rest for the control holder only. A viewer thread pushes the scene
and the guide line (20 Hz) and the other panels (5 Hz).
"""

from __future__ import annotations

import threading
import time
from dataclasses import replace
from typing import Any

import numpy as np

from costeer.errors import InputError
from costeer.geometry import Pose
from costeer.ui.input import InputSample, input_to_command, tapped_buttons
from costeer.ui.overlay import Overlay
from costeer.ui.panels import ClientPanel
from costeer.ui.session import Session
from costeer.ui.shim import install_shim
from costeer.ui.sim_view import SimView
from costeer.ui.station_base import StationServer
from costeer.ui.view import guide_line

__all__ = ["OperatorStation"]

PANEL_EVERY = 4
"""Panels are refreshed every this many scene updates."""
JOG_HOLD_S = 0.25
"""A jog button press lasts this long unless its hold callback repeats it [s]."""


class OperatorStation(StationServer):
    """Serve ``session`` on ``host:port`` (port 0: any free port).

    ``shadows=False`` lightens rendering for browsers without a GPU (software WebGL).
    """

    session: Session
    panels: dict[int, ClientPanel]

    def __init__(self, session: Session, *, host: str = "127.0.0.1", port: int = 8080,
                 token: str | None = None, shadows: bool = True):
        super().__init__(session, host=host, port=port, token=token, shadows=shadows)
        scene = self.server.scene
        scene.add_grid("/floor", width=4.0, height=4.0, cell_size=0.25, section_size=1.0)
        # Behind and left of the user's shoulder, looking at the table (the panel is right).
        self.server.initial_camera.position = (-0.35, -1.35, 1.55)
        self.server.initial_camera.look_at = (0.75, 0.1, 0.8)
        self.sim_view = SimView(self.server, session.sim.model, shadows=shadows)
        self.overlay = Overlay(self.server)
        self._pressed: dict[int, frozenset[str]] = {}
        self._samples: dict[int, InputSample] = {}
        self._taps: dict[int, dict[str, int]] = {}
        self._input_lock = threading.Lock()
        self._jog: dict[int, tuple[tuple[float, float, float], float]] = {}
        self.start_viewer("costeer-viewer")

    # -- clients --------------------------------------------------------------------------
    def make_panel(self, client: Any) -> ClientPanel:
        return ClientPanel(self, client)

    def client_connected(self, client: Any) -> None:
        install_shim(client, lambda sample: self._input(client.client_id, sample))

    def client_gone(self, cid: int) -> None:
        for table in (self._pressed, self._samples, self._jog, self._taps):
            table.pop(cid, None)

    def control_changed(self) -> None:
        self.session.source.clear()  # nobody's held keys carry over to another holder

    # -- requests (each checks the lock) ----------------------------------------------------
    def stop(self, cid: int) -> None:
        self.require_authorised(cid)
        self.session.stop()

    def plan(self, cid: int, goal_text: str) -> None:
        self.require_control(cid)
        task = self.session.plan(goal_text)
        panel = self.panel(cid)
        if panel is not None:
            panel.say(f"Planned: {len(task.result.steps)} CATs." if task.found
                      else f"**No plan:** {task.result.reason}")

    def execute(self, cid: int) -> None:
        self.require_control(cid)
        self.session.execute()

    def set_mode(self, cid: int, mode: str) -> None:
        self.require_control(cid)
        self.session.set_mode(mode)

    def remote_command(self, cid: int, kind: str) -> None:
        """Pause, resume or take over, on a station over the link (control holder only)."""
        self.require_control(cid)
        command = getattr(self.session, "command", None)
        if command is None:
            raise InputError(f"{kind}: only a station over the link sends commands")
        if kind == "take_over":
            self.session.set_mode("shared")
        else:
            command(kind)

    def decide_motion(self, cid: int, approve: bool) -> None:
        """Approve or reject the motion the robot replanned (control holder only)."""
        self.require_control(cid)
        decide = getattr(self.session, "decide_motion", None)
        if decide is None:
            raise InputError("only a station over the link approves replanned motions")
        decide(approve)

    def set_local_replan(self, cid: int, allowed: bool) -> None:
        """Let the robot side replan without asking, or not (control holder only)."""
        self.require_control(cid)
        setter = getattr(self.session, "set_local_replan", None)
        if setter is None:
            raise InputError("only a station over the link sets local replanning")
        setter(allowed)

    def reset(self, cid: int) -> None:
        self.require_control(cid)
        self.session.reset()

    # -- perception (views for anyone authorised; fits for the control holder) ------------
    def fittable(self) -> tuple[str, ...]:
        from costeer.perception.fitting.affordance import fittable

        world = self.session.world
        return tuple(n for n in world.instances if fittable(world, n))

    def request_view(self, cid: int, request: Any) -> Any:
        self.require_authorised(cid)
        return self.session.request_view(request)

    def fit(self, cid: int, name: str, origin: Any, direction: Any) -> Any:
        self.require_control(cid)
        return self.session.fit(name, origin, direction)

    def accept_fit(self, cid: int, name: str, fit: Any) -> None:
        self.require_control(cid)
        self.session.accept_fit(name, fit)

    def set_frames_visible(self, cid: int, visible: bool) -> None:
        """Show or hide the object frames: the 3-D scene is shared, so only the holder may."""
        self.require_control(cid)
        self.overlay.set_frames_visible(bool(visible))

    def move_instance(self, cid: int, name: str, pose: Pose) -> None:
        self.require_control(cid)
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

    def redraw(self, n: int) -> None:
        session, hand = self.session, self.session.relay.info.hand_frame
        with session.sim_lock:
            xpos = np.array(session.sim.data.xpos)
            xquat = np.array(session.sim.data.xquat)
            p_hand = session.sim.frame_pose(hand).translation_m
        self.sim_view.update(xpos, xquat)
        self.overlay.add_trail_point(p_hand)
        line = guide_line(session)
        panels = self.listed_panels()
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

    def viewer_error(self, text: str) -> None:
        self.session.note(text, headline=False)
