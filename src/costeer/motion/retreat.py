"""A way out before the joint-space path: the hand backs out along its approach axis.

A hand that has just lifted a mug inside a microwave's cavity starts deep in a narrow
passage: every direction but the opening's meets the cavity's walls, its divider or the
control panel, and a uniform sampler rarely draws a configuration that leads out (the Jaco's
carry from the microwave to the table, demo 2 wide seeds 1, 4, 8, 9, 11-14: no path in 3000
samples, 20 % of the configurations within 0.2 rad of the start free). Pick-and-place
planners leave such places the way the hand came in, by a straight Cartesian retreat along
the approach axis (the post-grasp retreat of MoveIt's pick pipeline), and plan the free-space
motion from its end. Here the retreat lines are branches of RRT-Connect's start tree
(:func:`costeer.motion.rrt.plan_path`'s ``branches``): the tree grows from wherever along
them a sample is nearest, so the path leaves the line where the way is free, and no
retreat length is chosen per scene.

A stretched arm may hold the hand in one posture and need another at the goal: the Jaco
reaches deep into the cavity with its elbow just past straight (joint 3 at 3.4 rad, the
elbow below the line from shoulder to wrist), the places on the table are reached with the
elbow above it (joint 3 near 1 rad), and in the cavity's narrow space no path found turns
the elbow over. Near the elbow's straight posture the other branch holds the hand at nearly
the same pose a short joint move away: so the retreat is also followed from the hand's pose
at the start solved in the goal's posture (and in home's), when the straight joint-space
move there is free. These are motions like any other planned one: the spline through the
path is sampled for collisions with the clearance of the try, and execution follows it.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from costeer.geometry import Pose
from costeer.motion.cartesian import STEP_M, TRACK_M, TRACK_RAD, advance, unwrap_turns
from costeer.motion.constraints import PoseConstraint
from costeer.motion.frames import LinkFrame
from costeer.motion.ik import solve_ik
from costeer.motion.program import SolverOptions
from costeer.motion.rrt import PathOptions, edge_free

if TYPE_CHECKING:
    from costeer.motion.model import KinematicModel

__all__ = ["RETREAT_M", "retreat_axis", "retreat_branches"]

RETREAT_M = 0.30
"""Longest retreat along the approach axis [m]: past the depth of the cavities the kitchen
reaches into (a microwave 0.36 m deep, the mug's centre at most 0.2 m inside), within the
workspace box the executor keeps the hand in (which ends a line earlier)."""
_DISTINCT_RAD = 0.05
"""A start posture this far from the others (max-norm over the active joints) is another."""
_POSTURE = SolverOptions(restarts=4, local_restarts=4)


def retreat_axis(model: KinematicModel) -> tuple[str, str] | None:
    """(the hand link, its approach axis ``x``, ``-z`` ...) from the robot spec the model was
    built from; None for a model without one (a bare URDF)."""
    d = model.description
    if d is None:
        return None
    return d.hand_link, d.spec.approach_axis


def _start_postures(model: KinematicModel, q_start: np.ndarray, link: str, q_goal: np.ndarray,
                    options: PathOptions) -> list[np.ndarray]:
    """``q_start`` and the other postures that hold ``link`` at its start pose in the goal's
    and the home posture's branch, each reached from ``q_start`` by a free straight joint
    move (a wide joint's value taken by whole turns nearest the start)."""
    T = model.fk(q_start, link)
    c = PoseConstraint(LinkFrame(link), T, position_tol_m=TRACK_M, angle_tol_rad=TRACK_RAD,
                       name="start")
    active = np.asarray(model.active)
    out = [q_start]
    for seed in (q_goal, np.asarray(model.nominal_q, float)):
        ik = solve_ik(model, [c], nominal_q=seed, seed_q=seed, options=_POSTURE)
        if not ik.ok:
            continue
        q = unwrap_turns(model, q_start, np.asarray(ik.q))
        if all(np.max(np.abs(q - p)[active]) > _DISTINCT_RAD for p in out) and \
                not model.in_collision(q, options.clearance_m) and \
                edge_free(model, q_start, q, options):
            out.append(q)
    return out


def _line(model: KinematicModel, q0: np.ndarray, link: str, direction_w: np.ndarray,
          options: PathOptions) -> list[np.ndarray]:
    """The configurations that move ``link`` from its pose at ``q0`` along ``direction_w``
    (its orientation kept), waypoint by waypoint as the Cartesian check follows a line,
    up to :data:`RETREAT_M`; the line ends before the first waypoint out of reach, reached
    only with a jump, or closer to the scene than ``options.clearance_m`` (the workspace
    box, when the caller keeps the link in it, counts as the scene)."""
    T0 = model.fk(q0, link)
    c = PoseConstraint(LinkFrame(link), T0, position_tol_m=TRACK_M,
                       angle_tol_rad=TRACK_RAD, name="retreat")
    q, T_from = q0, T0
    out: list[np.ndarray] = []
    for k in range(1, round(RETREAT_M / STEP_M) + 1):
        T = Pose(T0.rotation, T0.translation_m + direction_w * (STEP_M * k))
        ik, on_way, _ = advance(model, q, T_from, replace(c, target=T), (0.0, 0.0))
        if not ik.ok or not on_way:
            break
        prev, good = q, []
        for q_next in on_way:
            if model.in_collision(q_next, options.clearance_m) or \
                    not edge_free(model, prev, q_next, options):
                break
            good.append(q_next)
            prev = q_next
        out.extend(good)
        if len(good) < len(on_way):
            break
        q, T_from = on_way[-1], T
    return out


def retreat_branches(model: KinematicModel, q_start: np.ndarray, q_goal: np.ndarray,
                     options: PathOptions) -> list[list[np.ndarray]]:
    """Chains of configurations out of ``q_start`` for RRT-Connect's start tree: the hand's
    straight retreat against its approach axis from the start posture and from each other
    posture of :func:`_start_postures` (that chain starts with the joint move there). Each
    configuration is clear by ``options.clearance_m`` and each step between them free.
    Empty when the model has no robot spec to say which axis approaches."""
    axis = retreat_axis(model)
    if axis is None:
        return []
    link, approach = axis
    q_start = np.asarray(q_start, float)
    back_w = -model.fk(q_start, link).axis(approach)
    chains: list[list[np.ndarray]] = []
    for q in _start_postures(model, q_start, link, np.asarray(q_goal, float), options):
        moved = q is not q_start
        chain = ([q] if moved else []) + _line(model, q, link, back_w, options)
        if chain:
            chains.append(chain)
    return chains

