"""Collision-free joint-space paths: RRT-Connect, shortcutting, and a knot trajectory through them.

The trajectory optimizer gives smooth motions but is local: a straight-ish motion from one
SCT target to the next can sweep a finger through a microwave panel. When it does, a
sampling planner finds a way around: RRT-Connect (Kuffner and LaValle, 2000) over the
model's active joints with the model's own collision test (:meth:`KinematicModel.in_collision`,
every filter and attached object included), seeded randomness so equal inputs give equal
paths, then random shortcuts to remove the detours, then a clamped cubic spline through
knots placed densely along the shortened polyline, checked again sample by sample.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from costeer.motion.program import Violations, readonly
from costeer.motion.trajectory import TrajectoryResult

if TYPE_CHECKING:
    import numpy.typing as npt

    from costeer.motion.model import KinematicModel

__all__ = ["PathOptions", "edge_free", "path_trajectory", "plan_path", "shortcut"]


@dataclass(frozen=True)
class PathOptions:
    """Settings of the joint-space planner."""

    step_rad: float = 0.25
    """Longest tree edge (max-norm over the active joints) [rad]."""
    resolution_rad: float = 0.02
    """Collision-check spacing along edges and along the final spline [rad]."""
    max_samples: int = 3000
    """Samples before the planner gives up."""
    shortcut_iterations: int = 60
    knot_spacing_rad: float = 0.15
    """Initial spacing of the knots along the shortened path [rad]; halved when the spline
    through them collides."""
    speed_radps: float = 0.6
    """Joint-space speed that sets the duration (never shorter than ``min_duration_s``)."""
    min_duration_s: float = 2.0
    clearance_m: float = 0.0
    """Distance every configuration keeps from the scene (0: no penetration)."""
    random_seed: int = 0


DEFAULT_PATH = PathOptions()


def _steps(a: np.ndarray, b: np.ndarray, resolution: float) -> int:
    return max(1, int(np.ceil(float(np.max(np.abs(b - a), initial=0.0)) / resolution)))


def edge_free(model: KinematicModel, a: np.ndarray, b: np.ndarray,
              options: PathOptions = DEFAULT_PATH) -> bool:
    """True when the straight joint-space segment ``a -> b`` (end excluded) is collision free."""
    n = _steps(a, b, options.resolution_rad)
    return not any(model.in_collision(a + (b - a) * (k / n), options.clearance_m)
                   for k in range(1, n + 1))


class _Tree:
    def __init__(self, root: np.ndarray):
        self.nodes = [root]
        self.parent = [-1]

    def nearest(self, q: np.ndarray, active: np.ndarray) -> int:
        d = np.abs(np.asarray(self.nodes)[:, active] - q[active]).max(axis=1)
        return int(np.argmin(d))

    def add(self, q: np.ndarray, parent: int) -> int:
        self.nodes.append(q)
        self.parent.append(parent)
        return len(self.nodes) - 1

    def path_to(self, i: int) -> list[np.ndarray]:
        out = []
        while i >= 0:
            out.append(self.nodes[i])
            i = self.parent[i]
        return out[::-1]


def _extend(model: KinematicModel, tree: _Tree, q: np.ndarray, options: PathOptions,
            active: np.ndarray) -> tuple[int, bool]:
    """One step from the nearest node towards ``q``: (new node or -1, reached ``q``)."""
    i = tree.nearest(q, active)
    near = tree.nodes[i]
    gap = float(np.max(np.abs(q - near)[active], initial=0.0))
    new = q if gap <= options.step_rad else near + (q - near) * (options.step_rad / gap)
    if not edge_free(model, near, new, options):
        return -1, False
    return tree.add(new, i), gap <= options.step_rad


def plan_path(model: KinematicModel, q_start: npt.ArrayLike, q_goal: npt.ArrayLike,
              options: PathOptions = DEFAULT_PATH,
              branches: Sequence[Sequence[np.ndarray]] = ()) -> list[np.ndarray] | None:
    """RRT-Connect from ``q_start`` to ``q_goal``; None when no path within the budget.

    Both ends are trusted (the caller checked them); every edge is checked at
    ``resolution_rad``. ``branches``: chains of configurations out of ``q_start`` that the
    start tree holds from the beginning, each step of them already checked (a Cartesian
    retreat out of a cavity, :mod:`costeer.motion.retreat`): the tree grows from any of
    their nodes, and the goal tree first tries to connect to each chain's end.
    """
    start, goal = np.asarray(q_start, float), np.asarray(q_goal, float)
    if edge_free(model, start, goal, options):
        return [start, goal]
    rng = np.random.default_rng(options.random_seed)
    active = np.asarray(model.active)
    a, b = _Tree(start), _Tree(goal)
    for chain in branches:
        parent = 0
        for q in chain:
            parent = a.add(np.asarray(q, float), parent)
        path = _connect(model, a, b, parent, options, active)
        if path is not None:
            return path
    for _ in range(options.max_samples):
        sample = model.random_q(rng)
        i, _reached = _extend(model, a, sample, options, active)
        if i >= 0:
            path = _connect(model, a, b, i, options, active)
            if path is not None:
                return path if a.nodes[0] is start else path[::-1]
        a, b = b, a
    return None


def _connect(model: KinematicModel, a: _Tree, b: _Tree, i: int, options: PathOptions,
             active: np.ndarray) -> list[np.ndarray] | None:
    """Grow ``b`` towards node ``i`` of ``a`` until it reaches it (the path from ``a``'s
    root to ``b``'s) or is blocked (None)."""
    target = a.nodes[i]
    while True:
        j, reached = _extend(model, b, target, options, active)
        if j < 0:
            return None
        if reached:
            return a.path_to(i) + b.path_to(j)[::-1][1:]


def shortcut(model: KinematicModel, path: Sequence[np.ndarray], options: PathOptions = DEFAULT_PATH
             ) -> list[np.ndarray]:
    """Random shortcuts: replace a stretch between two points of the path by a straight edge."""
    pts = [np.asarray(p, float) for p in path]
    rng = np.random.default_rng(options.random_seed + 1)
    for _ in range(options.shortcut_iterations):
        if len(pts) <= 2:
            break
        i, j = sorted(rng.choice(len(pts), size=2, replace=False))
        if j - i >= 2 and edge_free(model, pts[i], pts[j], options):
            pts = pts[:i + 1] + pts[j:]
    return pts


def _resample(path: Sequence[np.ndarray], spacing: float) -> np.ndarray:
    """Points along the polyline at most ``spacing`` apart (max-norm), every corner kept."""
    out = [path[0]]
    for a, b in itertools.pairwise(path):
        n = _steps(a, b, spacing)
        out.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    return np.asarray(out)


def spline_free(model: KinematicModel, trajectory: TrajectoryResult,
                options: PathOptions = DEFAULT_PATH) -> bool:
    """True when the spline is collision free at ``resolution_rad`` spacing."""
    knots = trajectory.knots_q
    total = float(np.abs(np.diff(knots, axis=0)).max(axis=1).sum())
    count = max(2, int(np.ceil(2.0 * total / options.resolution_rad)) + 1)
    _t, qs = trajectory.sample(count)
    return not any(model.in_collision(model.clip(q), options.clearance_m) for q in qs)


def path_trajectory(model: KinematicModel, path: Sequence[np.ndarray],
                    options: PathOptions = DEFAULT_PATH,
                    violations: Violations | None = None) -> TrajectoryResult | None:
    """A collision-free knot trajectory through ``path`` (None when no spacing works)."""
    t0 = time.perf_counter()
    pts = [np.asarray(p, float) for p in path]
    length = float(sum(np.max(np.abs(b - a)) for a, b in itertools.pairwise(pts)))
    duration = max(options.min_duration_s, length / options.speed_radps)
    spacing = options.knot_spacing_rad
    for _ in range(4):
        knots = _resample(pts, spacing)
        times = np.linspace(0.0, duration, len(knots))
        traj = TrajectoryResult(True, readonly(times), readonly(knots),
                                violations or MappingProxyType({}), 1,
                                time.perf_counter() - t0, "joint-space path")
        if spline_free(model, traj, options):
            return traj
        spacing /= 2.0
    return None
