"""``costeer replay``: play a recorded run (LCM logs from ``costeer record``) onto a station's
LCM network, so that a station there shows it, at real or a chosen speed."""

from __future__ import annotations

import click

__all__ = ["command"]


@click.command(name="replay")
@click.argument("logs", metavar="LOG...", nargs=-1, required=True,
                type=click.Path(dir_okay=False))
@click.option("--lcm", "lcm_url", default=None,
              help="Play onto this LCM URL (default: the station side's network).")
@click.option("--speed", type=float, default=1.0, show_default=True,
              help="1: real time, 2: twice as fast, 0: as fast as possible.")
@click.option("--start", "start_s", type=float, default=0.0, show_default=True,
              help="Skip the first seconds of the recording [s].")
@click.option("--channel", "channels", default=None,
              help="Regex of the channels to play (default: those the robot side publishes).")
@click.option("--all-channels", is_flag=True,
              help="Play every channel, the station's commands too (never onto a live robot).")
@click.option("--quiet", is_flag=True, help="No progress line.")
def command(logs: tuple[str, ...], lcm_url: str | None, speed: float, start_s: float,
            channels: str | None, all_channels: bool, quiet: bool) -> int:
    """Play recorded LCM logs back onto the station's network."""
    import json

    from costeer.comms import DEFAULT_LCM_URLS
    from costeer.remote.replay import replay

    if all_channels and channels is not None:
        raise click.UsageError("give --channel or --all-channels, not both")
    shown = {"t": 0.0}

    def progress(utime: int, _channel: str) -> None:
        if not quiet and utime / 1e6 - shown["t"] >= 1.0:
            click.echo(f"replay: {utime / 1e6:.1f}", err=True)
            shown["t"] = utime / 1e6

    report = replay(list(logs), lcm_url or DEFAULT_LCM_URLS["station"], speed=speed,
                    channels=".*" if all_channels else channels, start_s=start_s,
                    on_event=progress)
    click.echo(json.dumps({"events": report.events, "skipped": report.skipped,
                           "log_span_s": round(report.log_span_s, 3),
                           "wall_s": round(report.wall_s, 3)}))
    return 0
