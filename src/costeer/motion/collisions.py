"""Collision queries of a :class:`~costeer.motion.model.KinematicModel` (a mixin).

Distances, a fast collision test for sampling planners, and transient contact filters, all
on the model's scene-graph context, so that objects registered there at run time (a held
mug, see :mod:`costeer.motion.attached`) take part like the geometry the model was built
with. Geometry is named ``<body>:<name>``; the world's is ``world:<instance>/<geom>``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

import numpy.typing as npt

if TYPE_CHECKING:  # pydrake is read as untyped (pyproject.toml): these name what is meant
    from pydrake.geometry import GeometryId, SceneGraph, SceneGraphInspector
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.systems.framework import Context

    from costeer.geometry import Box

__all__ = ["CollisionQueries"]


class CollisionQueries:
    """Needs ``plant``, ``scene_graph``, ``context``, ``root_context`` and ``set_q``."""

    plant: MultibodyPlant
    scene_graph: SceneGraph
    context: Context
    """The plant's context (inside ``root_context``)."""
    root_context: Context
    """The diagram's context: the plant's and the scene graph's."""

    def set_q(self, q: npt.ArrayLike) -> None:
        raise NotImplementedError

    def _inspector(self) -> SceneGraphInspector:
        """The geometry inspector of this model's context (sees attached objects too)."""
        return self.plant.get_geometry_query_input_port().Eval(self.context).inspector()

    @property
    def _geometry_by_name(self) -> dict[str, GeometryId]:
        inspector = self._inspector()
        return {self._geometry_label(gid, inspector): gid
                for gid in inspector.GetAllGeometryIds()
                if inspector.GetProximityProperties(gid) is not None}

    def _geometry_label(self, gid: GeometryId,
                        inspector: SceneGraphInspector | None = None) -> str:
        inspector = inspector or self._inspector()
        body = self.plant.GetBodyFromFrameId(inspector.GetFrameId(gid))
        owner = body.name() if body is not None else "world"
        if owner == self.plant.world_body().name():
            owner = "world"
        return f"{owner}:{inspector.GetName(gid)}"

    @contextmanager
    def allow_contact(self, prefixes: Iterable[str], by: Iterable[str] = (),
                      bodies: Iterable[str] = ()) -> Iterator[None]:
        """Within the block, ignore robot contact with obstacles named ``<prefix>/...``.

        For a state meant to touch an object (press its button, hold it): the object's
        geometry leaves distance queries and minimum-distance constraints, then comes back.
        ``by``: only these held objects may touch it (a place: the mug on the cavity floor);
        ``bodies``: only the geometry of these robot bodies (the hand, its fingers) and the
        objects held on them may; with either, the arm's other links stay checked against
        it (the open door an elbow pushes). Both empty: every robot part may.
        """
        wanted = tuple(f"world:{p}/" for p in prefixes)
        by_name = self._geometry_by_name
        objects = [g for n, g in by_name.items() if n.startswith(wanted)] if wanted else []
        held = tuple(f":held/{h}/" for h in by)
        owners = frozenset(bodies)
        robot = [g for n, g in by_name.items() if not n.startswith("world:")
                 and ((not held and not owners) or any(h in n for h in held)
                      or n.split(":", 1)[0] in owners)]
        if not objects:
            yield
            return
        with self._excluded(robot, objects):
            yield

    @contextmanager
    def ignore_bodies(self, bodies: Iterable[str]) -> Iterator[None]:
        """Within the block, the geometry of these robot bodies (and the objects held on
        them) leaves distance queries and minimum-distance constraints: they see the arm's
        other links (a Cartesian path's posture, chosen clear of the scene while the hand's
        pose is the path's, :mod:`costeer.motion.cartesian`)."""
        owners = frozenset(bodies)
        by_name = self._geometry_by_name
        robot = [g for n, g in by_name.items() if not n.startswith("world:")
                 and n.split(":", 1)[0] in owners]
        if not robot:
            yield
            return
        with self._excluded(robot, list(by_name.values())):
            yield

    @contextmanager
    def _excluded(self, a: list[Any], b: list[Any]) -> Iterator[None]:
        """Within the block, no collision or distance query sees a pair of geometry ``a`` x
        ``b`` (a transient Drake collision filter, removed on exit)."""
        from pydrake.geometry import CollisionFilterDeclaration, GeometrySet

        manager = self.scene_graph.collision_filter_manager(
            self.scene_graph.GetMyMutableContextFromRoot(self.root_context))
        filter_id = manager.ApplyTransient(CollisionFilterDeclaration().ExcludeBetween(
            GeometrySet(a), GeometrySet(b)))
        try:
            yield
        finally:
            manager.RemoveDeclaration(filter_id)

    @contextmanager
    def keep_inside(self, link: str, box: Box) -> Iterator[None]:
        """Within the block, ``link``'s origin outside ``box`` counts as a collision.

        A workspace limit (a ``costeer.geometry.Box``: the wheelchair arm's hand stays ahead
        of the seat) for every collision query: :meth:`in_collision` is True outside, and
        :meth:`distances` reports a pair ``workspace`` / ``<link>`` at minus the distance.
        """
        previous = getattr(self, "_keep_inside", None)
        self._keep_inside: tuple[str, Box] | None = (link, box)
        try:
            yield
        finally:
            self._keep_inside = previous

    def _outside_m(self) -> float:
        """How far the kept-inside link is outside its box at the context's q [m] (0: inside)."""
        keep = getattr(self, "_keep_inside", None)
        if keep is None:
            return 0.0
        from costeer.geometry import Pose

        link, box = keep
        X = self.plant.CalcRelativeTransform(self.context, self.plant.world_frame(),
                                             self.plant.GetFrameByName(link))
        return float(box.distance(Pose.from_matrix(X.GetAsMatrix4())))

    def has_collision_geometry(self) -> bool:
        return bool(self._geometry_by_name)

    def distances(self, q: npt.ArrayLike, max_distance_m: float = 0.1
                  ) -> list[tuple[float, str, str]]:
        """Signed distances [m] of the unfiltered geometry pairs closer than ``max_distance_m``."""
        self.set_q(q)
        query = self.plant.get_geometry_query_input_port().Eval(self.context)
        pairs = query.ComputeSignedDistancePairwiseClosestPoints(max_distance_m)
        inspector = query.inspector()
        out = [(float(p.distance), self._geometry_label(p.id_A, inspector),
                self._geometry_label(p.id_B, inspector)) for p in pairs]
        outside = self._outside_m()
        keep = getattr(self, "_keep_inside", None)
        if outside > 0.0 and keep is not None:
            out.append((-outside, "workspace", keep[0]))
        return sorted(out)

    def in_collision(self, q: npt.ArrayLike, clearance_m: float = 0.0) -> bool:
        """True when an unfiltered pair is closer than ``clearance_m`` (0: penetrating) at ``q``.

        With zero clearance this is Drake's broad-phase ``HasCollisions`` (about 70 us for
        the Panda in the kitchen), the test a sampling planner calls thousands of times.
        """
        self.set_q(q)
        if self._outside_m() > 0.0:
            return True
        query = self.plant.get_geometry_query_input_port().Eval(self.context)
        if clearance_m <= 0.0:
            return bool(query.HasCollisions())
        return any(p.distance < clearance_m
                   for p in query.ComputeSignedDistancePairwiseClosestPoints(clearance_m))

    def _colliding_pairs(self, q: npt.ArrayLike) -> list[tuple[str, str]]:
        return [(a, b) for d, a, b in self.distances(q, 0.0) if d < 0.0]

    def min_distance(self, q: npt.ArrayLike, max_distance_m: float = 0.1) -> tuple[float, str, str]:
        """The closest pair (distance [m], geometry a, geometry b); ``max_distance_m`` if none."""
        d = self.distances(q, max_distance_m)
        return d[0] if d else (max_distance_m, "", "")
