"""Choose a planned goal's arm posture so that the straight motion after it can follow.

A redundant arm reaches a pre-place pose in many postures, and the goal IK of a planned motion
takes the one nearest where the arm is. When a Cartesian state follows (the insertion into a
microwave, the grasp's approach), that posture decides whether its line can be followed: with
the microwave moved, the Panda came to the pre-place with its elbow low and the insertion
drove link 5 into the table (the run: 64 N on the wrist), or the line made joint 3 jump
4.2 rad. :func:`line_postures` gives other goal postures for the same target, nearest the
start first, that the next state's path (:class:`~costeer.motion.cartesian.LineAhead`) can
follow; :func:`~costeer.motion.online.plan_to_pose` plans to the first one it can reach when
its own goal fails the line. The check and execution both plan this way (the executor passes
the next state with its request), so both come to the same posture.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

from costeer.motion.cartesian import LineAhead
from costeer.motion.constraints import Constraint, PoseConstraint
from costeer.motion.ik import solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.program import SolverOptions
from costeer.motion.seeds import ranked_seeds

__all__ = ["CANDIDATES", "line_postures"]

CANDIDATES = 16
"""Posture-library configurations nearest the target tried as goal seeds."""
_LINES = 6
"""Of their distinct postures, how many (nearest the start first) follow the line: each is
a line check (~26 waypoint solves), and a posture far down the list is a long way round."""
_DISTINCT_RAD = 0.3
"""Two goal postures closer than this (largest joint difference) count as one."""
_ONE = SolverOptions(restarts=0)


def line_postures(model: KinematicModel, c: PoseConstraint, extra: Sequence[Constraint],
                  q0: np.ndarray, ahead: LineAhead, tried: Sequence[np.ndarray] = ()
                  ) -> Iterator[np.ndarray]:
    """Goal configurations for ``c`` (and ``extra``) from which ``ahead`` can be followed,
    nearest ``q0`` first; ``tried``: postures already judged (skipped)."""
    seen = [np.asarray(q) for q in tried]
    found = []
    for seed in ranked_seeds(model, [c], _ONE.seed_library_size, CANDIDATES):
        ik = solve_ik(model, [c, *extra], nominal_q=seed, seed_q=seed, options=_ONE)
        q = np.asarray(ik.q)
        if not ik.ok or any(_near(model, q, s) for s in seen):
            continue
        seen.append(q)
        found.append(q)
    found.sort(key=lambda q: float(np.max(np.abs((q - q0) * model.active))))
    for q in found[:_LINES]:
        if model.in_collision(q, 0.0):
            continue
        if ahead.check(model, q).ok:
            yield q


def _near(model: KinematicModel, a: np.ndarray, b: np.ndarray) -> bool:
    return float(np.max(np.abs((a - b) * model.active))) < _DISTINCT_RAD
