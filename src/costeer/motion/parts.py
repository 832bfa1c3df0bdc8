"""Doors and drawers during a whole-SCT check: where the plan's motions and effects leave them.

A check walks the states before anything moves, so it must predict the joints of the jointed
parts (a cupboard's door, a drawer) as execution will find them. Two things move them:

- **The hand that holds them.** A Cartesian state whose target is on an object, entered
  with the fingers closed and touching a moving link of that object (the hand has pinched
  the drawer's handle), carries the link's joint along: the hand's origin moves rigidly
  with the link, so the joint's new value is the one that follows it (the angle the hand
  turned about a hinge's axis, its travel along a slide's), within the joint's range. A
  swing of 1.5 rad leaves the door at 1.5 rad, whatever the template's fact rule says.
- **The block effects.** An effect that makes a template fact, such as ``(open X)`` or
  ``(enclosed X)``, true or false where the joints say otherwise (a button press releases
  the microwave's latch: its spring opens the door) puts the joints where the fact rule's
  ``if_true`` / ``if_false`` state has them. Joints that already agree with the fact (a
  door swung open by the hand) stay where the motion left them.

Loose objects resting on a support of a moving link ride along (a mug in a drawer that is
pushed shut): :meth:`MovingParts.riders` gives each one's motion.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.model import KinematicModel, Obstacle
from costeer.objects import ObjectModel
from costeer.objects.shapes import link_poses, moving_links, shapes_at
from costeer.objects.state import ObjectState, initial_state, object_facts, rests_on
from costeer.world import Atom

__all__ = ["MovingParts"]

_TOUCH_M = 0.04
"""A robot geometry this close to a moving link at a state's entry counts as holding it
(with the fingers closed). The model's fingers are open (8 cm apart on the Panda), so a
pinched 12 mm bar is 3.4 cm from each."""
_RIDE_M = 0.03
"""A loose object this far above a moving support still rides on it (placed from above)."""


class MovingParts:
    """The jointed parts of a world's objects and their joint values during a check."""

    def __init__(self, world: Any, collisions: bool = True):
        from costeer.objects import object_models

        self.world = world
        self.facts = set(world.init)
        self.models: dict[str, ObjectModel] = {
            n: m for n, m in object_models(world).items() if not m.is_free and moving_links(m)}
        self.collisions = collisions
        self.joints: dict[str, dict[str, float]] = {}
        self.latched: dict[str, dict[str, bool]] = {}
        for name, m in self.models.items():
            self.joints[name], self.latched[name] = initial_state(m, self.facts)
        self._shapes: dict[str, list[Obstacle]] | None = None
        self._links: dict[str, str] = {}
        """Obstacle name -> link of its shape."""

    def pose(self, name: str) -> Pose:
        pose = self.world.instances[name].pose
        return pose if pose is not None else Pose.identity()

    def values(self) -> tuple[tuple[str, str, float], ...]:
        """(instance, joint, value) of every tracked joint now."""
        return tuple((n, j, round(v, 4)) for n in sorted(self.joints)
                     for j, v in sorted(self.joints[n].items()))

    def shapes(self) -> dict[str, list[Obstacle]]:
        """The moving links' collision shapes by instance, at the joints now."""
        if not self.collisions:
            return {}
        if self._shapes is None:
            self._shapes, self._links = {}, {}
            for name, m in self.models.items():
                movers = moving_links(m)
                for s in shapes_at(m, self.pose(name), self.joints[name]):
                    if s.link in movers:
                        self._shapes.setdefault(name, []).append(
                            Obstacle(s.name, s.kind, s.size_m, s.T_world_shape))
                        self._links[s.name] = s.link
        return self._shapes

    # -- what moves the joints ---------------------------------------------------------------
    def held_link(self, model: KinematicModel, q: np.ndarray, instance: str | None
                  ) -> str | None:
        """The moving link of ``instance`` the robot touches at ``q`` (shapes registered)."""
        if instance not in self.models:
            return None
        self.shapes()
        for _d, a, b in model.distances(q, _TOUCH_M):
            for label, other in ((a, b), (b, a)):
                name = label.removeprefix("world:")
                robot_part = not other.startswith("world:") and ":held/" not in other
                if label.startswith("world:") and name in self._links and robot_part \
                        and name.startswith(f"{instance}/"):
                    return self._links[name]
        return None

    def carry(self, instance: str, link: str, p0_w: np.ndarray, p1_w: np.ndarray
              ) -> dict[str, Pose]:
        """Move the joint under ``link`` so that a point rigid with it goes from ``p0_w`` to
        ``p1_w`` (as near as the joint allows); returns the moved links' pose changes."""
        m = self.models[instance]
        by_name = {k.name: k for k in m.links}
        k = by_name[link]
        while k.joint is None and k.parent is not None:
            k = by_name[k.parent]
        j = k.joint
        if j is None or j.kind not in ("hinge", "slide"):
            return {}
        q = self.joints[instance].get(j.name, 0.0)
        # the joint's frame: the link's pose with its own joint at 0
        at_zero = {**self.joints[instance], j.name: 0.0}
        T_joint = link_poses(m, self.pose(instance), at_zero)[k.name]
        axis = np.array([float(v) for v in j.axis])
        axis = T_joint.rotation @ (axis / np.linalg.norm(axis))
        if j.kind == "slide":
            dq = float(axis @ (np.asarray(p1_w) - np.asarray(p0_w)))
        else:
            o = T_joint.translation_m
            v0, v1 = (np.asarray(p) - o for p in (p0_w, p1_w))
            v0, v1 = v0 - (v0 @ axis) * axis, v1 - (v1 @ axis) * axis
            if min(np.linalg.norm(v0), np.linalg.norm(v1)) < 0.01:
                return {}  # the point is on the axis: it tells nothing about the turn
            dq = math.atan2(float(axis @ np.cross(v0, v1)), float(v0 @ v1))
        lo, hi = (float(v) for v in j.range) if j.range is not None else (-math.inf, math.inf)
        return self._set(instance, {**self.joints[instance],
                                    j.name: float(np.clip(q + dq, lo, hi))},
                         self.latched[instance])

    def apply(self, effect: Iterable[Any]) -> dict[str, Pose]:
        """Apply a block's effect; joints that contradict a template fact go to its rule's
        state. Returns the moved links' pose changes (``link key -> T_new @ T_old^-1``)."""
        changed = False
        for lit in effect or ():
            (self.facts.add if lit.positive else self.facts.discard)(lit.atom)
            changed = True
        moved: dict[str, Pose] = {}
        if not changed:
            return moved
        for name, m in self.models.items():
            state = ObjectState(self.pose(name), self.joints[name], {}, self.latched[name])
            now = object_facts(m, state)
            joints, latched = dict(self.joints[name]), dict(self.latched[name])
            for rule in m.facts:
                atom = Atom(rule.predicate, (name,))
                want = atom in self.facts
                if want == (atom in now):
                    continue
                start = rule.if_true if want else rule.if_false
                joints.update({k: float(v) for k, v in start.joints.items()})
                latched.update(start.mechanisms)
            if joints != self.joints[name] or latched != self.latched[name]:
                moved.update(self._set(name, joints, latched))
        return moved

    def _set(self, name: str, joints: Mapping[str, float], latched: Mapping[str, bool]
             ) -> dict[str, Pose]:
        m = self.models[name]
        before = link_poses(m, self.pose(name), self.joints[name])
        self.joints[name], self.latched[name] = dict(joints), dict(latched)
        after = link_poses(m, self.pose(name), self.joints[name])
        self._shapes = None
        return {f"{name}/{k}": after[k] @ before[k].inverse() for k in moving_links(m)
                if not np.allclose(after[k].as_matrix(), before[k].as_matrix(), atol=1e-9)}

    def riders(self, moved: Mapping[str, Pose], loose: Mapping[str, Pose]) -> dict[str, Pose]:
        """The loose objects (``loose``: instance -> pose at rest) on a support of a moved
        link, each with its new pose."""
        out: dict[str, Pose] = {}
        for key, T_delta in moved.items():
            name, link = key.split("/", 1)
            m = self.models[name]
            T_link_new = link_poses(m, self.pose(name), self.joints[name])[link]
            T_link_old = T_delta.inverse() @ T_link_new
            for support in m.supports:
                if support.link != link:
                    continue
                wide = replace(support, tolerance_m=max(float(support.tolerance_m), _RIDE_M))
                for obj, T_obj in loose.items():
                    if obj not in out and rests_on(T_obj, T_link_old, wide):
                        out[obj] = T_delta @ T_obj
        return out
