"""``costeer plan``: plan a goal with a CAT library and print the plan and the SCT."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import click

from costeer.cli import EXIT_NO_PLAN, EXIT_OK
from costeer.cli.options import (
    FiniteFloat,
    InputPath,
    OutputFile,
    OutputFolder,
    save_pddl,
    write_output,
)

if TYPE_CHECKING:
    from costeer.motion.feasibility import RepairReport

__all__ = ["command"]


@click.command(name="plan")
@click.option("--world", "world_path", type=InputPath(dir_okay=False),
              help="World file (YAML object database); default: the kitchen demo 1.")
@click.option("--cats", "cats_dir", type=InputPath(file_okay=False),
              help="Folder of *.cat files; default: the kitchen library.")
@click.option("--goal", default=None, help="PDDL goal; default: the world file's goal.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
@click.option("--sct", "sct_out", type=OutputFile(), help="Write the SCT as JSON.")
@click.option("--dot", "dot_out", type=OutputFile(), help="Write a DOT diagram.")
@click.option("--mermaid", "mermaid_out", type=OutputFile(),
              help="Write a Mermaid state diagram.")
@click.option("--pddl", "pddl_dir", type=OutputFolder(),
              help="Write domain.pddl and problem.pddl into this folder.")
@click.option("--timeout", "timeout_s", default=30.0, show_default=True,
              type=FiniteFloat(0.0, 86400.0, low_open=True),
              help="Planner time limit [s], 0 < S <= 86400.")
@click.option("--check", is_flag=True,
              help="Check every SCT target and the motions between them (Drake IK, "
                   "collisions) before accepting the plan; replan around failures.")
@click.option("--no-collisions", is_flag=True, help="With --check: skip collision checks.")
@click.option("-v", "--verbose", is_flag=True, help="With --check: one line per state.")
def command(world_path: str | None, cats_dir: str | None, goal: str | None, as_json: bool,
            sct_out: str | None, dot_out: str | None, mermaid_out: str | None,
            pddl_dir: str | None, timeout_s: float, check: bool, no_collisions: bool,
            verbose: bool) -> int:
    """Plan GOAL (or the world's goal) and generate the Shared Control Template.

    Exit codes: 0 plan found, 3 no plan exists (with --check: no feasible plan), 2 bad
    input, 4 planner failure or timeout, 130/143 stopped by SIGINT/SIGTERM (the search is
    killed).
    """
    from costeer.pipeline import load_inputs, plan_task
    from costeer.resources import default_cats, default_world
    from costeer.sct import export

    world, library, warnings = load_inputs(world_path or default_world(),
                                           cats_dir or default_cats())
    for w in warnings:
        click.echo(f"costeer: warning: {w}", err=True)
    repair = None
    if check:
        from costeer.pipeline import parse_goal
        from costeer.run.check import check_as_executed

        goal_formula = parse_goal(goal, world, library) if goal else None
        # the workspace box `costeer run` gives the executor: the check moves as execution will
        repair = check_as_executed(world, library, goal_formula, timeout_s=timeout_s,
                                   collisions=not no_collisions)
        if not repair.ok:
            return report_infeasible(repair, as_json)
        task = repair.task
        assert task is not None  # a repair that is ok carries its plan
    else:
        task = plan_task(world, library, goal, timeout_s=timeout_s)
    result, sct = task.result, task.sct
    if pddl_dir and result.task is not None:
        save_pddl("--pddl", result.task, pddl_dir)
    if sct is not None:
        if sct_out:
            write_output("--sct", sct_out, export.to_json(sct) + "\n")
        if dot_out:
            write_output("--dot", dot_out, export.to_dot(sct))
        if mermaid_out:
            write_output("--mermaid", mermaid_out, export.to_mermaid(sct))

    if as_json:
        out = {
            "plan": ([s.to_dict() for s in (sct.plan if sct is not None else result.steps)]
                     if result.found else None),
            "goal": str(result.goal),
            "reason": result.reason or None,
            "sct": {"states": export.to_dict(sct)["states"]} if sct is not None else None,
            "timings": task.timings.to_dict(),
        }
        if repair is not None:
            out["check"] = repair.to_dict()
        click.echo(json.dumps(out))
        return EXIT_OK if result.found else EXIT_NO_PLAN

    if not result.found:
        click.echo(f"no plan for {result.goal}: {result.reason}")
        return EXIT_NO_PLAN
    t = task.timings
    click.echo(f"plan for {result.goal} ({len(result.steps)} CATs; domain "
               f"{t.domain_s * 1e3:.1f} ms, search {t.search_s * 1e3:.1f} ms, "
               f"SCT {t.sct_s * 1e3:.1f} ms):")
    for step in (sct.plan if sct is not None else result.steps):  # with alternative sets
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
    if repair is not None:
        _print_check(repair, verbose)
    return EXIT_OK


def _print_check(repair: RepairReport, verbose: bool) -> None:
    for n, attempt in enumerate(repair.attempts, start=1):
        plan = ", ".join(attempt.plan) or "(none)"
        avoid = f" avoiding {', '.join(attempt.excluded)}" if attempt.excluded else ""
        click.echo(f"check attempt {n}{avoid}: {plan}: {attempt.reason}")
        if verbose and attempt.report is not None:
            for s in attempt.report.states:
                dist = "" if s.min_distance_m is None else f", clearance {s.min_distance_m:.3f} m"
                how = "" if s.motion == "-" else f", by {s.motion}"
                held = f", carrying {', '.join(s.held)}" if s.held else ""
                relaxed = f", {s.relaxed}" if s.relaxed else ""
                relaxed += f", {s.adapted}" if s.adapted else ""
                moved = ", ".join(f"{i}.{j} {v:.3g}" for i, j, v in s.parts if abs(v) > 1e-4)
                parts = f", with {moved}" if moved else ""
                click.echo(f"  state {s.index} {s.operation}: {'ok' if s.ok else 'FAIL'} "
                           f"({s.solve_time_s * 1e3:.1f} ms, residual {s.residual:.2g}"
                           f"{dist}{how}{held}{relaxed}{parts}) {'' if s.ok else s.reason}"
                           .rstrip())
    last = repair.attempts[-1]
    if repair.ok and last.report is not None:
        click.echo(f"check: feasible ({len(last.report.states)} states, "
                   f"{sum(a.report.time_s for a in repair.attempts if a.report):.2f} s)")
    else:
        click.echo(f"check: no feasible plan: {last.reason}")


def report_infeasible(repair: RepairReport, as_json: bool) -> int:
    if as_json:
        click.echo(json.dumps({"plan": None, "reason": repair.attempts[-1].reason,
                               "check": repair.to_dict()}))
    else:
        _print_check(repair, verbose=False)
    return EXIT_NO_PLAN
