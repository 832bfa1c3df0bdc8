"""``costeer agent``: a host's process agent (the launcher starts one under each supervisord).

Publishes the supervisord's process table on ``PROCESS_STATUS`` (on change, at least once a
second) and carries out the station's ``PROCESS_COMMAND`` for this side and host.
"""

from __future__ import annotations

import click

__all__ = ["command"]


@click.command(name="agent")
@click.option("--side", type=click.Choice(["robot", "station"]), required=True,
              help="The side this host belongs to.")
@click.option("--host", required=True, help="This host's name in the deployment.")
@click.option("--supervisor", "supervisor_url", required=True,
              help="supervisord's XML-RPC socket, unix://PATH.")
@click.option("--lcm", "lcm_url", default=None,
              help="The side's LCM URL (default: the side's own network).")
def command(side: str, host: str, supervisor_url: str, lcm_url: str | None) -> int:
    """Report a supervisord's processes over LCM and obey start/stop/restart."""
    from costeer.comms import DEFAULT_LCM_URLS
    from costeer.remote.agent import AgentConfig, run_agent

    if not supervisor_url.startswith("unix://"):
        raise click.BadParameter("expected unix://PATH", param_hint="--supervisor")
    run_agent(AgentConfig(side, host, supervisor_url, lcm_url or DEFAULT_LCM_URLS[side]))
    return 0
