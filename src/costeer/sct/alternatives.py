"""A set's declared alternatives: other ways of doing the same grounded CAT.

A world file's object-robot set may name other sets of the same instance for the same robot
(``alternatives: [grasp_by_handle]``, ``docs/world-format.md``): a mug's grasp across its body
and, when that is out of reach (the handle towards the arm), its grasp by the handle. A CAT
names one set (``use cont.sets.grasp[rob] as gset``); a grounding (``GroundedAction``) may say
which alternative it uses instead (its ``sets``). Each grounding of a CAT then has
*variants*: the authored sets first, then each alternative in the order given. The planner
plans with the authored grounding; which variant the SCT uses is chosen after planning
(:mod:`costeer.motion.alternative_sets`), and a variant whose motion failed is excluded by
its own name (``... using red_mug.sets.grasp_by_handle``), so a replan tries the next one
before the planner gives up the grounding. Pure: no kinematics here.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from costeer.cat.library import CatLibrary
from costeer.world.model import World

__all__ = ["ALTERNATIVES_KEY", "VARIANT_ATTEMPTS", "alternatives_of", "groundings_tried",
           "has_alternatives", "set_uses", "variants"]

VARIANT_ATTEMPTS = 8
"""At most this many attempts (check) or recoveries (execution) per one counted against their
limit: the variants of one grounding, tried one at a time, count once."""

ALTERNATIVES_KEY = "alternatives"
"""The set entry that lists a set's alternatives (set names of the same instance)."""


def alternatives_of(world: World, instance: str, set_name: str, robot: str) -> tuple[str, ...]:
    """The alternatives the set ``instance.sets.set_name[robot]`` declares, in order."""
    inst = world.instances.get(instance)
    entries = inst.sets.get(set_name, {}).get(robot, {}) if inst is not None else {}
    value = entries.get(ALTERNATIVES_KEY, ())
    return tuple(str(v) for v in value) if isinstance(value, list | tuple) else ()


def set_uses(library: CatLibrary, world: World, step: Any) -> list[tuple[str, str, str]]:
    """(instance, set, robot) of each ``use P.sets.NAME[R]`` of the step's CAT, bound to its
    arguments (uses whose parameters do not bind are skipped: grounding reports them)."""
    action = library.action(step.action)
    binding = {p.name: a for p, a in zip(action.parameters, step.args, strict=False)}
    out = []
    for use in action.uses:
        path = use.ref.path
        if (len(path) == 3 and path[0] == ("attr", "sets") and path[1][0] == "attr"
                and path[2][0] == "index" and use.ref.root in binding
                and path[2][1] in binding):
            out.append((binding[use.ref.root], path[1][1], binding[path[2][1]]))
    return out


def variants(library: CatLibrary, world: World, step: Any) -> list[Any]:
    """The step's authored grounding (without ``sets``), then one variant per declared
    alternative of each set it uses, in order."""
    base = step.base if getattr(step, "sets", ()) else step
    out = [base]
    for instance, set_name, robot in set_uses(library, world, base):
        for alt in alternatives_of(world, instance, set_name, robot):
            out.append(replace(base, sets=((instance, set_name, alt),)))
    return out


def has_alternatives(plan: Any, library: CatLibrary, world: World) -> bool:
    """Whether a grounding of ``plan`` uses a set that declares alternatives."""
    return any(alternatives_of(world, *use)
               for step in plan for use in set_uses(library, world, step))


def groundings_tried(excluded: Any) -> int:
    """How many groundings ``excluded`` (plan entries) rules out, a grounding and its variants
    counting once: what the check's ``max_attempts`` and the executor's ``max_recoveries``
    count, so a mug's handle grasps do not use up the tries another mug would get."""
    return len({str(getattr(g, "base", g)) for g in excluded})
