"""``costeer plan``: plan a goal with a CAT library and print the plan and the SCT."""

from __future__ import annotations

import json
from pathlib import Path

import click

from costeer.cli import EXIT_NO_PLAN, EXIT_OK

__all__ = ["command"]


@click.command(name="plan")
@click.option("--world", "world_path", type=click.Path(dir_okay=False),
              help="World file (YAML object database); default: the kitchen demo 1.")
@click.option("--cats", "cats_dir", type=click.Path(file_okay=False),
              help="Folder of *.cat files; default: the kitchen library.")
@click.option("--goal", default=None, help="PDDL goal; default: the world file's goal.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@click.option("--sct", "sct_out", type=click.Path(dir_okay=False), help="Write the SCT as JSON.")
@click.option("--dot", "dot_out", type=click.Path(dir_okay=False), help="Write a DOT diagram.")
@click.option("--mermaid", "mermaid_out", type=click.Path(dir_okay=False),
              help="Write a Mermaid state diagram.")
@click.option("--pddl", "pddl_dir", type=click.Path(file_okay=False),
              help="Write domain.pddl and problem.pddl into this folder.")
@click.option("--timeout", "timeout_s", default=30.0, show_default=True, type=float,
              help="Planner time limit [s].")
def command(world_path: str | None, cats_dir: str | None, goal: str | None, as_json: bool,
            sct_out: str | None, dot_out: str | None, mermaid_out: str | None,
            pddl_dir: str | None, timeout_s: float) -> int:
    """Plan GOAL (or the world's goal) and generate the Shared Control Template.

    Exit codes: 0 plan found, 3 no plan exists, 2 bad input, 4 planner failure or timeout.
    """
    from costeer.pipeline import load_inputs, plan_task
    from costeer.resources import default_cats, default_world
    from costeer.sct import export

    world, library, warnings = load_inputs(world_path or default_world(),
                                           cats_dir or default_cats())
    for w in warnings:
        click.echo(f"costeer: warning: {w}", err=True)
    task = plan_task(world, library, goal, timeout_s=timeout_s)
    result, sct = task.result, task.sct
    if pddl_dir and result.task is not None:
        result.task.save(pddl_dir)
    if sct is not None:
        if sct_out:
            Path(sct_out).write_text(export.to_json(sct) + "\n")
        if dot_out:
            Path(dot_out).write_text(export.to_dot(sct))
        if mermaid_out:
            Path(mermaid_out).write_text(export.to_mermaid(sct))

    if as_json:
        out = {
            "plan": [s.to_dict() for s in result.steps] if result.found else None,
            "goal": str(result.goal),
            "reason": result.reason or None,
            "sct": {"states": export.to_dict(sct)["states"]} if sct is not None else None,
            "timings": task.timings.to_dict(),
        }
        click.echo(json.dumps(out))
        return EXIT_OK if result.found else EXIT_NO_PLAN

    if not result.found:
        click.echo(f"no plan for {result.goal}: {result.reason}")
        return EXIT_NO_PLAN
    t = task.timings
    click.echo(f"plan for {result.goal} ({len(result.steps)} CATs; domain "
               f"{t.domain_s * 1e3:.1f} ms, search {t.search_s * 1e3:.1f} ms, "
               f"SCT {t.sct_s * 1e3:.1f} ms):")
    for step in result.steps:
        click.echo(f"  {step}")
    if result.reason:
        click.echo(f"  ({result.reason})")
    assert sct is not None
    click.echo(f"SCT: {len(sct.states)} states")
    rows = [("#", "block", "primitive", "constraint", "transition")]
    for s in sct.states:
        rows.append((str(s.index), f"{s.action}.{s.block}", s.operation,
                     export.constraint_text(s.constraint), export.transition_text(s.transition)))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for r in rows:
        click.echo("  " + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    return EXIT_OK
