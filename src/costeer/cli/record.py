"""``costeer record``: record every channel of one side's LCM network (the wheel's lcm-logger).

Runs the ``lcm`` wheel's ``lcm-logger`` in place of this process (so a supervisor's signals
reach it): every channel, flushed to disk every 100 ms, never overwriting a recording (a
restarted recorder writes ``FILE.00``, ``FILE.01``, ...). ``costeer replay`` plays it back.
"""

from __future__ import annotations

import click

__all__ = ["command"]


@click.command(name="record")
@click.option("--side", type=click.Choice(["robot", "station"]), default="robot",
              show_default=True, help="Whose LCM network to record (its default URL).")
@click.option("--lcm", "lcm_url", default=None, help="Record this LCM URL instead.")
@click.option("--out", "out_path", type=click.Path(dir_okay=False), required=True,
              help="The LCM log file (a suffix is added when it exists).")
@click.option("--flush-ms", type=int, default=100, show_default=True,
              help="Write to disk at least this often [ms].")
def command(side: str, lcm_url: str | None, out_path: str, flush_ms: int) -> int:
    """Record one side's LCM traffic to an LCM log file."""
    import os
    from pathlib import Path

    import lcm

    from costeer.comms import DEFAULT_LCM_URLS
    from costeer.errors import InputError

    logger = Path(lcm.LCM_BIN_DIR) / "lcm-logger"
    if not logger.is_file():
        raise InputError("lcm-logger is not in the lcm wheel (lcm >= 1.5 ships it)")
    out = Path(out_path)
    if not out.parent.is_dir():
        raise InputError(f"--out {out_path}: no such folder {out.parent}")
    os.execv(str(logger), [str(logger), "--quiet", "--increment",
                           f"--flush-interval={max(1, flush_ms)}",
                           f"--lcm-url={lcm_url or DEFAULT_LCM_URLS[side]}", str(out)])
    return 0  # pragma: no cover (execv does not return)
