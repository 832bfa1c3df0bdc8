"""The posture library: seeded random configurations ranked by how near they put the hand.

From the Panda's home on the wheelchair mount about half of the random reachable targets
fail the first (local) attempt, and uniform random restarts ignore the target. A fixed,
seeded set of configurations (4096 by default, drawn with its own seed, independent of any
caller's targets) with their link poses computed once per model at first use covers every
region of the workspace: the first attempt without a warm start, and the restarts, start
from the configurations whose frame is nearest the target (position distance plus 0.2 m
per radian of rotation, for every pose-like constraint of the program). The order is
deterministic, so equal inputs still give equal answers.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING
from weakref import WeakKeyDictionary

import numpy as np

from costeer.motion.constraints.base import Constraint
from costeer.motion.constraints.pose import (
    OrientationConstraint,
    PoseConstraint,
    PositionConstraint,
)

if TYPE_CHECKING:
    from costeer.motion.frames import LinkFrame
    from costeer.motion.model import KinematicModel

__all__ = ["SeedLibrary", "nearest", "ranked_seeds", "scores", "target_score"]

_METRES_PER_RAD = 0.2
_LIBRARY_SEED = 12345


class SeedLibrary:
    """``size`` seeded random configurations of a model and their frame poses (cached)."""

    def __init__(self, model: KinematicModel, size: int):
        rng = np.random.default_rng(_LIBRARY_SEED)
        self.model = model
        self.q = np.array([model.random_q(rng) for _ in range(size)])
        self._links: dict[tuple[str, str], tuple[np.ndarray, np.ndarray]] = {}
        self._frames: dict[tuple[str, str, bytes, bytes], tuple[np.ndarray, np.ndarray]] = {}

    def poses(self, frame: LinkFrame, reference: str) -> tuple[np.ndarray, np.ndarray]:
        """(positions ``N x 3``, rotations ``N x 9`` row-major) of ``frame`` in ``reference``.

        The link's poses are computed once per (link, reference); a frame's offset is applied
        to all of them at once (a fingertip and the hand share one pass of FK).
        """
        offset = frame.offset
        key = (frame.link, reference, offset.translation_m.tobytes(), offset.rotation.tobytes())
        if key not in self._frames:
            link = (frame.link, reference)
            if link not in self._links:
                X = [self.model.fk(q, frame.link, reference) for q in self.q]
                self._links[link] = (np.array([x.translation_m for x in X]),
                                     np.array([x.rotation for x in X]))
            p, R = self._links[link]
            p = p + R @ np.asarray(offset.translation_m, float)
            R = R @ np.asarray(offset.rotation, float)
            self._frames[key] = (p, R.reshape(len(R), 9))
        return self._frames[key]


_LIBRARIES: WeakKeyDictionary[KinematicModel, dict[int, SeedLibrary]] = WeakKeyDictionary()


def _library(model: KinematicModel, size: int) -> SeedLibrary:
    per_model = _LIBRARIES.setdefault(model, {})
    if size not in per_model:
        per_model[size] = SeedLibrary(model, size)
    return per_model[size]


PoseLike = PoseConstraint | PositionConstraint | OrientationConstraint


def _pose_like(constraints: Sequence[Constraint]) -> list[PoseLike]:
    return [c for c in constraints
            if isinstance(c, PoseConstraint | PositionConstraint | OrientationConstraint)]


def _score(p: np.ndarray, R9: np.ndarray, c: PoseLike) -> np.ndarray:
    """Position distance plus 0.2 m per radian of rotation to ``c``'s target, per row."""
    score = np.zeros(len(p))
    if not isinstance(c, OrientationConstraint):
        d = p - np.asarray(c.target.translation_m)
        score += np.sqrt(np.einsum("ni,ni->n", d, d))
    if not isinstance(c, PositionConstraint):
        cos = (R9 @ np.asarray(c.target.rotation).ravel() - 1.0) / 2.0
        score += _METRES_PER_RAD * np.arccos(np.clip(cos, -1.0, 1.0))
    return score


def scores(model: KinematicModel, constraints: Sequence[Constraint], size: int
           ) -> np.ndarray | None:
    """Each library configuration's distance to the pose targets (None: nothing to rank)."""
    if size <= 0:
        return None
    library = _library(model, size)
    per = [_score(*library.poses(c.frame, c.reference), c) for c in _pose_like(constraints)]
    return np.sum(per, axis=0) if per else None


def target_score(model: KinematicModel, constraints: Sequence[Constraint], q: np.ndarray) -> float:
    """The same distance for one configuration (to compare a start with the library)."""
    total = 0.0
    for c in _pose_like(constraints):
        X = model.fk(q, c.frame, c.reference)
        total += float(_score(X.translation_m[None], X.rotation.reshape(1, 9), c)[0])
    return total


def nearest(model: KinematicModel, constraints: Sequence[Constraint], size: int, count: int
            ) -> tuple[list[np.ndarray], np.ndarray]:
    """(up to ``count`` library configurations nearest the pose targets, their scores)."""
    s = scores(model, constraints, size) if count > 0 else None
    if s is None:
        return [], np.zeros(0)
    library = _library(model, size)
    count = min(count, len(s))
    head = np.argpartition(s, count - 1)[:count] if count < len(s) else np.arange(len(s))
    order = head[np.lexsort((head, s[head]))]
    return [np.array(library.q[i]) for i in order], s[order]


def ranked_seeds(model: KinematicModel, constraints: Sequence[Constraint], size: int, count: int
                 ) -> list[np.ndarray]:
    """Up to ``count`` library configurations, nearest the pose targets first.

    Empty when no constraint is pose-like (nothing to rank by) or ``size`` is 0.
    """
    if size <= 0 or count <= 0:
        return []
    return nearest(model, constraints, size, count)[0]
