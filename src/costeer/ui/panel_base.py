"""What every station's browser panel shares: guarded callbacks, the Control folder, redraws
only on change, markdown that shows people's text literally.

:class:`~costeer.ui.panels.ClientPanel` (the arms) and
:class:`~costeer.ui.humanoid.panel.HumanoidPanel` build their own folders around this. A
guarded callback never lets an error reach viser's loop: a refused action or bad input is
said in that browser's panel (:meth:`StationPanel.say`), a bug too, and the event log keeps it.
"""

from __future__ import annotations

import functools
import html
from collections.abc import Callable
from typing import Any

from costeer.errors import CosteerError

__all__ = ["StationPanel", "md"]


def md(text: str) -> str:
    """Text shown literally in markdown: HTML escaped, markdown punctuation backslashed."""
    out = html.escape(text, quote=False)
    for ch in "\\`*_[]#|~":
        out = out.replace(ch, "\\" + ch)
    return out


class StationPanel:
    """The shared part of one browser's panel at a station (see the module docstring)."""

    holder_text = "You **hold control**."
    """What the control line says to the holder (each station says what holding lets one do)."""

    def __init__(self, station: Any, client: Any):
        self.station = station
        self.client = client
        self.cid: int = client.client_id
        self._drawn: dict[str, Any] = {}

    def add_control(self, gui: Any) -> None:
        """The Control folder: the access token (when one is required), Unlock, Take and
        Release control, and the line saying who holds it."""
        with gui.add_folder("Control"):
            self.token = None
            if self.station.lock.token_required:
                self.token = gui.add_text("Access token", initial_value="")
                gui.add_button("Unlock").on_click(self._guard(self._unlock))
            gui.add_button("Take control").on_click(self._guard(self._take))
            gui.add_button("Release control").on_click(self._guard(self._release))
            self.control = gui.add_markdown("")

    def say(self, text: str) -> None:
        """A message in this panel (markdown; :func:`md` escapes what people typed)."""
        raise NotImplementedError

    def control_changed(self) -> None:
        """This browser took or released control (show or hide what only the holder gets)."""

    # -- guarded callbacks ------------------------------------------------------------------
    def _guard(self, fn: Callable[[], Any]) -> Callable[[Any], None]:
        @functools.wraps(fn)
        def run(_event: Any = None) -> None:
            self._call(fn)
        return run

    def _guard_event(self, fn: Callable[[Any], Any]) -> Callable[[Any], None]:
        def run(event: Any) -> None:
            self._call(lambda: fn(event))
        return run

    def _call(self, fn: Callable[[], Any]) -> None:
        try:
            fn()
        except CosteerError as exc:
            self.say(f"**Error:** {md(str(exc))}")
        except Exception as exc:  # a bug: show it, keep serving
            self.say(f"**Internal error:** {type(exc).__name__}: {md(str(exc))}")
            self.station.session.note(f"internal error in a panel: {type(exc).__name__}: {exc}")

    def _unlock(self) -> None:
        assert self.token is not None
        if self.station.lock.authorise(self.cid, self.token.value.strip()):
            self.say("Token accepted: you may take control.")
        else:
            self.say("**Error:** wrong access token")

    def _take(self) -> None:
        self.station.take(self.cid)
        self.control_changed()

    def _release(self) -> None:
        self.station.release(self.cid)
        self.control_changed()

    # -- redraw -----------------------------------------------------------------------------
    def _set(self, handle: Any, key: str, content: str) -> None:
        if self._drawn.get(key) != content:
            self._drawn[key] = content
            handle.content = content

    def refresh_control(self) -> Any:
        """Redraw the control line; returns the lock's status for this browser."""
        status = self.station.lock.status(self.cid)
        if status.is_holder:
            control = self.holder_text
        elif status.holder is not None:
            control = f"Client {status.holder} holds control; you are watching."
        else:
            control = "Nobody holds control."
        if not status.authorised:
            control += "  \nEnter the access token to take control or press Stop."
        self._set(self.control, "control", control)
        return status
