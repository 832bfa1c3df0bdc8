"""``costeer shaper --side robot|station``: one endpoint of the network shaper.

Run one per side. It subscribes to the channels its side publishes (per the configuration
file), sends them over UDP to ``--peer`` within the detected band's rate, and republishes
what the far endpoint sends on its own side's LCM network.
"""

from __future__ import annotations

import time

import click

__all__ = ["command"]

_PORTS = {"robot": (17001, 17100), "station": (17002, 17200)}  # (listen, the link's side)


@click.command(name="shaper")
@click.option("--side", type=click.Choice(["robot", "station"]), required=True,
              help="Which LCM network this endpoint serves.")
@click.option("--config", "config_path", type=click.Path(dir_okay=False), default=None,
              help="Shaper configuration (YAML); default: library/remote/shaper.yaml.")
@click.option("--lcm", "lcm_url", default=None,
              help="This side's LCM URL (default: the side's own multicast group and port).")
@click.option("--listen", default=None,
              help="UDP address to receive on (default 127.0.0.1:17001 robot, :17002 station).")
@click.option("--peer", default=None,
              help="Where to send: the link's side or the far endpoint (default "
                   "127.0.0.1:17100 robot, :17200 station, as costeer link's defaults).")
@click.option("--rate-bps", type=float, default=None,
              help="Send at this fixed rate instead of detecting the band.")
@click.option("--clock-offset-s", type=float, default=0.0, show_default=True,
              help="Run this side's clock off by this much (to test the offset estimate).")
@click.option("--unshaped", is_flag=True,
              help="A plain bridge for comparison: every configured channel sent as it comes "
                   "(no decimation, coding, FEC or pacing).")
@click.option("--trace", "trace_path", type=click.Path(dir_okay=False), default=None,
              help="Write one JSON line per message sent or received (where its time went).")
@click.option("--duration", "duration_s", type=float, default=None,
              help="Run this long, then exit [s] (default: until Ctrl-C).")
@click.option("--quiet", is_flag=True, help="No live status line.")
def command(side: str, config_path: str | None, lcm_url: str | None, listen: str | None,
            peer: str | None, rate_bps: float | None, clock_offset_s: float, unshaped: bool,
            trace_path: str | None, duration_s: float | None, quiet: bool) -> int:
    """Bridge this side's LCM network to the far shaper endpoint over a restricted link."""
    from costeer.comms import DEFAULT_LCM_URLS
    from costeer.comms.link import parse_address
    from costeer.comms.shaper import ShaperEndpoint, default_shaper_config, load_shaper_config
    from costeer.comms.shaper.trace import MessageTrace

    config = load_shaper_config(config_path or default_shaper_config())
    if unshaped:
        config, rate_bps = config.unshaped(), 1e9
    listen_port, link_port = _PORTS[side]
    endpoint = ShaperEndpoint(
        config, side, lcm_url or DEFAULT_LCM_URLS[side],
        parse_address(listen or f"127.0.0.1:{listen_port}", "--listen"),
        parse_address(peer or f"127.0.0.1:{link_port}", "--peer"),
        clock_offset_s=clock_offset_s, rate_bps=rate_bps,
        trace=MessageTrace(open(trace_path, "w", encoding="utf-8")) if trace_path else None)
    host, port = endpoint.address
    click.echo(f"shaper {side}: {len(config.outgoing(side))} channels out, listening on "
               f"{host}:{port}, sending to {endpoint.peer[0]}:{endpoint.peer[1]}")
    t_end = None if duration_s is None else time.monotonic() + duration_s
    with endpoint:
        try:
            _watch(endpoint, t_end, quiet)
        except KeyboardInterrupt:
            pass
    return 0


def _watch(endpoint: object, t_end: float | None, quiet: bool) -> None:
    from rich.live import Live
    from rich.markup import escape

    def line() -> str:
        s = getattr(endpoint, "last_stats", None)
        if s is None:
            return "waiting for the first second of statistics"
        return escape(f"[{s.band}] pacing {s.target_bps / 1e3:.0f} kbps, sent "
                      f"{s.sent_bps / 1e3:.1f} kbps, received {s.received_bps / 1e3:.1f} kbps, "
                      f"latency {s.latency_s * 1e3:.0f} ms, peer clock {s.clock_offset_s:+.3f} s")

    if quiet:
        while t_end is None or time.monotonic() < t_end:
            time.sleep(0.2)
        return
    with Live(line(), refresh_per_second=2) as live:
        while t_end is None or time.monotonic() < t_end:
            time.sleep(0.5)
            live.update(line())
