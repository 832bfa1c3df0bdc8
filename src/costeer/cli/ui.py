"""``costeer ui``: serve the operator station (viser) for a world file and a CAT library."""

from __future__ import annotations

import ipaddress
import time
from pathlib import Path
from typing import Any

import click

from costeer.cli.options import FiniteFloat, InputPath
from costeer.humanoid.terrain import TERRAINS

__all__ = ["access_token", "command", "is_loopback", "serve"]


def is_loopback(host: str) -> bool:
    """True for ``localhost`` and loopback addresses (127.0.0.0/8, ::1)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def access_token(host: str, token: str | None) -> str | None:
    """The token a browser must present: ``token``, a new one for ``auto``; refused without
    one on anything but loopback (remote operators must not get commands for free)."""
    from costeer.errors import InputError
    from costeer.ui.control import new_token

    if not is_loopback(host) and not token:
        raise InputError(f"--host {host} serves remote operators: give --token TOKEN "
                         "(or --token auto); no command is accepted without it")
    return new_token() if token == "auto" else token


@click.command(name="ui")
@click.option("--world", "world_path", type=InputPath(dir_okay=False),
              help="World file; default: the kitchen demo 1.")
@click.option("--cats", "cats_dir", type=InputPath(file_okay=False),
              help="Folder of *.cat files; default: the kitchen library.")
@click.option("--host", default="127.0.0.1", show_default=True,
              help="Address to bind; anything but loopback needs --token.")
@click.option("--port", default=8080, show_default=True, type=click.IntRange(0, 65535),
              help="Port (0: any free port; a busy port moves to the next free one).")
@click.option("--token", default=None,
              help="Access token a browser must present (?token=...); 'auto' makes one.")
@click.option("--perturb", "perturb_seed", type=click.IntRange(min=0), default=None,
              help="Move the simulated objects away from the world file (seeded), so the "
                   "affordances must be corrected by hand.")
@click.option("--device", type=click.Choice(["spacemouse", "joystick"]), default=None,
              help="A local input device on this computer (pyspacemouse or pygame).")
@click.option("--humanoid", is_flag=True,
              help="Serve the humanoid station: the G1 on --terrain, a draggable walking "
                   "goal, footsteps to review and approve (--world and --cats unused).")
@click.option("--terrain", "terrain_name", type=click.Choice(list(TERRAINS)), default="flat",
              show_default=True, help="The humanoid's terrain (with --humanoid).")
@click.option("--duration", "duration_s", type=FiniteFloat(0.0), default=None,
              help="Serve this long, then exit [s] (default: until Ctrl-C or SIGTERM).")
def command(world_path: str | None, cats_dir: str | None, host: str, port: int,
            token: str | None, perturb_seed: int | None, device: str | None,
            humanoid: bool, terrain_name: str, duration_s: float | None) -> int:
    """Serve the operator station: 3-D view, goal, plan, execute, shared control, autonomy.

    Exit codes: 0 after Ctrl-C, SIGTERM or --duration, 2 bad input (e.g. --host without
    --token).
    """
    from costeer.errors import InputError

    token = access_token(host, token)
    if humanoid:
        return serve(_humanoid_station(terrain_name, host, port, token, device, perturb_seed),
                     host, token, duration_s=duration_s, what="humanoid station")
    from costeer.pipeline import load_inputs
    from costeer.resources import default_cats, default_world
    from costeer.ui import OperatorStation, Session

    world, library, warnings = load_inputs(world_path or default_world(),
                                           cats_dir or default_cats())
    for w in warnings:
        click.echo(f"costeer: warning: {w}", err=True)
    from costeer.run import humanoid_robot_of

    found = humanoid_robot_of(world)
    if found is not None:  # a humanoid world: the humanoid station on the world's terrain
        from costeer.humanoid.world_terrain import terrain_of_world
        from costeer.ui.humanoid import HumanoidStation, WalkSession

        if device is not None or perturb_seed is not None:
            raise InputError("a humanoid world takes neither --device nor --perturb")
        walking = WalkSession(terrain_of_world(world), name=Path(world.source).name,
                              spec=found[1])
        return serve(HumanoidStation(walking, host=host, port=port, token=token), host,
                     token, duration_s=duration_s, what="humanoid station")
    sim_world = None
    if perturb_seed is not None:
        from costeer.sim import randomize_world

        sim_world = randomize_world(world, perturb_seed)
    session = Session(world, library, sim_world=sim_world)
    station = OperatorStation(session, host=host, port=port, token=token)
    return serve(station, host, token, device=device, duration_s=duration_s)


def _humanoid_station(terrain_name: str, host: str, port: int, token: str | None,
                      device: str | None, perturb_seed: int | None) -> Any:
    from costeer.errors import InputError
    from costeer.ui.humanoid import HumanoidStation, WalkSession

    if device is not None or perturb_seed is not None:
        raise InputError("--humanoid takes neither --device nor --perturb")
    return HumanoidStation(WalkSession(terrain_name), host=host, port=port, token=token)


def serve(station: Any, host: str, token: str | None, *, device: str | None = None,
          duration_s: float | None = None, what: str = "operator station") -> int:
    """Print the station's address and serve until Ctrl-C, SIGTERM or ``duration_s``; then
    close it (exit code 0). ``costeer ui`` and ``costeer station --ui`` serve through this."""
    local = None
    try:
        if device is not None:
            from costeer.ui.devices import LocalDevice

            local = LocalDevice.open(device, station)
        shown = "127.0.0.1" if host in ("0.0.0.0", "::") else host
        url = f"http://{shown}:{station.port}/" + (f"?token={token}" if token else "")
        click.echo(f"costeer: {what} at {url}  (Ctrl-C to stop)")
        deadline = None if duration_s is None else time.monotonic() + duration_s
        while deadline is None or time.monotonic() < deadline:
            time.sleep(0.2)
    except KeyboardInterrupt:
        click.echo("costeer: stopping the operator station", err=True)
    finally:
        if local is not None:
            local.close()
        station.close()
    return 0
