"""``costeer station``: a minimal operator side on its LCM network (no UI yet).

Plans the goal, sends the SCT as an approved plan, keeps the heartbeat, shows the robot's
progress on a live line, optionally presses Stop (``--stop-at``) and resumes; prints a JSON
summary (success, task time, robot state rate and latency, Stop latency).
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
@click.option("--level", type=click.Choice(["supervised", "shared"]), default="supervised",
              show_default=True,
              help="Who steers: the Automaton (supervised) or a simulated person here (shared).")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Seed of the simulated person (with --level shared).")
@click.option("--quiet", is_flag=True, help="No live status line.")
def command(world_path: str | None, cats_dir: str | None, goal: str | None,
            lcm_url: str | None, stop_at_s: float | None, resume_after_s: float,
            timeout_s: float, level: str, seed: int, quiet: bool) -> int:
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
                     resume_after_s=resume_after_s, timeout_s=timeout_s, level=level,
                     user_seed=seed)
    shown = {"line": ""}

    def tick(report, status) -> None:
        if quiet or status is None:
            return
        line = (f"robot: {status.phase} state {status.state_index + 1}/{status.num_states} "
                f"{status.state_name}")
        if report.shaper_stats:  # the robot-side shaper's 1 Hz statistics, carried across
            st = report.shaper_stats[-1]
            line += (f"  [link {st.band}: {st.sent_bps / 1e3:.0f} of {st.target_bps / 1e3:.0f}"
                     f" kbps, {st.latency_s * 1e3:.0f} ms]")
        if line != shown["line"]:
            click.echo(line, err=True)
            shown["line"] = line

    report = run_station(world, library, parsed, run, on_tick=tick)
    click.echo(json.dumps(report.to_dict()))
    return 0 if report.success else 5
