"""``costeer station``: the operator side on its LCM network.

Headless (the default): plans the goal, sends the SCT as an approved plan, keeps the
heartbeat, shows the robot's progress on a live line, optionally presses Stop
(``--stop-at``) and resumes; prints a JSON summary (success, task time, robot state rate and
latency, Stop latency). Started while the robot executes, it attaches to the running SCT; the
line says ``robot disconnected`` when the robot side is silent. With ``--ui``: the viser
operator station over the link (:class:`~costeer.ui.remote_session.RemoteSession`): plan,
review, approve, watch, pause, resume, take over, Stop.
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
@click.option("--resume-held", is_flag=True,
              help="Say resume when the robot holds after a station or link loss.")
@click.option("--watch", is_flag=True,
              help="Only follow an executing SCT (a replay, a second screen); send nothing.")
@click.option("--replans", type=click.Choice(["hold", "ask", "approve", "reject", "local"]),
              default="hold", show_default=True,
              help="A motion the robot must plan anew: leave it holding, ask here, approve or "
                   "reject each, or allow local replanning.")
@click.option("--approve", "ask", is_flag=True,
              help="Ask at the terminal for each replanned motion (--replans ask).")
@click.option("--no-review", is_flag=True,
              help="Send the plan without its reviewed motions (each then waits for approval).")
@click.option("--quiet", is_flag=True, help="No live status line.")
@click.option("--ui", is_flag=True,
              help="Serve the viser operator station over the link instead (see docs/remote.md).")
@click.option("--host", default="127.0.0.1", show_default=True,
              help="With --ui: address to bind; anything but loopback needs --token.")
@click.option("--port", default=8080, show_default=True, type=click.IntRange(0, 65535),
              help="With --ui: port of the station (0: any free port).")
@click.option("--token", default=None,
              help="With --ui: access token a browser must present; 'auto' makes one.")
@click.option("--duration", "duration_s", type=float, default=None,
              help="With --ui: serve this long, then exit [s] (default: until Ctrl-C).")
def command(world_path: str | None, cats_dir: str | None, goal: str | None,
            lcm_url: str | None, stop_at_s: float | None, resume_after_s: float,
            timeout_s: float, level: str, seed: int, resume_held: bool, watch: bool,
            replans: str, ask: bool, no_review: bool, quiet: bool, ui: bool, host: str,
            port: int, token: str | None,
            duration_s: float | None) -> int:
    """Plan, send the approved plan to the robot side, watch it run (--ui: in a browser)."""
    from costeer.comms import DEFAULT_LCM_URLS

    if ui:
        return _serve(world_path, cats_dir, lcm_url or DEFAULT_LCM_URLS["station"], host,
                      port, token, duration_s)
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
                     user_seed=seed, resume_held=resume_held, watch=watch,
                     replans="ask" if ask else replans, review_motions=not no_review)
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
    report = run_station(world, library, parsed, run, on_tick=tick,
                         say=lambda text: click.echo(text, err=True))
    if report.phase == "lost" and not quiet:
        # a fast restart may leave no silent gap to show as "disconnected": say why it ended
        click.echo(f"robot lost: {report.reason}", err=True)
    click.echo(json.dumps(report.to_dict()))
    return 0 if report.success else 5


def _serve(world_path: str | None, cats_dir: str | None, lcm_url: str, host: str, port: int,
           token: str | None, duration_s: float | None) -> int:
    """The viser station over the link, until Ctrl-C, SIGTERM or ``duration_s``."""
    from costeer.cli.ui import access_token, serve
    from costeer.pipeline import load_inputs
    from costeer.resources import default_cats, default_world
    from costeer.ui import OperatorStation
    from costeer.ui.remote_session import RemoteSession

    token = access_token(host, token)
    world, library, warnings = load_inputs(world_path or default_world(),
                                           cats_dir or default_cats())
    for w in warnings:
        click.echo(f"costeer: warning: {w}", err=True)
    station = OperatorStation(RemoteSession(world, library, lcm_url), host=host, port=port,
                              token=token)
    return serve(station, host, token, duration_s=duration_s,
                 what=f"operator station (over LCM {lcm_url})")
