"""What the panels show: a frozen snapshot of a session, built under its lock.

Panels and the 3-D overlay never reach into the session's live objects; they render a
:class:`SessionView`. Its ``version`` tells a panel whether anything changed since it last
drew, so panels redraw only on change.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from costeer.sct import SCT, SCTState
from costeer.sct.export import constraint_text, transition_text
from costeer.ui.guide import guide

if TYPE_CHECKING:
    from costeer.ui.session import Session

__all__ = ["RemoteView", "SCTRow", "SessionView", "current_state", "guide_line", "make_view"]


@dataclass(frozen=True)
class SCTRow:
    """One SCT state as a table row."""

    index: int
    action: str
    """The grounded CAT, e.g. ``_microwave.open(lab_microwave, edan_arm)``."""
    block: str
    operation: str
    constraint: str
    transition: str
    effect: str
    """The block's effect applied when this state is left (empty if none)."""


@dataclass(frozen=True)
class SessionView:
    """A snapshot of a session for drawing."""

    version: int
    message: str
    messages: tuple[str, ...]
    goal_text: str
    goals: tuple[str, ...]
    plan: tuple[str, ...]
    """The grounded CATs of the current plan (or of the running SCT)."""
    plan_status: str
    rows: tuple[SCTRow, ...]
    current: int | None
    """Index of the SCT state being executed, None when not running."""
    state: SCTState | None
    """The SCT state being executed."""
    running: bool
    mode: str
    """Who steers now: ``shared`` or ``auto``."""
    selected_mode: str
    facts: tuple[str, ...]
    stopped: bool
    """The Stop relay is open."""
    guide: str = ""
    """What the running state asks of the person (:mod:`costeer.ui.guide`); empty when idle."""
    remote: RemoteView | None = None
    """The link and the robot side, for a station over LCM (None: the embedded station)."""


@dataclass(frozen=True)
class RemoteView:
    """What a station over the link shows besides the embedded panels."""

    connected: bool
    """Robot state or heartbeat arrived within the last few seconds."""
    robot: str
    """The robot side's SCT status line (phase, state, level, holding)."""
    link: str
    """The link as the shapers measure it: band, latency, rates (markdown)."""
    channels: tuple[tuple[str, str, float, float, int], ...]
    """Per channel of the last second: (channel, direction, kbps on the link, msgs/s, dropped)."""
    offered: str
    """The autonomy level the link supports and why."""
    review: tuple[str, ...]
    """The planned motions for review, one line per SCT state (empty before the check)."""
    approved: bool
    """The current plan was approved and sent."""
    replan: tuple[str, ...] = ()
    """The replanned motion the robot holds for (its review line, the answer); empty: none."""
    replan_path_m: tuple[tuple[float, float, float], ...] = ()
    """That motion's commanded link positions in the world [m], for the 3-D view."""
    local_replan: bool = False
    """The robot side may replan motions without asking."""


def _rows(sct: SCT) -> tuple[SCTRow, ...]:
    out = []
    for s in sct.states:
        out.append(SCTRow(s.index, s.grounded_action, s.block, s.operation,
                          constraint_text(s.constraint), transition_text(s.transition),
                          " ".join(str(lit) for lit in s.block_effect)))
    return tuple(out)


def current_state(session: Session) -> SCTState | None:
    """The state the executor is in (the session says which), None when idle."""
    sct, index = session.running_sct(), session.current_index()
    if sct is None or index is None:
        return None
    return sct.states[index] if 0 <= index < len(sct.states) else None


def guide_line(session: Session) -> str:
    """The guide line for the running state (:mod:`costeer.ui.guide`), empty when idle.

    Cheap: the viewer redraws it with every scene update, faster than the other panels, so a
    person steering by it sees where the hand is now.
    """
    src = session.source
    obs = src.observation
    if obs is None or not session.running:
        return ""
    return guide(obs, src.T_w_entry_measured).text()


def make_view(session: Session) -> SessionView:
    running = session.running
    sct: SCT | None = None
    plan: tuple[str, ...] = ()
    status = "no plan yet"
    if running and session.running_sct() is not None:
        sct = session.running_sct()
        plan = tuple(str(s) for s in sct.plan)
        status = f"executing {session.goal_text}"
    elif session.task is not None:
        res = session.task.result
        if res.found and session.task.sct is not None:
            sct = session.task.sct
            plan = tuple(str(s) for s in res.steps)
            status = (f"plan for {session.goal_text}: {len(plan)} CATs, "
                      f"{len(sct.states)} states")
            if not plan:
                status = f"{session.goal_text} already holds: nothing to do"
        else:
            status = f"no plan for {session.goal_text}: {res.reason}"
    state = current_state(session)
    return SessionView(
        version=session.version, message=session.message,
        messages=tuple(session.messages), goal_text=session.goal_text,
        goals=tuple(g.text for g in session.goals), plan=plan, plan_status=status,
        rows=_rows(sct) if sct is not None else (), current=state.index if state else None,
        state=state, running=running, mode=session.active_mode(),
        selected_mode=session.mode, facts=tuple(session.state.sorted_facts()),
        stopped=session.stopped, guide=guide_line(session),
        remote=session.remote_view() if hasattr(session, "remote_view") else None)
