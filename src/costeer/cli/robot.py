"""``costeer robot``: the robot-side process (simulation, executor, event log) on its LCM network.

It waits for an approved plan on ``PLAN``, executes it in supervised autonomy in real time,
publishes ``ROBOT_STATE``, ``SCT_STATUS`` and ``SCT_EVENT``, obeys ``STOP`` (acknowledged on
``STOP_ACK``), holds when ``STATION_HEARTBEAT`` is silent for a second, and resumes on an
``OPERATOR_COMMAND`` ``resume``. The plan's reviewed motions run as approved; a motion it
must plan anew holds for the operator's approval on ``MOTION_REQUEST`` unless local
replanning is allowed (:mod:`costeer.remote.approval`).
"""

from __future__ import annotations

import json

import click

__all__ = ["command"]


@click.command(name="robot")
@click.option("--world", "world_path", type=click.Path(dir_okay=False),
              help="World file; default: the kitchen demo 1.")
@click.option("--lcm", "lcm_url", default=None,
              help="The robot side's LCM URL (default udpm://239.255.76.67:7667?ttl=0...).")
@click.option("--log", "log_path", type=click.Path(dir_okay=False), default=None,
              help="Write the event log (JSON lines) here.")
@click.option("--once", is_flag=True, help="Exit after the first plan has run.")
@click.option("--wait", "wait_s", type=float, default=None,
              help="Give up waiting for a plan after this long [s].")
@click.option("--heartbeat-timeout", "heartbeat_timeout_s", type=float, default=1.0,
              show_default=True, help="Hold when the station is silent this long [s].")
def command(world_path: str | None, lcm_url: str | None, log_path: str | None, once: bool,
            wait_s: float | None, heartbeat_timeout_s: float) -> int:
    """Serve the robot side: execute approved plans, publish state, obey Stop."""
    from costeer.comms import DEFAULT_LCM_URLS
    from costeer.remote import RobotSideConfig, serve_robot
    from costeer.resources import default_world
    from costeer.world import load_world

    world = load_world(world_path or default_world())
    click.echo("robot: waiting for an approved plan", err=True)
    results = serve_robot(world, RobotSideConfig(
        lcm_url or DEFAULT_LCM_URLS["robot"], log_path=log_path, once=once, wait_s=wait_s,
        heartbeat_timeout_s=heartbeat_timeout_s))
    for r in results:
        click.echo(json.dumps(r))
    return 0 if all(r["success"] for r in results) else 5
