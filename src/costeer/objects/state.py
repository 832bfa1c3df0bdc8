"""An object's measured state, where it starts, and the facts the template reads from it.

The simulator (or, on a real robot, perception and encoders) supplies :class:`ObjectState`
values: the object's pose, its joint positions and velocities and its latches. Everything
else (start states from the world's facts, ``(enclosed X)``, ``(on OBJ SURFACE)``) is the
template's data evaluated here, without the simulator.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from costeer.geometry import Pose
from costeer.objects.model import ObjectModel, Support
from costeer.objects.shapes import link_poses
from costeer.world import Atom

__all__ = [
    "ObjectState",
    "fact_predicates",
    "initial_state",
    "object_facts",
    "resting_on",
    "rests_on",
]


@dataclass(frozen=True)
class ObjectState:
    """One object as measured now."""

    T_world_object: Pose
    joints_q: Mapping[str, float] = field(default_factory=dict)
    """Hinge [rad] and slide [m] positions by joint name."""
    joints_qd: Mapping[str, float] = field(default_factory=dict)
    """Their velocities [rad/s, m/s]."""
    latched: Mapping[str, bool] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in ("joints_q", "joints_qd", "latched"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))


def initial_state(model: ObjectModel, init: Iterable[Atom]
                  ) -> tuple[dict[str, float], dict[str, bool]]:
    """Joint positions and latch states at the start, as the world's initial facts say.

    Each fact rule applies its ``if_true`` or ``if_false`` state; joints no rule names start
    at 0, latches no rule names start engaged when their joint starts below ``catch_below``.
    """
    facts = set(init)
    joints: dict[str, float] = {j.name: 0.0 for j in model.joints}
    latched: dict[str, bool] = {}
    for rule in model.facts:
        state = rule.if_true if Atom(rule.predicate, (model.instance,)) in facts else \
            rule.if_false
        joints.update({k: float(v) for k, v in state.joints.items()})
        latched.update(state.mechanisms)
    for latch in model.latches():
        latched.setdefault(latch.name, joints[latch.joint] < float(latch.catch_below))
    return joints, latched


def fact_predicates(models: Iterable[ObjectModel]) -> frozenset[str]:
    """The predicates the templates read back (``enclosed``)."""
    return frozenset(rule.predicate for m in models for rule in m.facts)


def object_facts(model: ObjectModel, state: ObjectState) -> set[Atom]:
    """The template's facts ``(predicate INSTANCE)`` that hold in ``state``."""
    env = {**model.params, **state.joints_q,
           **{name: 1.0 if on else 0.0 for name, on in state.latched.items()}}
    return {Atom(rule.predicate, (model.instance,)) for rule in model.facts
            if rule.holds.holds(env)}


def rests_on(T_world_obj: Pose, T_world_link: Pose, support: Support) -> bool:
    """True when an object's origin (its bottom centre) rests on ``support``."""
    p = T_world_link.inverse().transform_point(T_world_obj.translation_m)
    x0, x1 = (float(v) for v in support.x_m)
    y0, y1 = (float(v) for v in support.y_m)
    if not (x0 <= p[0] <= x1 and y0 <= p[1] <= y1
            and abs(p[2] - float(support.z_m)) < float(support.tolerance_m)):
        return False
    if support.max_tilt_rad is None:
        return True
    up = T_world_link.rotation.T @ T_world_obj.axis("z")
    return bool(up[2] > np.cos(float(support.max_tilt_rad)))


def resting_on(obj: str, models: Mapping[str, ObjectModel],
               states: Mapping[str, ObjectState]) -> list[str]:
    """The instances whose supports ``obj`` rests on now."""
    T_obj = states[obj].T_world_object
    out = []
    for name, model in models.items():
        if name == obj or not model.supports or name not in states:
            continue
        poses = link_poses(model, states[name].T_world_object, states[name].joints_q)
        if any(rests_on(T_obj, poses[s.link], s) for s in model.supports):
            out.append(name)
    return out
