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

from costeer.world.facts import Atom

if TYPE_CHECKING:
    from costeer.sim.simulation import Simulation

__all__ = ["CHECKED_PREDICATES", "facts_from_truth"]

CHECKED_PREDICATES = frozenset({"on", "enclosed", "grasped", "free"})
"""The predicates :func:`facts_from_truth` decides; other facts are carried over."""
SHUT_RAD = 0.1


def facts_from_truth(sim: Simulation, keep: frozenset[Atom] = frozenset()) -> frozenset[Atom]:
    """The kitchen facts that hold in the simulation now, plus ``keep``'s other predicates."""
    truth = sim.truth
    objects = sim.scene.objects
    movable = [n for n, o in objects.items() if "free_joint" in o.parts]
    surfaces = [n for n, o in objects.items() if o.model in ("_table", "_microwave")]
    facts = {a for a in keep if a.predicate not in CHECKED_PREDICATES}
    for name, built in objects.items():
        if built.model == "_microwave" and (truth.latched(name)
                                            or truth.door_angle_rad(name) < SHUT_RAD):
            facts.add(Atom("enclosed", (name,)))
    for robot in sim.scene.robots:
        held = False
        for obj in movable:
            support = [s for s in surfaces if truth.is_on(obj, s)]
            for s in support:
                facts.add(Atom("on", (obj, s)))
            if not support and truth.in_contact(obj, robot):
                facts.add(Atom("grasped", (obj, robot)))
                held = True
        if not held:
            facts.add(Atom("free", (robot,)))
    return frozenset(facts)
