"""The goal pick list: goals the CAT library can reach from the current world state.

Candidates are the literals of each CAT's tallied effect, grounded over the world's instances
of the parameters' classes; a candidate already true is dropped, and each remaining one is
planned for real (a few milliseconds each on the kitchen library) so that the list only
offers goals the planner reaches. The world file's own goal comes first when it is reachable.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from costeer.cat import CatLibrary
from costeer.errors import CosteerError
from costeer.world import World, WorldState, evaluate, parse_formula

__all__ = ["GoalChoice", "candidate_goals", "reachable_goals"]

MAX_CANDIDATES = 40
"""Planner calls the pick list may spend (large worlds get the first ones only)."""


@dataclass(frozen=True)
class GoalChoice:
    """One entry of the pick list."""

    text: str
    """The PDDL goal, e.g. ``(on red_mug lab_microwave)``."""
    steps: int
    """How many CATs the plan for it has."""


def candidate_goals(world: World, library: CatLibrary, state: WorldState) -> list[str]:
    """Grounded effect literals of every CAT that are false in ``state``, world goal first."""
    out: list[str] = []
    if world.goal is not None and not evaluate(world.goal, state.facts):
        out.append(str(world.goal))
    for action in library.actions.values():
        types = {p.variable: p.type for p in action.parameters}
        for literal in action.effect:
            variables = [a for a in literal.atom.args if a.startswith("?")]
            pools = [[i.name for i in world.instances_of(types[v])] if v in types else []
                     for v in variables]
            for combo in itertools.product(*pools):
                binding = dict(zip(variables, combo, strict=True))
                args = [binding.get(a, a) for a in literal.atom.args]
                atom = f"({' '.join([literal.atom.predicate, *args])})"
                text = atom if literal.positive else f"(not {atom})"
                holds = evaluate(parse_formula(atom), state.facts)
                if holds != literal.positive and text not in out:
                    out.append(text)
    return out


def reachable_goals(world: World, library: CatLibrary, state: WorldState | None = None,
                    limit: int = MAX_CANDIDATES) -> tuple[GoalChoice, ...]:
    """The candidates the planner finds a plan for, in candidate order."""
    from costeer.pipeline import plan_task

    state = state or WorldState.initial(world)
    out = []
    for text in candidate_goals(world, library, state)[:limit]:
        try:
            task = plan_task(world, library, text, state, timeout_s=5.0)
        except CosteerError:
            continue
        if task.found and task.result.steps:
            out.append(GoalChoice(text, len(task.result.steps)))
    return tuple(out)
