"""Terrains for the humanoid as data: flat-topped convex patches the feet may stand on.

A terrain is a list of :class:`Patch` es: convex polygons (counter-clockwise, in the world's
x-y plane) at a height. Patches at height zero are the floor (MuJoCo draws one plane for it);
a raised patch is also a box from the floor up to its top. The footstep planner reads the
patches, the scene builder reads the boxes: one description, two consumers.

The named terrains (:data:`TERRAINS`): ``flat``; ``step`` (a 10 cm step up, 1 m ahead of the
start); ``blocks`` (a row of five 40 cm blocks rising 5 cm at a time to 15 cm and down again,
like the cinder-block course of the DRC Trials' terrain task, but with level tops); ``table``
(the floor up to a kitchen table, an :class:`Obstacle`: feet never stand under it).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from costeer.errors import InputError, format_choices

__all__ = ["TERRAINS", "Obstacle", "Patch", "Prop", "Terrain", "terrain"]


@dataclass(frozen=True)
class Patch:
    """A convex, level region a foot may stand on."""

    name: str
    vertices_xy_m: tuple[tuple[float, float], ...]
    """Corners (x, y) in the world frame [m], counter-clockwise."""
    height_m: float
    """Height of the top surface above the floor [m]."""

    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(A, b)`` with ``A @ p <= b`` exactly for points ``p`` (x, y) inside the polygon."""
        return _halfplanes(self.vertices_xy_m)

    def contains(self, xy: np.ndarray, margin_m: float = 0.0) -> bool:
        A, b = self.halfplanes()
        return bool(np.all(A @ np.asarray(xy, dtype=float) <= b - margin_m + 1e-9))

    @property
    def centroid_xy_m(self) -> np.ndarray:
        return np.asarray(self.vertices_xy_m, dtype=float).mean(axis=0)


@dataclass(frozen=True)
class Obstacle:
    """A box in the scene that no foot stands on (a table, a counter)."""

    name: str
    centre_m: tuple[float, float, float]
    size_m: tuple[float, float, float]
    """Full extents x, y, z [m]."""


@dataclass(frozen=True)
class Prop:
    """A loose object drawn in the scene that nothing touches (a mug on a table): the G1
    model has no fingers to hold it, so it is a marker of where the reach goes."""

    name: str
    centre_m: tuple[float, float, float]
    kind: str
    """``cylinder`` (size: radius, half height) or ``box`` (size: half extents)."""
    size_m: tuple[float, ...]
    rgba: tuple[float, float, float, float] = (0.8, 0.2, 0.2, 1.0)


@dataclass(frozen=True)
class Terrain:
    """A named set of patches; raised patches are boxes standing on the floor."""

    name: str
    patches: tuple[Patch, ...]
    obstacles: tuple[Obstacle, ...] = ()
    props: tuple[Prop, ...] = ()

    def patch(self, name: str) -> Patch:
        for p in self.patches:
            if p.name == name:
                return p
        names = [p.name for p in self.patches]
        raise InputError(f"terrain {self.name!r} has no patch {name!r}; "
                         f"{format_choices(name, names, 'patches')}")

    def patch_at(self, xy: np.ndarray, margin_m: float = 0.0) -> Patch | None:
        """The highest patch holding the point (x, y), or None off the terrain."""
        inside = [p for p in self.patches if p.contains(xy, margin_m)]
        return max(inside, key=lambda p: p.height_m) if inside else None

    def height_at(self, xy: np.ndarray) -> float:
        patch = self.patch_at(xy)
        return 0.0 if patch is None else patch.height_m


@lru_cache(maxsize=4096)
def _halfplanes(vertices: tuple[tuple[float, float], ...]) -> tuple[np.ndarray, np.ndarray]:
    v = np.asarray(vertices, dtype=float)
    edges = np.roll(v, -1, axis=0) - v
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)  # outward for CCW order
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    b = np.einsum("ij,ij->i", normals, v)
    normals.setflags(write=False)
    b.setflags(write=False)
    return normals, b


def _box(name: str, x0: float, x1: float, y0: float, y1: float, h: float) -> Patch:
    return Patch(name, ((x0, y0), (x1, y0), (x1, y1), (x0, y1)), h)


def _flat() -> Terrain:
    return Terrain("flat", (_box("floor", -2.0, 5.0, -2.5, 2.5, 0.0),))


def _step() -> Terrain:
    return Terrain("step", (_box("floor", -2.0, 1.0, -2.0, 2.0, 0.0),
                            _box("step", 1.0, 3.5, -2.0, 2.0, 0.10)))


def _blocks() -> Terrain:
    heights = (0.05, 0.10, 0.15, 0.10, 0.05)
    x0, length = 0.8, 0.40
    patches = [_box("floor", -2.0, x0, -1.5, 1.5, 0.0)]
    for i, h in enumerate(heights):
        a = x0 + i * length
        patches.append(_box(f"block{i + 1}", a, a + length, -0.6, 0.6, h))
    end = x0 + len(heights) * length
    patches.append(_box("floor_far", end, end + 2.0, -1.5, 1.5, 0.0))
    return Terrain("blocks", tuple(patches))


def _table() -> Terrain:
    """The floor up to a 0.75 m kitchen table 0.8 m deep and 1.2 m wide, 1.9 m ahead."""
    x0, depth, width, height, top = 1.9, 0.8, 1.2, 0.75, 0.04
    legs = [Obstacle(f"table_leg{i + 1}", (x, y, (height - top) / 2), (0.05, 0.05, height - top))
            for i, (x, y) in enumerate((x, y) for x in (x0 + 0.05, x0 + depth - 0.05)
                                       for y in (width / 2 - 0.05, 0.05 - width / 2))]
    table_top = Obstacle("table_top", (x0 + depth / 2, 0.0, height - top / 2), (depth, width, top))
    return Terrain("table", (_box("floor", -2.0, x0 - 0.05, -2.5, 2.5, 0.0),),
                   (table_top, *legs))


TERRAINS = {"flat": _flat, "step": _step, "blocks": _blocks, "table": _table}


def terrain(name: str) -> Terrain:
    """A named terrain; an unknown name lists the valid ones."""
    if name not in TERRAINS:
        choices = format_choices(name, list(TERRAINS), "terrains")
        raise InputError(f"unknown terrain {name!r}; {choices}")
    return TERRAINS[name]()
