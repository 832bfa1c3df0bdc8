"""Symbolic facts read from the simulation's ground truth (owned by execution).

Used by ``costeer run`` for two things: to check that the final symbolic state agrees with
the physics, and to estimate the symbolic state when a state fails and execution replans
(a real robot would get these from perception). Predicates of the kitchen library:

- ``(on OBJ SURFACE)``: a free object rests on a table top or a microwave's cavity floor;
- ``(enclosed MICROWAVE)``: the door is latched or within 0.1 rad of shut;
- ``(grasped OBJ ROBOT)``: a free object touches the robot and rests on no surface;
- ``(free ROBOT)``: the robot grasps nothing.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from costeer.objects.state import fact_predicates, object_facts, resting_on
from costeer.world.facts import Atom

if TYPE_CHECKING:
    from costeer.sim.simulation import Simulation

__all__ = ["BASE_PREDICATES", "checked_predicates", "facts_from_truth"]

BASE_PREDICATES = frozenset({"on", "grasped", "free"})
"""The predicates decided for every scene; templates add their own (``enclosed``)."""


def checked_predicates(sim: Simulation) -> frozenset[str]:
    """The predicates :func:`facts_from_truth` decides; other facts are carried over."""
    return BASE_PREDICATES | fact_predicates(sim.object_models().values())


def facts_from_truth(sim: Simulation, keep: frozenset[Atom] = frozenset()) -> frozenset[Atom]:
    """The kitchen facts that hold in the simulation now, plus ``keep``'s other predicates."""
    truth = sim.truth
    models = sim.object_models()
    states = sim.object_states()
    movable = [n for n, m in models.items() if m.is_free]
    checked = checked_predicates(sim)
    facts = {a for a in keep if a.predicate not in checked}
    for name, model in models.items():
        facts |= object_facts(model, states[name])
    for robot in sim.scene.robots:
        held = False
        for obj in movable:
            support = resting_on(obj, models, states)
            for s in support:
                facts.add(Atom("on", (obj, s)))
            if not support and truth.in_contact(obj, robot):
                facts.add(Atom("grasped", (obj, robot)))
                held = True
        if not held:
            facts.add(Atom("free", (robot,)))
    return frozenset(facts)
