"""Footprints of objects in the floor plane (rectangles and discs), for placing objects
without overlap (:mod:`costeer.sim.spread`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Footprint", "inside", "overlap"]


@dataclass(frozen=True)
class Footprint:
    """A rectangle (centre, yaw, half sizes) or a disc (``radius_m`` > 0) in the floor plane."""

    xy: np.ndarray
    yaw: float = 0.0
    half: tuple[float, float] = (0.0, 0.0)
    radius_m: float = 0.0

    def corners(self) -> np.ndarray:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        R = np.array([[c, -s], [s, c]])
        hx, hy = self.half
        return self.xy + np.array([[hx, hy], [hx, -hy], [-hx, -hy], [-hx, hy]]) @ R.T

    def to_local(self, p: np.ndarray) -> np.ndarray:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        d = p - self.xy
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


def overlap(a: Footprint, b: Footprint, margin: float) -> bool:
    """Whether two footprints come closer than ``margin``."""
    if a.radius_m and b.radius_m:
        return float(np.linalg.norm(a.xy - b.xy)) < a.radius_m + b.radius_m + margin
    if a.radius_m or b.radius_m:
        disc, box = (a, b) if a.radius_m else (b, a)
        q = box.to_local(disc.xy)
        d = np.maximum(np.abs(q) - np.array(box.half), 0.0)
        return float(np.linalg.norm(d)) < disc.radius_m + margin
    for box, other in ((a, b), (b, a)):  # separating axes of two rectangles
        for axis in range(2):
            q = np.array([box.to_local(p)[axis] for p in other.corners()])
            h = box.half[axis] + margin
            if q.max() < -h or q.min() > h:
                return False
    return True


def inside(fp: Footprint, table: Footprint, margin: float) -> bool:
    """Whether ``fp`` lies within ``table`` at least ``margin`` from its edges."""
    pts = [fp.xy] if fp.radius_m else list(fp.corners())
    limit = np.array(table.half) - margin - fp.radius_m
    return all(bool(np.all(np.abs(table.to_local(p)) <= limit)) for p in pts)
