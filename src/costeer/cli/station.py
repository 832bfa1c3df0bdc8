"""``costeer station``: a minimal operator side on its LCM network (no UI yet).

Plans the goal, sends the SCT as an approved plan, keeps the heartbeat, shows the robot's
progress on a live line, optionally presses Stop (``--stop-at``) and resumes; prints a JSON
summary (success, task time, robot state rate and latency, Stop latency). Started while the
robot executes, it attaches to the running SCT; the line says ``robot disconnected`` when the
robot side is silent.
"""

from __future__ import annotations

import json

import click

__all__ = ["command"]


@click.command(name="station")
@click.option("--world", "world_path", type=click.Path(dir_okay=False),
              help="World file; default: the kitchen demo 1.")
@click.option("--cats", "cats_dir", type=click.Path(file_okay=False),
              help="Folder of *.cat files; default: the kitchen library.")
@click.option("--goal", default=None, help="PDDL goal; default: the world file's goal.")
@click.option("--lcm", "lcm_url", default=None,
              help="The station side's LCM URL (default udpm://239.255.76.68:7668?ttl=0...).")
@click.option("--stop-at", "stop_at_s", type=float, default=None,
              help="Press Stop this long after the robot started [s].")
@click.option("--resume-after", "resume_after_s", type=float, default=2.0, show_default=True,
              help="Say resume this long after the Stop press [s].")
@click.option("--timeout", "timeout_s", type=float, default=300.0, show_default=True,
              help="Give up after this long [s].")
@click.option("--resume-held", is_flag=True,
              help="Say resume when the robot holds after a station or link loss.")
@click.option("--watch", is_flag=True,
              help="Only follow an executing SCT (a replay, a second screen); send nothing.")
@click.option("--quiet", is_flag=True, help="No live status line.")
def command(world_path: str | None, cats_dir: str | None, goal: str | None,
            lcm_url: str | None, stop_at_s: float | None, resume_after_s: float,
            timeout_s: float, resume_held: bool, watch: bool, quiet: bool) -> int:
    """Plan, send the approved plan to the robot side, watch it run."""
    from costeer.comms import DEFAULT_LCM_URLS
    from costeer.pipeline import load_inputs, parse_goal
    from costeer.remote import StationRun, run_station
    from costeer.resources import default_cats, default_world

    world, library, warnings = load_inputs(world_path or default_world(),
                                           cats_dir or default_cats())
    for w in warnings:
        click.echo(f"costeer: warning: {w}", err=True)
    parsed = parse_goal(goal, world, library) if goal else None
    run = StationRun(lcm_url or DEFAULT_LCM_URLS["station"], stop_at_s=stop_at_s,
                     resume_after_s=resume_after_s, timeout_s=timeout_s,
                     resume_held=resume_held, watch=watch)
    shown = {"line": ""}

    def tick(report, status) -> None:
        if quiet:
            return
        if not report.connected:
            if not report.disconnects:
                return  # not heard from yet
            line = "robot disconnected: no state or heartbeat"
        elif status is None:
            return
        else:
            line = (f"robot: {status.phase} state {status.state_index + 1}/"
                    f"{status.num_states} {status.state_name}"
                    + (" (attached)" if report.attached else "")
                    + (f" holding: {report.hold_reason}" if report.hold_reason else ""))
        if report.connected and report.shaper_stats:  # the robot side's shaper's, carried
            st = report.shaper_stats[-1]
            line += (f"  [link {st.band}: {st.sent_bps / 1e3:.0f} of {st.target_bps / 1e3:.0f}"
                     f" kbps, {st.latency_s * 1e3:.0f} ms]")
        if line != shown["line"]:
            click.echo(line, err=True)
            shown["line"] = line

    if watch and not quiet:
        click.echo("station: watching for an executing SCT", err=True)
    report = run_station(world, library, parsed, run, on_tick=tick)
    click.echo(json.dumps(report.to_dict()))
    return 0 if report.success else 5
