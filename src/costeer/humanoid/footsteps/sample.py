"""Random feasible step sequences: reachable goals by construction (for tests and benchmarks).

A sequence starts from a stance, alternates feet, draws each step inside the reachability
polyhedron of the one before and keeps it only if the whole sole (with the planner's margin)
lies on one patch at a height the step may reach. Its final stance is a goal that some plan of
that many steps reaches, so a planner's success rate on such goals is not circular.
"""

from __future__ import annotations

import numpy as np

from costeer.humanoid.footsteps.reachability import Reachability
from costeer.humanoid.footsteps.types import Foot, FootPose, Stance, other_foot
from costeer.humanoid.terrain import Terrain

__all__ = ["random_steps", "sole_patch"]


def sole_patch(terrain: Terrain, pose: FootPose, corners_m, margin_m: float):
    """The patch holding the whole sole of ``pose`` (with the margin), or None."""
    c, s = np.cos(pose.yaw_rad), np.sin(pose.yaw_rad)
    pts = np.asarray(corners_m) @ np.array([[c, s], [-s, c]]) + pose.xy
    for patch in terrain.patches:
        if all(patch.contains(p, margin_m + 1e-6) for p in pts):
            return patch
    return None


def random_steps(rng: np.random.Generator, terrain: Terrain, start: Stance, n: int,
                 reach: Reachability, corners_m, margin_m: float = 0.01,
                 forward_bias: float = 0.7, tries: int = 200) -> tuple[FootPose, ...] | None:
    """``n`` random feasible steps from ``start`` (first foot random), or None if stuck."""
    lead: Foot = "left" if rng.random() < 0.5 else "right"
    stance = start.foot(other_foot(lead))
    steps: list[FootPose] = []
    foot = lead
    for _ in range(n):
        for _attempt in range(tries):
            A, b = reach.halfplanes(foot)
            d = np.array([rng.uniform(-0.15, 0.25), rng.uniform(0.18, 0.34) *
                          (1 if foot == "left" else -1)])
            if rng.random() < forward_bias:
                d[0] = abs(d[0]) + 0.05
            if not np.all(A @ d <= b):
                continue
            ylo, yhi = reach.yaw_range(foot)
            yaw = stance.yaw_rad + rng.uniform(ylo, yhi) * 0.8
            c, s = np.cos(stance.yaw_rad), np.sin(stance.yaw_rad)
            xy = stance.xy + np.array([[c, -s], [s, c]]) @ d
            pose = FootPose(foot, float(xy[0]), float(xy[1]), 0.0, float(yaw))
            patch = sole_patch(terrain, pose, corners_m, margin_m)
            if patch is None:
                continue
            dz = patch.height_m - stance.z_m
            if not reach.dz_m[0] <= dz <= reach.dz_m[1]:
                continue
            pose = FootPose(foot, pose.x_m, pose.y_m, patch.height_m, pose.yaw_rad, patch.name)
            if not reach.allows(stance, pose):
                continue
            break
        else:
            return None
        steps.append(pose)
        stance, foot = pose, other_foot(foot)
    return tuple(steps)
