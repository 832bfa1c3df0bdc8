"""The main job as one composable function: files -> plan -> SCT, with timings.

Used by ``costeer plan``, ``costeer run``, the benchmarks and the UI, so that they all load,
validate and plan the same way.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

from costeer.cat import CatLibrary, for_world, load_library, validate
from costeer.errors import GoalError, SourceLocation, format_choices
from costeer.sct import SCT, generate, known_operations
from costeer.symbolic import GroundedAction, PlanResult, plan
from costeer.world import Atom, Formula, World, WorldState, atoms_of, load_world, parse_formula
from costeer.world.facts import MAX_FORMULA_LENGTH, ParseError

__all__ = ["PlannedTask", "Timings", "clip", "load_inputs", "parse_goal", "plan_task"]


def clip(text: str, limit: int = 120) -> str:
    """``text`` cut to ``limit`` characters with a count of what was left out, for messages
    that quote what a user typed (a 20,000-character goal is not echoed whole)."""
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text) - limit} more characters)"


@dataclass(frozen=True)
class Timings:
    """Seconds per stage, as the CATs paper's Table III splits them."""

    domain_s: float
    """Domain generation: rendering PDDL from the CATs and translating it."""
    search_s: float
    sct_s: float

    @property
    def plan_s(self) -> float:
        return self.domain_s + self.search_s

    @property
    def total_s(self) -> float:
        return self.domain_s + self.search_s + self.sct_s

    def to_dict(self) -> dict[str, float]:
        return {"domain_s": self.domain_s, "search_s": self.search_s, "sct_s": self.sct_s,
                "total_s": self.total_s}


@dataclass(frozen=True)
class PlannedTask:
    """A planned goal: the plan result and, when a plan exists, its SCT."""

    world: World
    library: CatLibrary
    result: PlanResult
    sct: SCT | None
    timings: Timings

    @property
    def found(self) -> bool:
        return self.result.found


def load_inputs(world_path: str | Path, cats_dir: str | Path) -> tuple[World, CatLibrary,
                                                                      list[str]]:
    """Load and cross-check a world file, its robots' specs and a CAT library; return
    warnings too.

    The library is narrowed to the actions whose object class the world declares (a shared
    library serves worlds with and without bottles; see ``costeer.cat.for_world``). Every
    physical object gets its template's frames and parameter defaults
    (``costeer.objects.with_templates``); one without a template is an :class:`InputError`.
    """
    from costeer.objects import with_templates
    from costeer.robot.models import check_link_frames, world_robot_specs

    world = with_templates(load_world(world_path))
    specs = world_robot_specs(world)  # an unknown robot or a bad spec file is bad input (exit 2)
    check_link_frames(world, specs)  # so is a frame on a link the robot does not have
    library, _unused = for_world(load_library(cats_dir), world)
    warnings = validate(library, world, known_operations())
    return world, library, warnings


def parse_goal(text: str, world: World, library: CatLibrary | None = None,
               source: str = "--goal") -> Formula:
    """Parse a goal given by a user and check its objects (and predicates) exist.

    Goals longer than :data:`~costeer.world.facts.MAX_FORMULA_LENGTH` characters or nested
    deeper than :data:`~costeer.world.facts.MAX_NESTING` are bad input (the limits).
    """
    if len(text) > MAX_FORMULA_LENGTH:
        raise GoalError(f"the goal is {len(text)} characters long; the limit is "
                        f"{MAX_FORMULA_LENGTH}", SourceLocation(source))
    try:
        goal = parse_formula(text)
    except ParseError as exc:
        raise GoalError(f"{exc} (in {clip(text)!r})",
                        SourceLocation(source, 1, exc.offset + 1)) from None
    predicates = set(library.predicates()) | {a.predicate for a in world.init} \
        if library is not None else None
    for atom in atoms_of(goal):
        for arg in atom.args:
            if arg not in world.instances:
                raise GoalError(f"unknown object {clip(arg)!r} in goal {clip(str(atom))}; "
                                f"{format_choices(arg, world.instances, 'instances')}",
                                SourceLocation(source, 1, text.find(arg) + 1))
        if predicates is not None and atom.predicate not in predicates:
            raise GoalError(f"unknown predicate {clip(atom.predicate)!r} in goal "
                            f"{clip(str(atom))}; "
                            f"{format_choices(atom.predicate, predicates, 'predicates')}",
                            SourceLocation(source, 1, text.find(atom.predicate) + 1))
    return goal


