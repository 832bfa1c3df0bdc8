"""``costeer link``: an emulated restricted link between two UDP sides (userspace, no netem).

Side A sends to ``--a``, side B to ``--b``; each direction gets the rate, delay, jitter, loss
and queue given here, or the settings of a band (``--band``) or of a schedule file
(``--schedule``). ``--control`` accepts JSON datagrams that change the link while it runs, e.g.
``{"rate_bps": 100000, "delay_s": 0.5}`` (optionally with ``"direction": "a_to_b"``).
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

import click

if TYPE_CHECKING:
    from costeer.comms.link import LinkEmulator

__all__ = ["command"]


@click.command(name="link")
@click.option("--a", "a_listen", default="127.0.0.1:17100", show_default=True,
              help="Address side A sends to.")
@click.option("--b", "b_listen", default="127.0.0.1:17200", show_default=True,
              help="Address side B sends to.")
@click.option("--a-peer", default=None,
              help="Where side A listens (default: learned from A's last datagram).")
@click.option("--b-peer", default=None,
              help="Where side B listens (default: learned from B's last datagram).")
@click.option("--band", default=None,
              help="Start with a named band: 1mbps-50ms or 100kbps-500ms.")
@click.option("--rate-bps", type=float, default=None, help="Throughput [bit/s] (wire bytes).")
@click.option("--delay-s", type=float, default=None, help="One-way delay [s].")
@click.option("--jitter-s", type=float, default=None, help="Delay standard deviation [s].")
@click.option("--loss", type=float, default=None, help="Packet loss probability, 0..1.")
@click.option("--queue-bytes", type=int, default=None,
              help="Router queue [bytes] (default: 1 s at the rate).")
@click.option("--schedule", "schedule_path", type=click.Path(dir_okay=False), default=None,
              help="Band schedule (YAML) applied from the start.")
@click.option("--control", default=None,
              help="Address of a control socket taking JSON setting changes.")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Seed of the loss and jitter draws.")
@click.option("--duration", "duration_s", type=float, default=None,
              help="Relay this long, then exit [s] (default: until Ctrl-C).")
@click.option("--quiet", is_flag=True, help="No live status line.")
def command(a_listen: str, b_listen: str, a_peer: str | None, b_peer: str | None,
            band: str | None, rate_bps: float | None, delay_s: float | None,
            jitter_s: float | None, loss: float | None, queue_bytes: int | None,
            schedule_path: str | None, control: str | None, seed: int,
            duration_s: float | None, quiet: bool) -> int:
    """Relay UDP between two sides as a restricted link would."""
    from costeer.comms.link import DRC_BANDS, LinkEmulator, LinkParams, parse_address
    from costeer.comms.link.schedule import load_schedule
    from costeer.errors import InputError, format_choices

    settings: dict[str, float | int] = {}
    if band is not None:
        if band not in DRC_BANDS:
            raise InputError(f"--band: unknown band {band!r}; "
                             + format_choices(band, DRC_BANDS, "bands"))
        settings.update(DRC_BANDS[band])
    given = {"rate_bps": rate_bps, "delay_s": delay_s, "jitter_s": jitter_s, "loss": loss,
             "queue_bytes": queue_bytes}
    settings.update({k: v for k, v in given.items() if v is not None})
    params = LinkParams().with_changes(settings, "link")
    schedule = load_schedule(schedule_path) if schedule_path else None
    link = LinkEmulator(
        parse_address(a_listen, "--a"), parse_address(b_listen, "--b"),
        a_peer=parse_address(a_peer, "--a-peer") if a_peer else None,
        b_peer=parse_address(b_peer, "--b-peer") if b_peer else None,
        a_to_b=params, b_to_a=params, seed=seed, schedule=schedule,
        control=parse_address(control, "--control") if control else None)
    addrs = link.addresses
    click.echo(f"link: A -> {addrs['a'][0]}:{addrs['a'][1]}, B -> {addrs['b'][0]}:{addrs['b'][1]}"
               + (f", control {addrs['control'][0]}:{addrs['control'][1]}" if control else ""))
    t_end = None if duration_s is None else time.monotonic() + duration_s
    with link:
        try:
            _watch(link, t_end, quiet)
        except KeyboardInterrupt:
            pass
    return 0


def _watch(link: LinkEmulator, t_end: float | None, quiet: bool) -> None:
    from rich.live import Live
    from rich.markup import escape

    def line() -> str:
        parts = []
        for name, c in link.counters().items():
            p = link.directions[name].params
            rate = "unlimited" if p.rate_bps is None else f"{p.rate_bps / 1e3:.0f} kbps"
            parts.append(f"{name}: {rate} {p.delay_s * 1e3:.0f} ms, {c.delivered} delivered, "
                         f"{c.queue_drops} dropped, {c.lost} lost")
        return escape(f"[{link.band}] " + " | ".join(parts))

    if quiet:
        while t_end is None or time.monotonic() < t_end:
            time.sleep(0.2)
        return
    with Live(line(), refresh_per_second=2, transient=False) as live:
        while t_end is None or time.monotonic() < t_end:
            time.sleep(0.5)
            live.update(line())
