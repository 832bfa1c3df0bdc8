"""One browser's panels: Stop, control, goal, execute, jog, plan, facts, event log, view.

Each client gets its own panel (so it can say "you hold control" to one browser and "client 3
holds control" to the others); the 3-D scene is shared. Every callback is guarded: a bad
goal or a refused action shows a message in that panel and never reaches the server's loop.
What a panel may do is decided by the station (:class:`~costeer.ui.app.OperatorStation`):
Stop for any authorised client, everything else only for the control holder. The guarded
callbacks and the Control folder are :class:`~costeer.ui.panel_base.StationPanel`'s.
"""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Any

from costeer.errors import InputError
from costeer.geometry import Pose
from costeer.ui.input import keys_help
from costeer.ui.panel_base import StationPanel
from costeer.ui.panel_base import md as _md
from costeer.ui.view import SessionView

if TYPE_CHECKING:
    from costeer.ui.app import OperatorStation

__all__ = ["ClientPanel"]

JOG = {"+X ahead": (1, 0, 0), "-X back": (-1, 0, 0), "+Y left": (0, 1, 0),
       "-Y right": (0, -1, 0), "+Z up": (0, 0, 1), "-Z down": (0, 0, -1)}


class ClientPanel(StationPanel):
    """The GUI of one connected browser."""

    station: OperatorStation
    holder_text = "You **hold control**: keys, gamepad and jog move the robot."

    def __init__(self, station: OperatorStation, client: Any):
        super().__init__(station, client)
        self._adjusters: list[Any] = []
        gui = client.gui
        self.stop_button = gui.add_button("STOP", color="red", hint="Stop the robot now (X, Esc)")
        self.stop_button.on_click(self._guard(lambda: station.stop(self.cid)))
        self.status = gui.add_markdown("")
        self.guide = gui.add_markdown("")
        self.add_control(gui)
        with gui.add_folder("Goal"):
            self.pick = gui.add_dropdown("Reachable goals", ("(choose)",), initial_value="(choose)")
            self.pick.on_update(self._guard(self._picked))
            self.goal = gui.add_text("Goal (PDDL)", initial_value=station.session.goal_text)
            gui.add_button("Plan").on_click(self._guard(
                lambda: station.plan(self.cid, self.goal.value)))
            self.goal_message = gui.add_markdown("")
        remote = bool(getattr(station.session, "is_remote", False))
        with gui.add_folder("Execute"):
            self.execute_button = gui.add_button(
                "Approve and execute" if remote else "Execute",
                hint="Send the reviewed plan to the robot side" if remote else None)
            self.execute_button.on_click(self._guard(lambda: station.execute(self.cid)))
            self.mode = gui.add_button_group("Autonomy", ("Shared", "Auto"))
            self.mode.on_click(self._guard_event(
                lambda ev: station.set_mode(self.cid, ev.target.value.lower())))
            gui.add_button("Reset simulation").on_click(
                self._guard(lambda: station.reset(self.cid)))
        with gui.add_folder("Jog (hold)", expand_by_default=False):
            for label, direction in JOG.items():
                button = gui.add_button(label)

                def jog(_ev: Any, d: tuple[int, int, int] = direction) -> None:
                    station.jog(self.cid, d)

                button.on_hold(self._guard_event(jog), callback_hz=10.0)
        self.robot_line = self.link = self.channels = self.replan = None
        self.local_replan: Any = None
        if remote:
            with gui.add_folder("Robot and link"):
                self.robot_line = gui.add_markdown("")
                for label, kind in (("Pause", "pause"), ("Resume", "resume"),
                                    ("Take over", "take_over")):
                    def send(_ev: Any, k: str = kind) -> None:
                        station.remote_command(self.cid, k)

                    gui.add_button(label).on_click(self._guard_event(send))
                self.replan = gui.add_markdown("")
                gui.add_button("Approve motion", hint="Run the motion the robot replanned"
                               ).on_click(self._guard(lambda: station.decide_motion(self.cid,
                                                                                    True)))
                gui.add_button("Reject motion", hint="Refuse it: the run stops").on_click(
                    self._guard(lambda: station.decide_motion(self.cid, False)))
                self.local_replan = gui.add_checkbox("Allow local replanning",
                                                     initial_value=False)
                self.local_replan.on_update(self._guard(self._local_replan_changed))
                self.link = gui.add_markdown("")
                self.channels = gui.add_html("")
        with gui.add_folder("Plan and SCT"):
            self.plan = gui.add_html("")
        with gui.add_folder("Symbolic state"):
            self.facts = gui.add_markdown("")
        with gui.add_folder("Event log"):
            self.log = gui.add_markdown("")
        with gui.add_folder("View", expand_by_default=False):
            self.frames = gui.add_checkbox("Show frames", initial_value=True)
            self.frames.on_update(self._guard(self._frames_changed))
            self.adjust = gui.add_checkbox("Adjust affordances", initial_value=False)
            self.adjust.on_update(self._guard(self._sync_adjusters))
        from costeer.ui.perception_panel import PerceptionPanel

        self.perception = PerceptionPanel(station, client, self._guard)
        with gui.add_folder("Keys", expand_by_default=False):
            gui.add_markdown("\n".join(f"- **{k}**: {v}" for k, v in keys_help()))

    # -- guarded callbacks ------------------------------------------------------------------
    def say(self, text: str) -> None:
        """A message under the goal entry (markdown; ``_md`` escapes what people typed)."""
        self._set(self.goal_message, "goal_message", text)

    def control_changed(self) -> None:
        self._sync_adjusters()

    def _frames_changed(self) -> None:
        """The holder's "Show frames" shows or hides them for everyone; anyone else's box
        springs back (the refusal is said in this panel only)."""
        shown = self.station.overlay.show_frames
        if bool(self.frames.value) == shown:
            return
        try:
            self.station.set_frames_visible(self.cid, bool(self.frames.value))
        finally:
            self.frames.value = self.station.overlay.show_frames

    def _local_replan_changed(self) -> None:
        """The checkbox: only the control holder changes it; anyone else's box goes back."""
        session: Any = self.station.session  # a RemoteSession: only it has the checkbox
        review = session.replan
        if bool(self.local_replan.value) == review.local_replan:
            return
        try:
            self.station.set_local_replan(self.cid, bool(self.local_replan.value))
        finally:
            self.local_replan.value = review.local_replan

    def _picked(self) -> None:
        if self.pick.value != "(choose)":
            self.goal.value = self.pick.value

    # -- affordance adjustment --------------------------------------------------------------
    def _sync_adjusters(self) -> None:
        """Transform controls on the objects, for the control holder with "Adjust" on."""
        for handle in self._adjusters:
            handle.remove()
        self._adjusters = []
        if not (self.adjust.value and self.station.lock.holds(self.cid)):
            return
        world = self.station.session.world
        for inst in world.instances.values():
            if inst.is_robot or inst.pose is None:
                continue
            handle = self.client.scene.add_transform_controls(
                f"/adjust/{inst.name}", scale=0.25, position=tuple(inst.pose.translation_m),
                wxyz=tuple(inst.pose.quat_wxyz), disable_sliders=True)

            def moved(ev: Any, name: str = inst.name) -> None:
                if getattr(ev, "phase", "end") == "end":
                    self._moved(name, ev.target)

            handle.on_update(self._guard_event(moved))
            self._adjusters.append(handle)

    def _moved(self, name: str, handle: Any) -> None:
        try:
            pose = Pose.from_xyz_quat(handle.position, handle.wxyz)
        except ValueError as exc:  # a NaN from the browser: refuse it, keep the old pose
            raise InputError(f"{name}: the dragged pose is not valid ({exc})") from None
        self.station.move_instance(self.cid, name, pose)
        self.say(f"{name} corrected; the next plan uses the new pose.")

    # -- redraw -----------------------------------------------------------------------------
    def set_guide(self, line: str) -> None:
        """The guide line (:mod:`costeer.ui.guide`), redrawn at the scene's rate."""
        self._set(self.guide, "guide", _md(line))

    def refresh(self, view: SessionView) -> None:
        """Redraw what changed since the last call."""
        status = self.refresh_control()
        mode = "**AUTO** (the Automaton steers)" if view.mode == "auto" else "**SHARED**"
        run = "running" if view.running else ("STOPPED" if view.stopped else "idle")
        self._set(self.status, "status", f"Mode: {mode} · {run}"
                  + (f" · state #{view.current}" if view.current is not None else "")
                  + f"  \n{_md(view.message)}")
        self.set_guide(view.guide)
        options = ("(choose)", *view.goals)
        if self._drawn.get("goals") != options:
            self._drawn["goals"] = options
            self.pick.options = options
        self._set(self.plan, "plan", _plan_html(view))
        if view.remote is not None and self.robot_line is not None:
            r = view.remote
            self._set(self.robot_line, "robot", ("" if r.connected else "**") + _md(r.robot)
                      + ("" if r.connected else "**"))
            self._set(self.link, "link", f"{r.link}  \n{r.offered}")
            self._set(self.replan, "replan", "**Replanned motion:** " + "  \n".join(
                _md(line) for line in r.replan) if r.replan else "")
            if self._drawn.get("local_replan") != r.local_replan:  # another holder changed it
                self._drawn["local_replan"] = r.local_replan
                if bool(self.local_replan.value) != r.local_replan:
                    self.local_replan.value = r.local_replan
            self._set(self.channels, "channels", _channels_html(r.channels))
        self._set(self.facts, "facts", "\n".join(f"- `{f}`" for f in view.facts) or "(none)")
        self._set(self.log, "log", "  \n".join(_md(m) for m in view.messages[-12:]))
        shown = self.station.overlay.show_frames
        if self._drawn.get("frames") != shown:  # the holder changed it: every box follows
            self._drawn["frames"] = shown
            if bool(self.frames.value) != shown:
                self.frames.value = shown
        if self._drawn.get("adjust_holder") != status.is_holder:
            self._drawn["adjust_holder"] = status.is_holder
            self._sync_adjusters()


