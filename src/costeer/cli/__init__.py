"""The ``costeer`` command line.

Subcommands live one per file in this folder and are imported only when called, so that
``costeer plan`` never pays for importing the simulator. Exit codes (also in the README):

====  ==========================================================
0     success (plan found, run succeeded)
1     internal error (a bug: please report it)
2     bad input (file, goal, option); one line names file:line:col or the key
3     no plan exists for the goal
4     planner or solver failure, or timeout
5     execution stopped on a fault (the robot was stopped; the log is kept)
130   stopped by SIGINT (Ctrl-C); 143: stopped by SIGTERM (the robot held, the log closed)
====  ==========================================================
"""

from __future__ import annotations

import importlib
import sys

import click

from costeer.errors import CosteerError, InternalError, Interrupted

__all__ = ["EXIT_BAD_INPUT", "EXIT_NO_PLAN", "EXIT_OK", "EXIT_PLANNER", "cli", "main",
           "one_line"]

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_NO_PLAN = 3
EXIT_PLANNER = 4
EXIT_FAULT = 5

# name -> "module:attribute"; each module holds one click command.
_COMMANDS: dict[str, tuple[str, str]] = {
    "plan": ("costeer.cli.plan", "Plan a goal with the CAT library and build the SCT."),
    "run": ("costeer.cli.run", "Plan and execute in the simulator at an autonomy level."),
    "bench": ("costeer.cli.bench", "Run a benchmark from benchmarks/ and write JSON."),
    "render": ("costeer.cli.render", "Render a world's simulated scene to a PNG."),
    "ui": ("costeer.cli.ui", "Serve the operator station in the browser."),
    "walk": ("costeer.cli.walk", "Plan footsteps and walk the G1 humanoid in MuJoCo."),
    "link": ("costeer.cli.link", "Emulate a restricted link (rate, delay, loss) for UDP."),
    "shaper": ("costeer.cli.shaper", "Bridge one side's LCM network over the link, shaped."),
    "robot": ("costeer.cli.robot", "Serve the robot side: execute approved plans over LCM."),
    "station": ("costeer.cli.station", "A minimal operator side over LCM: plan, send, watch."),
    "launch": ("costeer.cli.launch", "Start and supervise a deployment's processes (supervisord)."),
    "agent": ("costeer.cli.agent", "Report a host's supervised processes over LCM; obey commands."),
    "processes": ("costeer.cli.processes", "Show every host's processes; start, stop, restart."),
    "record": ("costeer.cli.record", "Record every channel of one side's LCM network."),
    "replay": ("costeer.cli.replay", "Play recorded LCM logs back onto the station's network."),
}


class _LazyGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(_COMMANDS)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name not in _COMMANDS:
            return None
        module_name, _help = _COMMANDS[name]
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name == module_name:
                return _unavailable(name)
            raise
        return module.command

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, help_) for name, (_m, help_) in sorted(_COMMANDS.items())]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


def _unavailable(name: str) -> click.Command:
    @click.command(name=name, context_settings={"ignore_unknown_options": True})
    @click.argument("args", nargs=-1, type=click.UNPROCESSED)
    def missing(args: tuple[str, ...]) -> None:
        raise click.UsageError(f"'costeer {name}' is not available in this version yet")

    return missing


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="costeer")
def cli() -> None:
    """costeer: CAT planning, shared control and supervised autonomy."""


def main(argv: list[str] | None = None) -> int:
    """Entry point: user mistakes become one line on stderr and a documented exit code."""
    from costeer.cli.signals import stop_on_signals

    with stop_on_signals():
        try:
            result = cli.main(args=argv, prog_name="costeer", standalone_mode=False)
        except CosteerError as exc:
            text = str(exc) if isinstance(exc, InternalError) else one_line(str(exc))
            click.echo(f"costeer: error: {text}", err=True)  # a bug's traceback stays whole
            return exc.exit_code
        except click.exceptions.Exit as exc:
            return int(exc.exit_code)
        except click.exceptions.NoArgsIsHelpError as exc:  # "costeer", "costeer bench"
            click.echo(exc.ctx.get_help() if exc.ctx is not None else "")
            click.echo("costeer: error: no command given (the commands are listed above)",
                       err=True)
            return EXIT_BAD_INPUT
        except click.ClickException as exc:
            click.echo(f"costeer: error: {one_line(exc.format_message())}", err=True)
            return EXIT_BAD_INPUT
        except click.exceptions.Abort as exc:  # click wraps KeyboardInterrupt in Abort
            return _interrupted(exc.__cause__)
        except KeyboardInterrupt as exc:
            return _interrupted(exc)
    return result if isinstance(result, int) else EXIT_OK


def one_line(text: str) -> str:
    """``text`` on one line: control characters a user typed (a newline in a goal, a
    carriage return as an argument) are shown escaped."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def _interrupted(exc: BaseException | None) -> int:
    if isinstance(exc, Interrupted):
        click.echo(f"costeer: stopped by {exc.name}" + (f": {exc.detail}" if exc.detail else ""),
                   err=True)
        return exc.exit_code
    click.echo("costeer: interrupted", err=True)
    return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
