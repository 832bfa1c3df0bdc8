"""One browser's panel at the humanoid station: Stop, control, the walking goal, Plan /
Approve / Cancel, the planned steps, the event log; and, for the control holder, the goal's
transform control on the floor (drag it: the footsteps replan as it moves).

Every callback is guarded (:class:`~costeer.ui.panel_base.StationPanel`): a refused action or
a bad goal shows a message in this panel only. What a panel may do is decided by the station.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

import numpy as np

from costeer.ui.humanoid.drawing import yaw_quat
from costeer.ui.humanoid.session import WalkView
from costeer.ui.panel_base import StationPanel
from costeer.ui.panel_base import md as _md

if TYPE_CHECKING:
    from costeer.ui.humanoid.station import HumanoidStation

__all__ = ["HumanoidPanel"]

GOAL_NODE = "/drag_goal"
PREVIEW_PERIOD_S = 0.1
"""While the goal is dragged, replan at most this often [s] (and at the drag's end)."""


class HumanoidPanel(StationPanel):
    """The GUI of one connected browser."""

    station: HumanoidStation
    holder_text = "You **hold control**: drag the green goal on the floor."

    def __init__(self, station: HumanoidStation, client: Any):
        super().__init__(station, client)
        self._handle: Any = None
        self._last_preview = 0.0
        gui = client.gui
        gui.add_button("STOP", color="red", hint="Stop walking at the next stand").on_click(
            self._guard(lambda: station.stop(self.cid)))
        self.status = gui.add_markdown("")
        self.add_control(gui)
        with gui.add_folder("Walking goal"):
            x, y, yaw = station.session.goal
            self.x = gui.add_number("x [m]", x, step=0.05)
            self.y = gui.add_number("y [m]", y, step=0.05)
            self.yaw = gui.add_number("yaw [rad]", yaw, step=0.05)
            gui.add_button("Plan").on_click(self._guard(self.plan))
            gui.add_button("Approve").on_click(self._guard(self.approve))
            gui.add_button("Cancel").on_click(self._guard(self.cancel))
            gui.add_button("Reset simulation").on_click(
                self._guard(lambda: station.reset(self.cid)))
            self.message = gui.add_markdown("")
        with gui.add_folder("Footsteps"):
            self.steps = gui.add_markdown("")
        with gui.add_folder("Event log"):
            self.log = gui.add_markdown("")

    # -- guarded callbacks ------------------------------------------------------------------
    def say(self, text: str) -> None:
        self._set(self.message, "message", text)

    def control_changed(self) -> None:
        self._sync_goal_control()

    # -- the walking goal -------------------------------------------------------------------
    def plan(self) -> None:
        """Plan to the goal in the number fields (Plan button)."""
        plan = self.station.set_goal(self.cid, float(self.x.value), float(self.y.value),
                                     float(self.yaw.value))
        self._move_handle()
        self.say(f"Planned: {plan.n_steps} steps." if plan.reached else
                 f"**No plan:** the closest ends {plan.position_error_m:.2f} m from the goal.")

    def approve(self) -> None:
        self.station.approve(self.cid)
        self.say("Approved: the robot walks.")

    def cancel(self) -> None:
        self.station.cancel(self.cid)
        self.say("Cancelled.")

    def dragged(self, position: Any, wxyz: Any, final: bool = True) -> None:
        """The goal's transform control moved: replan (throttled while dragging)."""
        now = time.perf_counter()
        if not final and now - self._last_preview < PREVIEW_PERIOD_S:
            return
        self._last_preview = now
        w, _, _, z = (float(v) for v in wxyz)
        yaw = 2.0 * float(np.arctan2(z, w))
        plan = self.station.set_goal(self.cid, float(position[0]), float(position[1]), yaw)
        self.x.value, self.y.value = round(float(position[0]), 3), round(float(position[1]), 3)
        self.yaw.value = round(self.station.session.goal[2], 3)
        self.say(f"Preview: {plan.n_steps} steps." if plan.reached else
                 f"**No plan:** the closest ends {plan.position_error_m:.2f} m from the goal.")

    def _sync_goal_control(self) -> None:
        """The goal's transform control, for the control holder only (on the floor: X, Y and
        the heading)."""
        holds = self.station.lock.holds(self.cid)
        if holds == (self._handle is not None):
            return
        if not holds:
            self._handle.remove()
            self._handle = None
            return
        x, y, yaw = self.station.session.goal
        handle = self.client.scene.add_transform_controls(
            GOAL_NODE, scale=0.5, active_axes=(True, True, False), disable_sliders=True,
            rotation_limits=((0.0, 0.0), (0.0, 0.0), (-1000.0, 1000.0)),
            position=(x, y, 0.02), wxyz=yaw_quat(yaw))

        def moved(ev: Any) -> None:
            phase = getattr(ev, "phase", "end")
            if phase != "start":
                self.dragged(ev.target.position, ev.target.wxyz, final=phase == "end")

        handle.on_update(lambda ev: self._guard(lambda: moved(ev))(None))
        self._handle = handle

    def _move_handle(self) -> None:
        if self._handle is not None:
            x, y, yaw = self.station.session.goal
            self._handle.position = (x, y, 0.02)
            self._handle.wxyz = yaw_quat(yaw)

    # -- redraw -----------------------------------------------------------------------------
    def refresh(self, view: WalkView) -> None:
        """Redraw what changed since the last call."""
        status = self.refresh_control()
        run = ("**walking**" if view.walking else ("**FALLEN**" if view.fell else "standing"))
        self._set(self.status, "status", f"Humanoid ({_md(self.station.session.terrain_name)})"
                  f" · {run}  \n{_md(view.message)}")
        self._set(self.steps, "steps", _steps_text(view))
        self._set(self.log, "log", "  \n".join(_md(m) for m in view.messages[-10:]))
        if self._drawn.get("holder") != status.is_holder:
            self._drawn["holder"] = status.is_holder
            self._sync_goal_control()


def _steps_text(view: WalkView) -> str:
    plan = view.plan
    if plan is None:
        return f"{view.walked_steps} steps walked." if view.walked_steps else "no plan yet"
    head = (f"**{plan.n_steps} steps** ({view.plan_ms:.0f} ms)" if plan.reached else
            f"**does not reach** (closest {plan.position_error_m:.2f} m off)")
    rows = [f"{i + 1}. {s.foot}: ({s.x_m:.2f}, {s.y_m:.2f}, {s.z_m:.2f}) m, "
            f"{s.yaw_rad:.2f} rad" for i, s in enumerate(plan.steps)]
    walked = f"  \nwalked {view.walked_steps}" if view.walking else ""
    return head + walked + "\n\n" + "\n".join(rows)
