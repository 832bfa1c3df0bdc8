"""The keyboard/gamepad shim: install ``shim.js`` in a browser and read what it reports.

viser has no keyboard or gamepad events. The smallest robust addition found: a hidden text
field in each client's panel, and a script (sent with viser's ``RunJavascriptMessage``) that
writes the held keys and gamepad state into that field through viser's own websocket. So the
input arrives as an ordinary GUI update from a known client -- no second port, no second
connection to secure -- and the control lock and access token apply to it like to any button.
The script relies on ``window.__viserMutable.sendMessage`` (viser's client exposes it for
end-to-end tests); the browser tests fail if a viser upgrade removes it.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from importlib import resources
from typing import Any

from costeer.ui.input import KEYS, InputSample, parse_input

__all__ = ["install_shim", "shim_source"]


def shim_source(field_uuid: str) -> str:
    """The script, configured with the hidden field's id and the keys it should capture."""
    text = resources.files("costeer.ui").joinpath("shim.js").read_text(encoding="utf-8")
    config = json.dumps({"uuid": field_uuid, "keys": sorted(KEYS)})
    return text.replace("__COSTEER_CONFIG__", config)


def install_shim(client: Any, on_input: Callable[[InputSample], None]) -> Any:
    """Add the hidden field to ``client``'s panel, send the script; returns the field handle.

    ``on_input`` gets every parsed sample (junk is dropped, never raised).
    """
    from viser._messages import RunJavascriptMessage

    field = client.gui.add_text("costeer-input", initial_value="", visible=False)
    last_seq = [-1]

    @field.on_update
    def _(_event: Any) -> None:
        try:
            payload = json.loads(field.value)
        except (TypeError, ValueError):
            return
        if not isinstance(payload, dict):
            return
        sample = parse_input(payload)
        if sample.seq and sample.seq <= last_seq[0]:
            return  # out of order: keep the newest
        last_seq[0] = sample.seq
        on_input(sample)

    # viser has no public per-client "run this script"; its GUI API sends this message type
    # the same way for plotly.js.
    client._websock_connection.queue_message(
        RunJavascriptMessage(source=shim_source(field._impl.uuid)))
    return field
