"""``costeer launch``: start and supervise a deployment's processes with supervisord.

For each selected (side, host) of the deployment file it writes a supervisord configuration
(the host's processes plus its process agent), runs supervisord in the foreground and prints
each process's state changes. Ctrl-C (or SIGTERM) stops every supervisord, which stops its
processes with SIGTERM (then SIGKILL after the process's ``stop_s``).
"""

from __future__ import annotations

import time

import click

__all__ = ["command"]


@click.command(name="launch")
@click.argument("deployment_path", metavar="DEPLOYMENT", type=click.Path(dir_okay=False))
@click.option("--side", type=click.Choice(["robot", "station"]), default=None,
              help="Only this side's processes (default: every side in the file).")
@click.option("--host", "hosts", multiple=True,
              help="Only this host's processes (repeatable; default: every host of the side).")
@click.option("--run-dir", type=click.Path(file_okay=False), default=None,
              help="Where supervisord's files and the logs go (default: the file's run_dir).")
@click.option("--duration", "duration_s", type=float, default=None,
              help="Stop everything after this long [s] (default: until Ctrl-C).")
@click.option("--quiet", is_flag=True, help="Do not print the processes' state changes.")
def command(deployment_path: str, side: str | None, hosts: tuple[str, ...],
            run_dir: str | None, duration_s: float | None, quiet: bool) -> int:
    """Start a deployment's processes under supervisord and follow their states."""
    from dataclasses import replace
    from pathlib import Path

    from costeer.errors import InputError, format_choices
    from costeer.remote.deployment import load_deployment
    from costeer.remote.supervisord import plan_host, rpc, start, wait_ready, write_config

    deployment = load_deployment(deployment_path)
    if run_dir is not None:
        deployment = replace(deployment, run_dir=Path(run_dir))
    sides = [side] if side else list(deployment.sides)
    runs = []
    for name in sides:
        spec = deployment.side(name)
        known = spec.hosts()
        for host in hosts:
            if host not in known and not side:
                continue
            if host not in known:
                raise InputError(f"side {name} has no host {host!r}; "
                                 + format_choices(host, known, "hosts"))
        runs += [plan_host(deployment, name, h) for h in known if not hosts or h in hosts]
    if not runs:
        raise InputError("nothing to launch: no process on the chosen side and hosts")
    procs = []
    try:
        for run in runs:
            write_config(deployment, run)
            procs.append((run, start(run)))
            wait_ready(run, procs[-1][1])
            click.echo(f"launch: {run.side}/{run.host}: supervisord at {run.url} "
                       f"(config {run.config})", err=True)
        states: dict[str, str] = {}
        t0 = time.monotonic()
        while duration_s is None or time.monotonic() - t0 < duration_s:
            for run, proc in procs:
                if proc.poll() is not None:
                    raise InputError(f"supervisord of {run.side}/{run.host} exited "
                                     f"({proc.returncode}); its log: {run.folder}")
                try:
                    infos = rpc(run.url).getAllProcessInfo()
                except OSError:
                    continue
                for info in infos:
                    key = f"{run.side}/{run.host}/{info['group']}:{info['name']}"
                    if states.get(key) != info["statename"] and not quiet:
                        click.echo(f"launch: {key} {info['statename']} "
                                   f"{info['description']}", err=True)
                    states[key] = info["statename"]
            time.sleep(0.5)
    finally:
        for _run, proc in procs:
            if proc.poll() is None:
                proc.terminate()  # supervisord stops its processes, then exits
        for _run, proc in procs:
            try:
                proc.wait(timeout=30)
            except Exception:
                proc.kill()
    return 0
