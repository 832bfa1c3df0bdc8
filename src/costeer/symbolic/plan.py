"""Plan a goal with Fast Downward and map the plan back to grounded CATs.

"No plan" is a normal result (:attr:`PlanResult.found` is False) with a reason: a goal
literal that no action can make true, or an exhausted search space. Planner crashes and
timeouts raise :class:`~costeer.errors.PlannerError`.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

from costeer.cat.library import CatLibrary
from costeer.errors import GoalError, PlannerError
from costeer.symbolic import fast_downward
from costeer.symbolic.pddl import PddlTask, render
from costeer.symbolic.relevance import relevant_objects, validate_plan
from costeer.world.facts import Atom, Formula, Literal, evaluate, literals_of_effect
from costeer.world.model import World

__all__ = ["GroundedAction", "PlanResult", "PlanTimings", "explain_unreachable", "plan"]


@dataclass(frozen=True, order=True)
class GroundedAction:
    """A CAT with its parameters bound to instances, in parameter order."""

    action: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.action}({', '.join(self.args)})"

    def to_dict(self) -> dict[str, object]:
        return {"action": self.action, "args": list(self.args)}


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
    if prune:
        for hops in (1, 2):
            keep = relevant_objects(world, goal, facts, hops)
            if len(keep) < len(world.instances) and keep not in object_sets:
                object_sets.append(keep)
    object_sets.append(None)
    result: PlanResult | None = None
    attempts = 0
    for objects in object_sets:
        attempts += 1
        result = _plan_once(library, world, goal, facts, timeout_s, exclude, search_config,
                            objects)
        total = PlanTimings(total.render_s + result.timings.render_s,
                            total.translate_s + result.timings.translate_s,
                            total.search_s + result.timings.search_s)
        if result.found and objects is not None and validate_plan(
                library, world, facts, result.steps, goal) is not None:
            continue  # cannot happen without quantifiers; kept as a guard for the full task
        if result.found or objects is None:
            break
    assert result is not None
    return replace(result, timings=total, attempts=attempts)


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
            f"the goal is unreachable even ignoring delete effects ({why})")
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
