"""The perception server's local map: scans and depth frames accumulated on a voxel grid.

Each voxel keeps the mean of the points that fell into it and their count, so a surface seen
by many scans carries less noise than one scan (range noise averages down by sqrt(count)),
as the DRC's accumulated LIDAR maps did. Memory is bounded by the number of voxels touched.
"""

from __future__ import annotations

import numpy as np

__all__ = ["LocalMap"]


class LocalMap:
    """Voxel means of accumulated world points."""

    def __init__(self, voxel_m: float = 0.005):
        self.voxel_m = float(voxel_m)
        self._keys = np.zeros(0, np.int64)
        self._sums = np.zeros((0, 3), np.float64)
        self._counts = np.zeros(0, np.int64)
        self._pending: list[np.ndarray] = []
        self.points_added = 0

    def add(self, points_world_m: np.ndarray) -> None:
        """Queue world points (N x 3); they are merged lazily on the next query."""
        pts = np.asarray(points_world_m, np.float64).reshape(-1, 3)
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        if len(pts):
            self._pending.append(pts)
            self.points_added += len(pts)

    def _key(self, pts: np.ndarray) -> np.ndarray:
        idx = np.floor(pts / self.voxel_m).astype(np.int64) + (1 << 20)
        return (idx[:, 0] << 42) | (idx[:, 1] << 21) | idx[:, 2]

    def _merge(self) -> None:
        if not self._pending:
            return
        pts = np.concatenate(self._pending)
        self._pending.clear()
        keys = np.concatenate([self._keys, self._key(pts)])
        sums = np.concatenate([self._sums, pts])
        counts = np.concatenate([self._counts, np.ones(len(pts), np.int64)])
        uniq, inverse = np.unique(keys, return_inverse=True)
        self._keys = uniq
        self._sums = np.zeros((len(uniq), 3))
        for axis in range(3):
            self._sums[:, axis] = np.bincount(inverse, weights=sums[:, axis], minlength=len(uniq))
        self._counts = np.bincount(inverse, weights=counts, minlength=len(uniq)).astype(np.int64)

    def points(self, *, min_count: int = 1) -> np.ndarray:
        """Voxel means (M x 3, float32) of voxels hit at least ``min_count`` times."""
        self._merge()
        ok = self._counts >= min_count
        return (self._sums[ok] / self._counts[ok, None]).astype(np.float32)

    def counts(self) -> np.ndarray:
        self._merge()
        return self._counts.copy()

    def __len__(self) -> int:
        self._merge()
        return len(self._keys)

    def clear(self) -> None:
        self.__init__(self.voxel_m)  # type: ignore[misc]
