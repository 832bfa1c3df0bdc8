"""A library of restart seeds: random configurations ranked by how near they put the hand.

Uniform random restarts ignore the target; from the Panda's home on the wheelchair mount
about half of the random reachable targets need one. A fixed, seeded set of configurations
with their frame poses computed once per model lets a restart start from the configuration
whose frame is nearest the target instead (position distance plus 0.2 m per radian of
rotation, for every pose-like constraint of the program); the order is deterministic, so
equal inputs still give equal answers.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any
from weakref import WeakKeyDictionary

import numpy as np

from costeer.motion.constraints.base import Constraint
from costeer.motion.constraints.pose import (
    OrientationConstraint,
    PoseConstraint,
    PositionConstraint,
)

__all__ = ["SeedLibrary", "ranked_seeds"]

_METRES_PER_RAD = 0.2
_LIBRARY_SEED = 12345


class SeedLibrary:
    """``size`` seeded random configurations of a model and their frame poses (cached)."""

    def __init__(self, model: Any, size: int):
        rng = np.random.default_rng(_LIBRARY_SEED)
        self.model = model
        self.q = np.array([model.random_q(rng) for _ in range(size)])
        self._poses: dict[tuple[Any, ...], tuple[np.ndarray, np.ndarray]] = {}

    def poses(self, frame: Any, reference: str) -> tuple[np.ndarray, np.ndarray]:
        """(positions ``N x 3``, rotations ``N x 3 x 3``) of ``frame`` in ``reference``."""
        key = (frame.link, frame.offset.translation_m.tobytes(),
               frame.offset.rotation.tobytes(), reference)
        if key not in self._poses:
            X = [self.model.fk(q, frame, reference) for q in self.q]
            self._poses[key] = (np.array([x.translation_m for x in X]),
                                np.array([x.rotation for x in X]))
        return self._poses[key]


_LIBRARIES: WeakKeyDictionary[Any, dict[int, SeedLibrary]] = WeakKeyDictionary()


def _library(model: Any, size: int) -> SeedLibrary:
    per_model = _LIBRARIES.setdefault(model, {})
    if size not in per_model:
        per_model[size] = SeedLibrary(model, size)
    return per_model[size]


def _angles(R: np.ndarray, R_target: np.ndarray) -> np.ndarray:
    cos = (np.einsum("nij,ij->n", R, R_target) - 1.0) / 2.0
    return np.arccos(np.clip(cos, -1.0, 1.0))


def _score(library: SeedLibrary, c: Constraint) -> np.ndarray | None:
    if not isinstance(c, PoseConstraint | PositionConstraint | OrientationConstraint):
        return None
    p, R = library.poses(c.frame, c.reference)
    score = np.zeros(len(p))
    if not isinstance(c, OrientationConstraint):
        score += np.linalg.norm(p - c.target.translation_m, axis=1)
    if not isinstance(c, PositionConstraint):
        score += _METRES_PER_RAD * _angles(R, np.asarray(c.target.rotation))
    return score


def ranked_seeds(model: Any, constraints: Sequence[Constraint], size: int, count: int
                 ) -> list[np.ndarray]:
    """Up to ``count`` library configurations, nearest the pose targets first.

    Empty when no constraint is pose-like (nothing to rank by) or ``size`` is 0.
    """
    if size <= 0 or count <= 0:
        return []
    library = _library(model, size)
    scores = [s for s in (_score(library, c) for c in constraints) if s is not None]
    if not scores:
        return []
    order = np.argsort(np.sum(scores, axis=0), kind="stable")[:count]
    return [np.array(library.q[i]) for i in order]
