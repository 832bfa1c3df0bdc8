"""``costeer processes``: the station's process table, and start/stop/restart through the link.

Listens on the station's LCM network for every host's ``PROCESS_STATUS`` (the robot side's
come through the shaper), prints the table, and with ``--start``/``--stop``/``--restart NAME``
sends the command (repeated until the host's agent reports it done) and prints the table once
the process has reached its new state.
"""

from __future__ import annotations

import time

import click

__all__ = ["command"]

_SETTLED = {"start": ("RUNNING",), "restart": ("RUNNING",),
            "stop": ("STOPPED", "EXITED", "FATAL")}


@click.command(name="processes")
@click.option("--lcm", "lcm_url", default=None,
              help="The station side's LCM URL (default udpm://239.255.76.68:7668?ttl=0...).")
@click.option("--listen", "listen_s", type=float, default=3.0, show_default=True,
              help="Listen this long for the hosts' lists before printing [s].")
@click.option("--start", "start_name", default=None,
              help="Start SIDE/HOST/NAME (or a unique NAME).")
@click.option("--stop", "stop_name", default=None, help="Stop SIDE/HOST/NAME.")
@click.option("--restart", "restart_name", default=None, help="Restart SIDE/HOST/NAME.")
@click.option("--timeout", "timeout_s", type=float, default=30.0, show_default=True,
              help="Give a command up after this long [s].")
@click.option("--json", "as_json", is_flag=True, help="Print the table as JSON.")
def command(lcm_url: str | None, listen_s: float, start_name: str | None,
            stop_name: str | None, restart_name: str | None, timeout_s: float,
            as_json: bool) -> int:
    """Show every host's processes; start, stop or restart one through the link."""
    import json

    from costeer.comms import DEFAULT_LCM_URLS
    from costeer.errors import InputError
    from costeer.remote.bus import Bus
    from costeer.remote.procview import ProcessView

    asked = [(a, n) for a, n in (("start", start_name), ("stop", stop_name),
                                 ("restart", restart_name)) if n]
    if len(asked) > 1:
        raise click.UsageError("give one of --start, --stop, --restart")
    view = ProcessView(Bus(lcm_url or DEFAULT_LCM_URLS["station"]))
    t0 = time.monotonic()
    while time.monotonic() - t0 < listen_s:
        view.bus.poll(0.05)
    if not view.hosts:
        raise InputError(f"no host's process list heard in {listen_s:g} s (no agent, or the "
                         "link is down)")
    code = 0
    if asked:
        action, name = asked[0]
        side, host, target = view.find(name)
        cid = view.command(side, host, target, action)
        t0 = time.monotonic()
        while view.outcome(cid) is None and time.monotonic() - t0 < timeout_s:
            view.bus.poll(0.05)
            view.pump()
        outcome = view.outcome(cid)
        if outcome is None:
            click.echo(f"costeer: error: {action} {name}: no answer in {timeout_s:g} s",
                       err=True)
            return 4
        if outcome:
            click.echo(f"costeer: error: {action} {name}: {outcome}", err=True)
            code = 4
        else:
            want = _SETTLED[action]
            while time.monotonic() - t0 < timeout_s:
                view.bus.poll(0.05)
                rows = [r for r in view.rows() if r[:2] == (side, host)
                        and (r[2] == target or r[2].split(":")[0] == target)]
                if rows and all(r[3] in want for r in rows):
                    break
    rows = view.rows()
    if as_json:
        click.echo(json.dumps([dict(zip(("side", "host", "name", "state", "description"), r,
                                        strict=True)) for r in rows]))
    else:
        for r in rows:
            click.echo(f"{r[0]:8} {r[1]:14} {r[2]:24} {r[3]:10} {r[4]}")
    return code
