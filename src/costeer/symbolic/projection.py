"""Prove that objects left out of a pruned task cannot help: the task projected onto the kept.

When the task restricted to the objects near the goal has no plan, the full task may still
have one (a pruned mug could free the hand), so :func:`~costeer.symbolic.plan.plan` widens
the restriction, and the full task's search grows exponentially with the distractors. The
projection decides soundly when that is not needed: every fact that mentions a left-out
object is forgotten, so preconditions on such facts count as met and effects on them are
dropped, while every action grounding survives (a left-out object stands as a wildcard). Each
state and plan of the full task maps onto one of the projection (an abstraction), so a
projection without a plan proves that the full task has none, and its search only spans the
facts of the kept objects.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable

from costeer.cat.library import CatLibrary
from costeer.symbolic.names import NameTable
from costeer.symbolic.pddl import (
    PddlTask,
    effective_effect,
    predicate_declarations,
    requirements,
    task_predicates,
    type_declarations,
)
from costeer.world.facts import And, Atom, Formula, Imply, Not, Or
from costeer.world.model import World

__all__ = ["WILDCARD", "render_projection"]

WILDCARD = "*"
"""Stands for any left-out object in a grounding of the projection."""

_TRUE = "(and)"


def render_projection(library: CatLibrary, world: World, goal: Formula, facts: Iterable[Atom],
                      keep: set[str], exclude: Iterable[object] = ()) -> PddlTask:
    """The full task projected onto the facts over ``keep``, as a ground PDDL task.

    ``keep`` must contain the goal's objects. Groundings in ``exclude`` are left out only
    when all their objects are kept (otherwise the wildcard grounding keeps them: still an
    over-approximation, so the proof stays sound).
    """
    names = NameTable()
    facts = sorted(a for a in set(facts) if keep.issuperset(a.args))
    predicates = task_predicates(library, world, goal, facts)
    left_out = {world.instances[n].class_name for n in world.instances if n not in keep}
    excluded = {(g.action, tuple(g.args)) for g in exclude}  # type: ignore[attr-defined]

    def obj(name: str) -> str:
        return names.encode("o", name)

    seen: set[tuple[str, str]] = set()
    action_texts = []
    for action in library.actions.values():
        choices = []
        for p in action.parameters:
            options = [n for n in sorted(keep)
                       if world.is_subclass(world.instances[n].class_name, p.type)]
            if any(world.is_subclass(c, p.type) for c in left_out):
                options.append(WILDCARD)
            choices.append(options)
        for args in itertools.product(*choices):
            if (action.name, args) in excluded:
                continue
            binding = {p.variable: a for p, a in zip(action.parameters, args, strict=True)}
            pre = _project(action.precondition, binding, names, True)
            if pre is False:
                continue
            effect = []
            for lit in effective_effect(action.precondition, action.effect):
                atom = _ground(lit.atom, binding)
                if atom is not None:
                    effect.append(_atom(atom, names) if lit.positive
                                  else f"(not {_atom(atom, names)})")
            if not effect:
                continue  # changes no fact the projection keeps
            key = (_TRUE if pre is True else pre, " ".join(sorted(set(effect))))
            if key in seen:
                continue
            seen.add(key)
            action_texts.append(
                f"  (:action {names.encode('a', action.name)}-{len(seen)}\n"
                "    :parameters ()\n"
                f"    :precondition {key[0]}\n"
                f"    :effect (and {key[1]}))")
    constants = "\n".join(f"    {obj(n)} - {names.encode('t', world.instances[n].class_name)}"
                          for n in sorted(keep))
    goal_text = _project(goal, {}, names, True)
    domain = (
        "(define (domain costeer-projection)\n"
        f"  (:requirements {requirements(library, goal)})\n"
        "  (:types\n" + "\n".join(type_declarations(world, names)) + ")\n"
        "  (:constants\n" + constants + ")\n"
        "  (:predicates\n" + "\n".join(predicate_declarations(predicates, names)) + ")\n"
        + "\n".join(action_texts) + ")\n"
    )
    problem = (
        "(define (problem costeer-projection) (:domain costeer-projection)\n"
        "  (:init\n" + "\n".join(f"    {_atom(a, names)}" for a in facts) + ")\n"
        f"  (:goal {_TRUE if goal_text is True else goal_text}))\n"
    )
    return PddlTask(domain, problem, names)


def _ground(atom: Atom, binding: dict[str, str]) -> Atom | None:
    """The atom with its variables bound, or None when it mentions a left-out object."""
    args = tuple(binding.get(a, a) for a in atom.args)
    return None if WILDCARD in args else Atom(atom.predicate, args)


def _atom(atom: Atom, names: NameTable) -> str:
    args = "".join(" " + names.encode("o", a) for a in atom.args)
    return f"({names.encode('p', atom.predicate)}{args})"


def _project(f: Formula, binding: dict[str, str], names: NameTable,
             positive: bool) -> str | bool:
    """``f`` (negated unless ``positive``) in negation normal form, with every literal over a
    left-out object replaced by true; True/False when it simplifies to a constant."""
    if isinstance(f, Atom):
        atom = _ground(f, binding)
        if atom is None:
            return True
        text = _atom(atom, names)
        return text if positive else f"(not {text})"
    if isinstance(f, Not):
        return _project(f.operand, binding, names, not positive)
    if isinstance(f, Imply):
        return _project(Or((Not(f.condition), f.consequence)), binding, names, positive)
    if isinstance(f, And | Or):
        conjunctive = isinstance(f, And) == positive
        parts = [_project(x, binding, names, positive) for x in f.operands]
        if conjunctive:
            if any(p is False for p in parts):
                return False
            texts = [p for p in parts if isinstance(p, str)]
            return "(and " + " ".join(texts) + ")" if texts else True
        if any(p is True for p in parts):
            return True
        texts = [p for p in parts if isinstance(p, str)]
        return "(or " + " ".join(texts) + ")" if texts else False
    raise TypeError(f"not a formula: {f!r}")