_TABLE_STYLE = ("font-size:11px;border-collapse:collapse;width:100%;line-height:1.25")
_CURRENT_STYLE = "background:#ffe08a;font-weight:bold"


def _channels_html(rows: tuple[tuple[str, str, float, float, int], ...]) -> str:
    """The shapers' per-channel use of the last second as a small table."""
    e = html.escape
    head = "".join(f"<th style='text-align:left'>{h}</th>"
                   for h in ("channel", "from", "kbps", "msg/s", "dropped"))
    body = "".join(f"<tr><td>{e(c)}</td><td>{e(side)}</td><td>{kbps:.1f}</td>"
                   f"<td>{n:.0f}</td><td>{d}</td></tr>" for c, side, kbps, n, d in rows)
    return f"<table style='{_TABLE_STYLE}'><tr>{head}</tr>{body}</table>"


def _plan_html(view: SessionView) -> str:
    """The plan and the SCT as a compact table; the running state highlighted.

    Everything is escaped: goal text comes from people, and viser renders this HTML as is.
    """
    e = html.escape
    out = [f"<div style='font-size:12px'>{e(view.plan_status)}</div>"]
    if view.plan:
        out.append("<ol style='font-size:11px;margin:4px 0 4px 18px;padding:0'>"
                   + "".join(f"<li><code>{e(step)}</code></li>" for step in view.plan)
                   + "</ol>")
    if view.rows:
        head = "".join(f"<th style='text-align:left'>{h}</th>"
                       for h in ("#", "CAT.block", "operation", "constraint"))
        rows = []
        step_of = {step: i + 1 for i, step in enumerate(view.plan)}
        for r in view.rows:
            style = f" style='{_CURRENT_STYLE}'" if r.index == view.current else ""
            mark = "&#9654;" if r.index == view.current else ""
            cat = f"{step_of.get(r.action, '?')}.{r.block}"
            rows.append(f"<tr{style}><td>{mark}{r.index}</td><td>{e(cat)}</td>"
                        f"<td>{e(r.operation)}</td><td>{e(r.constraint)}</td></tr>")
            if r.effect:  # the block's effect, applied when this state is left
                rows.append(f"<tr><td></td><td colspan='3' style='color:#2a7a2a'>"
                            f"&#8627; effect {e(r.effect)}</td></tr>")
        out.append(f"<table style='{_TABLE_STYLE}'><tr>{head}</tr>{''.join(rows)}</table>")
    if view.remote is not None and view.remote.review:
        out.append("<div style='font-size:11px;margin-top:4px'><b>Planned motions (for "
                   "review)</b><br>" + "<br>".join(e(line) for line in view.remote.review)
                   + "</div>")
    return "".join(out)
