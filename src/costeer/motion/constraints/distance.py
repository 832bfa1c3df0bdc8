"""Distance between two coordinate frames (their origins), bounded below and/or above."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from costeer.errors import MotionError
from costeer.motion.constraints.base import Constraint, Window, check_window
from costeer.motion.frames import LinkFrame

if TYPE_CHECKING:
    from pydrake.solvers import MathematicalProgram

    from costeer.motion.model import KinematicModel

__all__ = ["FrameDistanceConstraint"]

_MARGIN_M = 2e-5


@dataclass(frozen=True)
class FrameDistanceConstraint(Constraint):
    """``min_m <= |origin(frame_a) - origin(frame_b)| <= max_m`` (e.g. keep the hands apart)."""

    kind: ClassVar[str] = "frame_distance"

    frame_a: LinkFrame
    frame_b: LinkFrame
    min_m: float = 0.0
    max_m: float = math.inf
    name: str = ""
    window: Window | None = None

    def __post_init__(self) -> None:
        check_window(self.window)
        if not 0.0 <= self.min_m <= self.max_m:
            raise MotionError(f"frame distance {self.label!r}: need 0 <= min_m <= max_m, "
                              f"got {self.min_m}, {self.max_m}")

    def bind(self, model: KinematicModel, prog: MathematicalProgram, q: np.ndarray) -> None:
        from pydrake.multibody.inverse_kinematics import PointToPointDistanceConstraint

        lo = self.min_m + _MARGIN_M if self.min_m > 0 else 0.0
        hi = max(lo, self.max_m - _MARGIN_M)
        c = PointToPointDistanceConstraint(
            model.plant, model.frame(self.frame_a.link),
            np.asarray(self.frame_a.offset.translation_m), model.frame(self.frame_b.link),
            np.asarray(self.frame_b.offset.translation_m), lo, hi, model.context)
        prog.AddConstraint(c, q)

    def distance_m(self, model: KinematicModel, q: np.ndarray) -> float:
        a = model.fk(q, self.frame_a).translation_m
        b = model.fk(q, self.frame_b).translation_m
        return float(np.linalg.norm(a - b))

    def violations(self, model: KinematicModel, q: np.ndarray) -> dict[str, float]:
        d = self.distance_m(model, q)
        return {"distance_m": max(0.0, self.min_m - d, d - self.max_m)}
