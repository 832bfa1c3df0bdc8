"""Goal-directed object pruning, and plan validation against the full task.

A scene may hold a thousand mugs of which the goal involves one. Grounding every mug makes
Fast Downward's translator and search scale with the scene, so the planner first tries the
task restricted to the objects within ``hops`` steps of the goal's objects in the initial
facts (plus every robot). Any plan of a restricted task is a plan of the full task, because
actions only read atoms over their own arguments (costeer has no quantifiers) and the
restricted initial state is the full one restricted to the kept objects. A restricted task
can be unsolvable where the full one is not (say, the arm holds a mug that was pruned), so
the caller widens ``hops`` and finally plans on the full task: pruning never loses a plan.
:func:`validate_plan` re-checks every plan on the full task all the same.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from costeer.cat.library import CatLibrary
from costeer.world.facts import Atom, Formula, Literal, atoms_of, evaluate
from costeer.world.model import World

__all__ = ["relevant_objects", "validate_plan"]


def relevant_objects(world: World, goal: Formula, facts: Iterable[Atom], hops: int) -> set[str]:
    """Goal objects, every robot, and objects linked to them by up to ``hops`` init facts."""
    facts = list(facts)
    keep = {arg for atom in atoms_of(goal) for arg in atom.args}
    keep |= {r.name for r in world.robots}
    for _ in range(hops):
        grown = set(keep)
        for atom in facts:
            if keep.intersection(atom.args):
                grown.update(atom.args)
        if grown == keep:
            break
        keep = grown
    return keep


def validate_plan(library: CatLibrary, world: World, facts: Iterable[Atom],
                  steps: Iterable[Any], goal: Formula) -> str | None:
    """Progress the full initial state through a plan; return why it fails, or None."""
    state = set(facts)
    for n, step in enumerate(steps, start=1):
        action = library.action(step.action)
        binding = {p.variable: a for p, a in zip(action.parameters, step.args, strict=True)}
        for p, a in zip(action.parameters, step.args, strict=True):
            inst = world.instances.get(a)
            if inst is None or not world.is_subclass(inst.class_name, p.type):
                return f"step {n} {step}: {a} is not a {p.type}"
        if not evaluate(_ground(action.precondition, binding), state):
            return f"step {n} {step}: precondition does not hold"
        effect = [Literal(lit.atom.substitute(binding), lit.positive) for lit in action.effect]
        state.difference_update(lit.atom for lit in effect if not lit.positive)
        state.update(lit.atom for lit in effect if lit.positive)
    if not evaluate(goal, state):
        return "the goal does not hold after the last step"
    return None


def _ground(formula: Formula, binding: dict[str, str]) -> Formula:
    from costeer.world.facts import And, Imply, Not, Or

    if isinstance(formula, Atom):
        return formula.substitute(binding)
    if isinstance(formula, Not):
        return Not(_ground(formula.operand, binding))
    if isinstance(formula, And):
        return And(tuple(_ground(f, binding) for f in formula.operands))
    if isinstance(formula, Or):
        return Or(tuple(_ground(f, binding) for f in formula.operands))
    if isinstance(formula, Imply):
        return Imply(_ground(formula.condition, binding), _ground(formula.consequence, binding))
    raise TypeError(f"not a formula: {formula!r}")
