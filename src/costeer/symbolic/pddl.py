"""Render a PDDL domain and problem from a CAT library and a world.

Types come from the world's class hierarchy, predicates from the CATs, one action per CAT
with its precondition and tallied effect. All names go through a :class:`NameTable`, so the
rendered text is a value a user can print, save and diff, and a plan maps back exactly.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from costeer.cat.library import CatLibrary
from costeer.errors import GoalError, format_choices
from costeer.symbolic.names import NameTable
from costeer.world.facts import And, Atom, Formula, Imply, Literal, Not, Or, atoms_of
from costeer.world.model import World

if TYPE_CHECKING:
    from costeer.symbolic.plan import GroundedAction

__all__ = ["PddlTask", "render"]


@dataclass(frozen=True)
class PddlTask:
    """The rendered domain and problem texts and the name table to decode a plan."""

    domain: str
    problem: str
    names: NameTable

    def save(self, folder: str) -> tuple[str, str]:
        """Write ``domain.pddl`` and ``problem.pddl`` into a folder; return the paths."""
        from pathlib import Path

        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        d, p = out / "domain.pddl", out / "problem.pddl"
        d.write_text(self.domain)
        p.write_text(self.problem)
        return str(d), str(p)


def _formula(f: Formula, names: NameTable, term: object) -> str:
    if isinstance(f, Atom):
        args = " ".join(term(a) for a in f.args)  # type: ignore[operator]
        return f"({names.encode('p', f.predicate)}{' ' + args if args else ''})"
    if isinstance(f, Not):
        return f"(not {_formula(f.operand, names, term)})"
    if isinstance(f, And):
        return "(and " + " ".join(_formula(x, names, term) for x in f.operands) + ")"
    if isinstance(f, Or):
        return "(or " + " ".join(_formula(x, names, term) for x in f.operands) + ")"
    if isinstance(f, Imply):
        return (f"(imply {_formula(f.condition, names, term)} "
                f"{_formula(f.consequence, names, term)})")
    raise TypeError(f"not a formula: {f!r}")


def _literals(lits: Iterable[Literal], names: NameTable, term: object) -> str:
    parts = [_formula(lit.atom if lit.positive else Not(lit.atom), names, term) for lit in lits]
    return "(and " + " ".join(parts) + ")" if parts else "(and)"


def _uses_disjunction(f: Formula) -> bool:
    if isinstance(f, Or | Imply):
        return True
    if isinstance(f, Not):
        return _uses_disjunction(f.operand)
    if isinstance(f, And):
        return any(_uses_disjunction(x) for x in f.operands)
    return False


def render(library: CatLibrary, world: World, goal: Formula,
           init: Iterable[Atom] | None = None, exclude: Iterable[GroundedAction] = (),
           objects: set[str] | None = None) -> PddlTask:
    """Render domain and problem; ``init`` defaults to the world's initial facts.

    ``objects`` restricts the problem to those instances (and the facts over them only).

    ``exclude`` lists grounded actions (with ``action`` and ``args``) the plan may not use;
    each such action gets a static ``forbid`` predicate in its precondition.
    """
    names = NameTable()
    facts = sorted(set(world.init if init is None else init))
    if objects is not None:
        facts = [a for a in facts if objects.issuperset(a.args)]
    predicates = dict(library.predicates())
    for atom in facts:
        predicates.setdefault(atom.predicate, len(atom.args))
    for atom in atoms_of(goal):
        if atom.predicate not in predicates:
            raise GoalError(f"goal predicate {atom.predicate!r} in {atom} is unknown; "
                            f"{format_choices(atom.predicate, predicates, 'predicates')}")
        for arg in atom.args:
            if arg not in world.instances:
                raise GoalError(f"unknown object {arg!r} in goal {atom}; "
                                f"{format_choices(arg, world.instances, 'instances')}")
        if len(atom.args) != predicates[atom.predicate]:
            raise GoalError(f"goal atom {atom} has {len(atom.args)} arguments; "
                            f"{atom.predicate!r} takes {predicates[atom.predicate]}")

    disjunctive = _uses_disjunction(goal) or any(
        _uses_disjunction(a.precondition) for a in library.actions.values())
    req = ":strips :typing :negative-preconditions" + (
        " :disjunctive-preconditions" if disjunctive else "")

    type_lines = []
    for cls, parent in world.classes.items():
        parent_token = names.encode("t", parent) if parent else "object"
        type_lines.append(f"    {names.encode('t', cls)} - {parent_token}")
    pred_lines = []
    for pred, arity in predicates.items():
        args = " ".join(f"?x{i} - object" for i in range(arity))
        pred_lines.append(f"    ({names.encode('p', pred)}{' ' + args if args else ''})")

    forbidden: dict[str, list[tuple[str, ...]]] = {}
    for g in exclude:
        library.action(g.action)
        if objects is not None and not objects.issuperset(g.args):
            continue  # a grounding over pruned objects cannot occur in this task anyway
        forbidden.setdefault(g.action, []).append(tuple(g.args))
    forbid_init: list[str] = []
    action_texts = []
    for action in library.actions.values():
        params = " ".join(f"{names.variable(p.variable)} - {names.encode('t', p.type)}"
                          for p in action.parameters)
        pre = _formula(action.precondition, names, names.variable)
        if action.name in forbidden:
            token = names.encode("f", action.name)
            pred_lines.append(f"    ({token} "
                              + " ".join(f"?x{i} - object" for i in range(len(action.parameters)))
                              + ")")
            arg_vars = " ".join(names.variable(p.variable) for p in action.parameters)
            pre = f"(and {pre} (not ({token} {arg_vars})))"
            for ground_args in forbidden[action.name]:
                forbid_init.append(f"    ({token} " + " ".join(names.encode("o", a)
                                                              for a in ground_args) + ")")
        eff = _literals(action.effect, names, names.variable)
        action_texts.append(
            f"  (:action {names.encode('a', action.name)}\n"
            f"    :parameters ({params})\n"
            f"    :precondition {pre}\n"
            f"    :effect {eff})")

    domain = (
        "(define (domain costeer)\n"
        f"  (:requirements {req})\n"
        "  (:types\n" + "\n".join(type_lines) + ")\n"
        "  (:predicates\n" + "\n".join(pred_lines) + ")\n"
        + "\n".join(action_texts) + ")\n"
    )

    def obj(name: str) -> str:
        return names.encode("o", name)

    object_lines = "\n".join(f"    {obj(i.name)} - {names.encode('t', i.class_name)}"
                             for i in world.instances.values()
                             if objects is None or i.name in objects)
    init_text = "\n".join([f"    {_formula(a, names, obj)}" for a in facts] + forbid_init)
    problem = (
        "(define (problem costeer-task) (:domain costeer)\n"
        "  (:objects\n" + object_lines + ")\n"
        "  (:init\n" + init_text + ")\n"
        f"  (:goal {_formula(goal, names, obj)}))\n"
    )
    return PddlTask(domain, problem, names)
