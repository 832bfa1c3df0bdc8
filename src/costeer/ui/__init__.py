"""The operator station: a browser UI (viser) for planning, watching and steering.

- :class:`Session` (``session``): world model, plan, SCT, the MuJoCo simulation and the real
  executor in a background thread at real time; the browser only sends commands and events.
- :class:`OperatorStation` (``app``): the viser server, one panel and one input shim per
  browser, the control lock and access token.
- :func:`reachable_goals` (``goals``): the goal pick list, planned for real.
- :func:`input_to_command` (``input``): keyboard / gamepad / jog state to the executor's
  normalised 3-D command.

viser, MuJoCo and the executor are imported when a station or a session is created.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from costeer.ui.control import ControlLock, ControlStatus, new_token
from costeer.ui.goals import GoalChoice, candidate_goals, reachable_goals
from costeer.ui.input import KEYS, InputSample, input_to_command, parse_input

if TYPE_CHECKING:
    from costeer.ui.app import OperatorStation
    from costeer.ui.session import Session

__all__ = [
    "KEYS",
    "ControlLock",
    "ControlStatus",
    "GoalChoice",
    "InputSample",
    "OperatorStation",
    "Session",
    "candidate_goals",
    "input_to_command",
    "new_token",
    "parse_input",
    "reachable_goals",
]


def __getattr__(name: str) -> Any:
    if name == "OperatorStation":
        from costeer.ui.app import OperatorStation

        return OperatorStation
    if name == "Session":
        from costeer.ui.session import Session

        return Session
    raise AttributeError(f"module 'costeer.ui' has no attribute {name!r}")
