"""Which patch each step stands on: a graph search over the terrain's patches.

Without a mixed-integer solver the assignment of steps to regions is chosen first and each
fixed assignment is then a small QP. Patches are nodes; two are joined when a foot on one can
reach the other (height difference within the step's dz range, gap under the reach). The
shortest patch path from the stance foot's patch to the goal's is found by Dijkstra; a fixed
number of steps is spread along that path in proportion to its length, and a few neighbouring
assignments (one patch change a step earlier or later) are offered as fall-backs.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterator
from functools import lru_cache

import numpy as np

from costeer.humanoid.footsteps.reachability import Reachability
from costeer.humanoid.terrain import Patch, Terrain

__all__ = ["assignments", "patch_path", "polygon_gap_m", "project_onto"]


def project_onto(poly: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The point of a convex polygon nearest to ``p``."""
    normals = np.stack([np.roll(poly, -1, 0)[:, 1] - poly[:, 1],
                        poly[:, 0] - np.roll(poly, -1, 0)[:, 0]], axis=1)
    if np.all(np.einsum("ij,ij->i", normals, p - poly) <= 0):
        return p
    best, best_d = poly[0], np.inf
    for a, b in zip(poly, np.roll(poly, -1, 0), strict=True):
        t = np.clip(np.dot(p - a, b - a) / max(np.dot(b - a, b - a), 1e-12), 0.0, 1.0)
        q = a + t * (b - a)
        d = float(np.linalg.norm(p - q))
        if d < best_d:
            best, best_d = q, d
    return best


def polygon_gap_m(a: Patch, b: Patch) -> float:
    """Horizontal distance between two convex patches (0 when they touch or overlap)."""
    pa, pb = np.asarray(a.vertices_xy_m), np.asarray(b.vertices_xy_m)
    gaps = [np.linalg.norm(v - project_onto(pb, v)) for v in pa]
    gaps += [np.linalg.norm(v - project_onto(pa, v)) for v in pb]
    return float(min(gaps))


@lru_cache(maxsize=64)
def _graph(terrain: Terrain, reach: Reachability) -> tuple[tuple[tuple[int, float], ...], ...]:
    """Per patch, its neighbours and the centroid distance to each (cached per terrain)."""
    patches = terrain.patches
    lo, hi = reach.dz_m
    dz_max = min(-lo, hi)
    out = []
    for i, p in enumerate(patches):
        row = []
        for j, q in enumerate(patches):
            if j == i or abs(q.height_m - p.height_m) > dz_max:
                continue
            if polygon_gap_m(p, q) <= reach.max_reach_m * 0.5:
                row.append((j, float(np.linalg.norm(q.centroid_xy_m - p.centroid_xy_m))))
        out.append(tuple(row))
    return tuple(out)


@lru_cache(maxsize=1024)
def patch_path(terrain: Terrain, start: Patch, goal: Patch,
               reach: Reachability) -> tuple[Patch, ...] | None:
    """The shortest chain of patches from ``start`` to ``goal`` (by centroid distance)."""
    patches = terrain.patches
    index = {p.name: i for i, p in enumerate(patches)}
    graph = _graph(terrain, reach)

    def neighbours(i: int) -> Iterator[tuple[int, float]]:
        return iter(graph[i])

    s, g = index[start.name], index[goal.name]
    dist, prev = {s: 0.0}, {s: -1}
    heap = [(0.0, s)]
    while heap:
        d, i = heapq.heappop(heap)
        if i == g:
            break
        if d > dist[i]:
            continue
        for j, w in neighbours(i):
            if d + w < dist.get(j, np.inf):
                dist[j], prev[j] = d + w, i
                heapq.heappush(heap, (d + w, j))
    if g not in prev:
        return None
    chain, i = [], g
    while i != -1:
        chain.append(patches[i])
        i = prev[i]
    return tuple(chain[::-1])


def _boundaries(path: tuple[Patch, ...], start_xy: np.ndarray, goal_xy: np.ndarray) -> np.ndarray:
    """Fraction of the path's length at which each patch after the first is entered."""
    points = [np.asarray(start_xy, float)]
    for patch in path[1:]:
        points.append(project_onto(np.asarray(patch.vertices_xy_m, float), points[-1]))
    points.append(np.asarray(goal_xy, float))
    lengths = np.linalg.norm(np.diff(np.asarray(points), axis=0), axis=1)
    total = max(float(lengths.sum()), 1e-9)
    return np.cumsum(lengths)[: len(path) - 1] / total


def assignments(path: tuple[Patch, ...], n: int, start_xy: np.ndarray, goal_xy: np.ndarray,
                previous_goal_index: int | None = None,
                limit: int = 10) -> list[tuple[int, ...]]:
    """Up to ``limit`` step-to-patch assignments (indices into ``path``), best guess first.

    Each step moves at most one patch along the path relative to the step before (its stance
    foot). The final step stands on the path's last patch; the step before it on patch
    ``previous_goal_index`` of the path (its own goal's patch: the last or the one before).
    """
    m = len(path) - 1
    if m == 0:
        return [(0,) * n]
    j_prev = m if previous_goal_index is None or n < 2 else previous_goal_index
    if j_prev not in (m, m - 1):
        return []
    last = n - 1 if n >= 2 else n  # steps that may change patch before the final pair
    free = m if j_prev == m else m - 1  # boundaries crossed by step n-1 at the latest
    if free > last or (j_prev == m - 1 and n < 2):
        return []
    fractions = _boundaries(path, start_xy, goal_xy)[:free]
    step_fraction = np.array([min(i / max(n - 1, 1), 1.0) for i in range(1, n + 1)])
    ideal = [int(np.clip(np.searchsorted(step_fraction, f) + 1, 1, last)) for f in fractions]
    tail = [n] * (m - free)
    primary = _spread(ideal, last)
    options = [primary]
    for shift in _shifts(free, max_l1=3):
        fixed = _spread([t + d for t, d in zip(primary, shift, strict=True)], last)
        if fixed not in options:
            options.append(fixed)
        if len(options) >= limit:
            break
    options = [o + tail for o in options]
    out = []
    for changes in options[:limit]:
        k = [sum(1 for t in changes if t <= i) for i in range(1, n + 1)]
        out.append(tuple(k))
    return out


@lru_cache(maxsize=64)
def _shifts(m: int, max_l1: int) -> tuple[tuple[int, ...], ...]:
    """Non-zero integer shift vectors of length ``m`` with L1 norm <= max_l1, smallest first."""

    def grow(prefix: tuple[int, ...], budget: int) -> list[tuple[int, ...]]:
        if len(prefix) == m:
            return [prefix]
        out = []
        for d in range(-budget, budget + 1):
            out += grow((*prefix, d), budget - abs(d))
        return out

    vectors = [v for v in grow((), max_l1) if any(v)]
    return tuple(sorted(vectors, key=lambda v: (sum(map(abs, v)), v)))


def _spread(changes: list[int], last: int) -> list[int]:
    """Make patch-change steps strictly increasing within 1..last."""
    m = len(changes)
    out = list(changes)
    for j in range(m):
        low = out[j - 1] + 1 if j else 1
        out[j] = max(out[j], low)
    for j in range(m - 1, -1, -1):
        high = out[j + 1] - 1 if j < m - 1 else last
        out[j] = min(out[j], high)
    return out
