"""Sphere constraint: the actuated frame stays within a radius of the target's origin."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry.constraints._position import PositionConstraint

__all__ = ["Sphere"]


@dataclass(frozen=True, eq=False)
class Sphere(PositionConstraint):
    """Points ``p`` with ``|p - centre| <= radius_m`` (a closed ball)."""

    centre_m: np.ndarray
    """Centre in world coordinates [m]."""
    radius_m: float
    """Radius [m], >= 0."""

    kind = "sphere"

    def __post_init__(self) -> None:
        if self.radius_m < 0:
            raise ValueError(f"sphere radius must be >= 0, got {self.radius_m}")
        object.__setattr__(self, "centre_m", np.asarray(self.centre_m, dtype=float))

    def project_point(self, p_w: np.ndarray) -> np.ndarray:
        p = np.asarray(p_w, dtype=float)
        v = p - self.centre_m
        n = float(np.linalg.norm(v))
        if n <= self.radius_m:
            return p
        on_surface: np.ndarray = self.centre_m + v * (self.radius_m / n)
        return on_surface