def _symmetric(sct: SCT, world: World, facts: frozenset[Atom],
               q_start: Mapping[str, Mapping[str, float]] | None) -> SCT:
    """The SCT with a symmetric object's grasp turned to a copy the arm reaches clear of the
    scene (:mod:`costeer.motion.symmetric_grasp`); imported only when a symmetric set is
    used. ``facts``, ``q_start``: the state the plan starts from (a replan's doors as they
    are, the arms as measured)."""
    from costeer.motion.symmetric_grasp import choose_symmetric_grasps, symmetric_sets

    if not symmetric_sets(sct, world):
        return sct
    return choose_symmetric_grasps(sct, world,
                                   facts=None if facts == frozenset(world.init) else facts,
                                   q_start=q_start)


def _shortfall(sct: SCT, world: World) -> SCT:
    """The SCT with each insertion that may stop short stopped where the arm reaches
    (:mod:`costeer.motion.shortfall`); imported only when a state allows it."""
    if not any(s.keywords.get("shortfall") for s in sct.states):
        return sct
    from costeer.motion.shortfall import choose_shortfalls

    return choose_shortfalls(sct, world)


def _exhausted(exclude: tuple[GroundedAction, ...], excluded: set[str], library: CatLibrary,
               world: World) -> list[GroundedAction]:
    """The groundings the planner must avoid: those whose every variant (the authored sets
    and each declared alternative, :mod:`costeer.sct.alternatives`) is excluded."""
    from costeer.sct.alternatives import variants

    out: list[GroundedAction] = []
    for g in exclude:
        base = g.base
        if base not in out and all(str(v) in excluded for v in variants(library, world, base)):
            out.append(base)
    return out


def _alternatives(sct: SCT, library: CatLibrary, world: World, state: WorldState,
                  excluded: set[str], q_start: Mapping[str, Mapping[str, float]] | None
                  ) -> SCT:
    """The SCT with each set that declares alternatives replaced by the first one the arm
    reaches (:mod:`costeer.motion.alternative_sets`), skipping excluded variants; imported
    only when a plan uses such a set."""
    from costeer.sct.alternatives import has_alternatives

    if not has_alternatives(sct.plan, library, world):
        return sct
    from costeer.motion.alternative_sets import choose_alternative_sets

    return choose_alternative_sets(sct, library, world, state, excluded, q_start)


def plan_task(world: World, library: CatLibrary, goal: Formula | str | None = None,
              state: WorldState | None = None, timeout_s: float = 30.0,
              exclude: Iterable[GroundedAction] = (),
              q_start: Mapping[str, Mapping[str, float]] | None = None) -> PlannedTask:
    """Plan ``goal`` from ``state`` (default: the world's initial state) and build the SCT.

    ``q_start``: where the robots are, by instance and position name (a replan's measured
    arm joints and fingers; default home): the grasp screens judge the sets' motions from
    there, as execution will start them."""
    if isinstance(goal, str):
        goal = parse_goal(goal, world, library)
    state = state or WorldState.initial(world)
    facts: frozenset[Atom] = state.facts
    exclude = tuple(exclude)
    excluded = {str(g) for g in exclude}
    result = plan(library, world, goal, facts, timeout_s=timeout_s,
                  exclude=_exhausted(exclude, excluded, library, world))
    sct = None
    sct_s = 0.0
    if result.found:
        t0 = time.perf_counter()
        sct = generate(result.steps, library, world, state, goal=result.goal)
        sct = _symmetric(sct, world, facts, q_start)
        sct = _alternatives(sct, library, world, state, excluded, q_start)
        sct = _shortfall(sct, world)
        sct_s = time.perf_counter() - t0
    timings = Timings(result.timings.domain_s, result.timings.search_s, sct_s)
    return PlannedTask(world, library, result, sct, timings)
