"""Plan a goal with Fast Downward and map the plan back to grounded CATs.

"No plan" is a normal result (:attr:`PlanResult.found` is False) with a reason: a goal
literal that no action can make true, or an exhausted search space. Planner crashes and
timeouts raise :class:`~costeer.errors.PlannerError`.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

from costeer.cat.library import CatLibrary
from costeer.errors import GoalError, PlannerError, PlannerTimeout
from costeer.symbolic import fast_downward
from costeer.symbolic.pddl import PddlTask, render
from costeer.symbolic.projection import render_projection
from costeer.symbolic.relevance import relevant_objects, validate_plan
from costeer.world.facts import (
    And,
    Atom,
    Formula,
    Literal,
    Not,
    evaluate,
    literals_of_effect,
)
from costeer.world.model import World

__all__ = ["GroundedAction", "PlanResult", "PlanTimings", "explain_unreachable", "plan"]


@dataclass(frozen=True, order=True)
class GroundedAction:
    """A CAT with its parameters bound to instances, in parameter order."""

    action: str
    args: tuple[str, ...]
    sets: tuple[tuple[str, str, str], ...] = ()
    """Alternative object-robot sets this grounding uses: ``(instance, set, alternative)``
    reads "where the CAT uses ``instance.sets.set``, use ``instance.sets.alternative``"
    (a set's ``alternatives`` entry, :mod:`costeer.sct.alternatives`). Empty: the sets the
    CAT names. The planner sees only ``action`` and ``args``."""

    def __str__(self) -> str:
        using = "".join(f" using {i}.sets.{alt}" for i, _s, alt in self.sets)
        return f"{self.action}({', '.join(self.args)}){using}"

    @property
    def base(self) -> GroundedAction:
        """The grounding with the sets the CAT names (what the planner plans with)."""
        return GroundedAction(self.action, self.args) if self.sets else self

    def to_dict(self) -> dict[str, object]:
        out: dict[str, object] = {"action": self.action, "args": list(self.args)}
        if self.sets:
            out["sets"] = [list(s) for s in self.sets]
        return out


@dataclass(frozen=True)
class PlanTimings:
    """Wall-clock seconds of each planning stage."""

    render_s: float = 0.0
    translate_s: float = 0.0
    search_s: float = 0.0

    @property
    def domain_s(self) -> float:
        """Domain generation: rendering the PDDL and translating it for the search."""
        return self.render_s + self.translate_s

    @property
    def total_s(self) -> float:
        return self.render_s + self.translate_s + self.search_s


@dataclass(frozen=True)
class PlanResult:
    """The outcome of planning: the grounded CATs, or no plan and why."""

    steps: tuple[GroundedAction, ...]
    found: bool
    reason: str = ""
    goal: Formula | None = None
    task: PddlTask | None = field(default=None, repr=False)
    timings: PlanTimings = PlanTimings()
    expanded: int | None = None
    objects: int = 0
    """Number of objects in the task that was finally planned (after pruning)."""
    attempts: int = 1
    """Planner calls made: pruned tasks that had no plan, then the one that answered."""


def explain_unreachable(library: CatLibrary, world: World, goal: Formula,
                        facts: Iterable[Atom]) -> str | None:
    """A goal literal that no action of the library can make true, if there is one."""
    try:  # a conjunction of literals, like an effect; other goals get no explanation
        lits = literals_of_effect(goal)
    except ValueError:
        return None
    facts = set(facts)
    for lit in lits:
        if (lit.atom in facts) == lit.positive:
            continue
        if not any(_can_achieve(library, world, lit)):
            verb = "add" if lit.positive else "delete"
            return f"no action of the library can {verb} {lit.atom} (goal literal {lit})"
    return None


def _can_achieve(library: CatLibrary, world: World, lit: Literal) -> Iterable[bool]:
    for action in library.actions.values():
        types = {p.variable: p.type for p in action.parameters}
        for eff in action.effect:
            if eff.positive != lit.positive or eff.atom.predicate != lit.atom.predicate:
                continue
            if len(eff.atom.args) != len(lit.atom.args):
                continue
            binding: dict[str, str] = {}
            ok = True
            for var, obj in zip(eff.atom.args, lit.atom.args, strict=True):
                inst = world.instances.get(obj)
                if inst is None or not world.is_subclass(inst.class_name, types[var]):
                    ok = False
                    break
                if binding.setdefault(var, obj) != obj:
                    ok = False
                    break
            yield ok


def plan(library: CatLibrary, world: World, goal: Formula | None = None,
         facts: Iterable[Atom] | None = None, timeout_s: float = 30.0,
         exclude: Iterable[GroundedAction] = (),
         search_config: str = fast_downward.DEFAULT_SEARCH, prune: bool = True) -> PlanResult:
    """Plan ``goal`` (default: the world's goal) from ``facts`` (default: the world's init).

    ``exclude`` forbids grounded actions, for backtracking when a grounding proved infeasible.
    With ``prune`` the task is first restricted to the objects near the goal
    (:mod:`costeer.symbolic.relevance`); when that has no plan, the restriction widens and
    finally the full task is planned, so pruning never loses a plan.
    """
    goal = goal if goal is not None else world.goal
    if goal is None:
        raise GoalError(f"{world.source}: no goal given and the world file has no 'goal'")
    facts = frozenset(world.init if facts is None else facts)
    exclude = tuple(exclude)
    if evaluate(goal, facts):
        t0 = time.perf_counter()
        task = render(library, world, goal, facts, exclude=exclude)
        return PlanResult((), True, "the goal already holds", goal, task,
                          PlanTimings(render_s=time.perf_counter() - t0),
                          objects=len(world.instances))
    total = PlanTimings()
    object_sets: list[set[str] | None] = []
    proof_sets: list[set[str]] = []
    if prune:
        for hops in (0, 1, 2):
            keep = relevant_objects(world, goal, facts, hops)
            # a restriction to more than half the objects costs, when it fails, about what
            # the full task costs, and its projection more: it is not tried
            if 2 * len(keep) <= len(world.instances) and keep not in proof_sets:
                proof_sets.append(keep)
                if hops:
                    object_sets.append(keep)
    object_sets.append(None)
    result: PlanResult | None = None
    attempts = 0
    for objects in object_sets:
        if objects is None and attempts == 0 and proof_sets:
            # pruning had nothing to try (the goal's objects touch everything): before the
            # full search, which grows exponentially with the objects, try the proof
            proved, timings = _prove_unreachable(library, world, goal, facts, timeout_s,
                                                 exclude, search_config, proof_sets, None)
            total = _add(total, timings)
            if proved is not None:
                result = _plan_once(library, world, goal, facts, timeout_s, exclude,
                                    search_config, proved)
                total = _add(total, result.timings)
                if not result.found:
                    attempts += 1
                    result = _proved(result, world, proved)
                    break
        attempts += 1
        result = _plan_once(library, world, goal, facts, timeout_s, exclude, search_config,
                            objects)
        total = _add(total, result.timings)
        if result.found and objects is not None and validate_plan(
                library, world, facts, result.steps, goal) is not None:
            continue  # cannot happen without quantifiers; kept as a guard for the full task
        if result.found or objects is None:
            break
        proved, timings = _prove_unreachable(library, world, goal, facts, timeout_s, exclude,
                                             search_config, proof_sets, objects)
        total = _add(total, timings)
        if proved is not None:
            result = _proved(result, world, proved)
            break
    assert result is not None
    return replace(result, timings=total, attempts=attempts)


def _mutex_reason(library: CatLibrary, world: World, goal: Formula, facts: frozenset[Atom],
                  objects: set[str] | None) -> str:
    """Name two goal literals that can never hold together, found by translating each pair
    on the goal's own objects (an explanation only: the caller's translation was the proof)."""
    generic = ("the goal's facts can never hold together (an invariant of the task, one of "
               "Fast Downward's mutex groups, allows at most one of them)")
    try:
        lits = literals_of_effect(goal)
    except ValueError:
        return generic
    if len(lits) > 8:
        return generic
    small = relevant_objects(world, goal, facts, 1)
    if objects is not None:
        small &= objects
    for a, b in itertools.combinations(lits, 2):
        pair = And((a.atom if a.positive else Not(a.atom), b.atom if b.positive else Not(b.atom)))
        task = render(library, world, pair, facts, objects=small)
        if fast_downward.translate(task.domain, task.problem)[1] == fast_downward.GOAL_MUTEX:
            return (f"the goal's {a} and {b} can never hold together (an invariant of the task, "
                    "one of Fast Downward's mutex groups, allows at most one of them)")
    return generic


def _add(a: PlanTimings, b: PlanTimings) -> PlanTimings:
    return PlanTimings(a.render_s + b.render_s, a.translate_s + b.translate_s,
                       a.search_s + b.search_s)


def _prove_unreachable(library: CatLibrary, world: World, goal: Formula,
                       facts: frozenset[Atom], timeout_s: float,
                       exclude: tuple[GroundedAction, ...], search_config: str,
                       proof_sets: list[set[str]], upto: set[str] | None,
                       ) -> tuple[set[str] | None, PlanTimings]:
    """The first object set (not larger than ``upto``) whose projection has no plan, which
    proves the full task has none (:mod:`costeer.symbolic.projection`). Each set is tried
    once: it is removed from ``proof_sets``. A projection search that runs out of time
    proves nothing and planning widens the task as before."""
    total = PlanTimings()
    for keep in [s for s in proof_sets if upto is None or len(s) <= len(upto)]:
        proof_sets.remove(keep)
        t0 = time.perf_counter()
        task = render_projection(library, world, goal, facts, keep, exclude)
        t1 = time.perf_counter()
        sas, _ = fast_downward.translate(task.domain, task.problem)
        t2 = time.perf_counter()
        if sas is None:
            return keep, _add(total, PlanTimings(t1 - t0, t2 - t1))
        try:
            outcome = fast_downward.search(sas, timeout_s=timeout_s / 3, config=search_config)
        except PlannerTimeout:
            total = _add(total, PlanTimings(t1 - t0, t2 - t1, time.perf_counter() - t2))
            continue
        total = _add(total, PlanTimings(t1 - t0, t2 - t1, outcome.seconds))
        if outcome.unsolvable:
            return keep, total
    return None, total


def _proved(result: PlanResult, world: World, keep: set[str]) -> PlanResult:
    """The no-plan result of the task over ``keep``, said of the whole world."""
    others = len(world.instances) - len(keep)
    return replace(result, reason=(
        f"{result.reason}; the other {others} objects cannot help: the task projected onto "
        f"these {len(keep)} ({_names(keep)}; every fact of the others forgotten) has no "
        "plan either"))


def _names(objects: set[str], most: int = 6) -> str:
    names = sorted(objects)
    return ", ".join(names[:most]) + (f" and {len(names) - most} more" if len(names) > most
                                      else "")


def _plan_once(library: CatLibrary, world: World, goal: Formula, facts: frozenset[Atom],
               timeout_s: float, exclude: tuple[GroundedAction, ...], search_config: str,
               objects: set[str] | None) -> PlanResult:
    n_objects = len(objects) if objects is not None else len(world.instances)
    t0 = time.perf_counter()
    task = render(library, world, goal, facts, exclude=exclude, objects=objects)
    t1 = time.perf_counter()
    sas, why = fast_downward.translate(task.domain, task.problem)
    t2 = time.perf_counter()
    if sas is None:
        reason = explain_unreachable(library, world, goal, facts) or (
            _mutex_reason(library, world, goal, facts, objects) if why == fast_downward.GOAL_MUTEX
            else f"the goal is unreachable even ignoring delete effects ({why})")
        return PlanResult((), False, reason, goal, task, PlanTimings(t1 - t0, t2 - t1),
                          objects=n_objects)
    outcome = fast_downward.search(sas, timeout_s=timeout_s, config=search_config)
    timings = PlanTimings(t1 - t0, t2 - t1, outcome.seconds)
    if outcome.plan is None:
        reason = explain_unreachable(library, world, goal, facts) or outcome.reason
        return PlanResult((), False, reason, goal, task, timings, outcome.expanded,
                          objects=n_objects)
    steps = []
    for tokens in outcome.plan:
        try:
            name = task.names.decode(tokens[0])
            args = tuple(task.names.decode(t) for t in tokens[1:])
        except KeyError as exc:
            raise PlannerError(f"Fast Downward returned a plan step {tokens} that does not "
                               f"decode: {exc}") from None
        steps.append(GroundedAction(name, args))
    return PlanResult(tuple(steps), True, "", goal, task, timings, outcome.expanded,
                      objects=n_objects)
