"""Which pairs of robot links may never be checked for contact.

Meshes of neighbouring links overlap at their joints, and some non-neighbouring pairs overlap
in every configuration (the Jaco's rings and shells): left in, they are dozens of spurious
self-contacts that lock the arm. As MoveIt's setup assistant does, a pair is excluded when
the links are adjacent in the kinematic tree (welded links count as one) or when their
collision geometry touches in most of a seeded sample of configurations within the joint
limits. Pairs that touch only in some configurations stay in: those contacts are real.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

__all__ = ["self_collision_exclusions"]

ALWAYS_FRACTION = 0.5
"""A pair touching in at least this fraction of the samples is excluded."""


def _link_groups(model) -> list[int]:
    """For each body, the first ancestor reached through a joint (welded bodies merge)."""
    group = list(range(model.nbody))
    for b in range(1, model.nbody):
        parent = int(model.body_parentid[b])
        if model.body_jntnum[b] == 0 and parent != 0:
            group[b] = group[parent]
    return group


def self_collision_exclusions(model, samples: int = 400, seed: int = 0) -> list[tuple[str, str]]:
    """Body-name pairs to exclude from contact, for a compiled MuJoCo model of one robot."""
    import mujoco

    group = _link_groups(model)
    colliding = [b for b in range(1, model.nbody)
                 if any(model.geom_bodyid[g] == b and model.geom_contype[g]
                        for g in range(model.ngeom))]
    excluded: set[tuple[int, int]] = set()
    for a, b in combinations(colliding, 2):
        ga, gb = group[a], group[b]
        if ga == gb or group[int(model.body_parentid[ga])] == gb \
                or group[int(model.body_parentid[gb])] == ga:
            excluded.add((a, b))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(seed)
    lo = model.jnt_range[:, 0].copy()
    hi = model.jnt_range[:, 1].copy()
    unlimited = ~model.jnt_limited.astype(bool)
    lo[unlimited], hi[unlimited] = -np.pi, np.pi
    counts: dict[tuple[int, int], int] = {}
    for _ in range(samples):
        for j in range(model.njnt):
            data.qpos[model.jnt_qposadr[j]] = rng.uniform(lo[j], hi[j])
        mujoco.mj_forward(model, data)
        touching: set[tuple[int, int]] = set()
        for c in data.contact[: data.ncon]:
            a, b = int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])
            touching.add((min(a, b), max(a, b)))
        for pair in touching:
            counts[pair] = counts.get(pair, 0) + 1
    for pair, n in counts.items():
        if n >= ALWAYS_FRACTION * samples:
            excluded.add(pair)
    return sorted((model.body(a).name, model.body(b).name) for a, b in excluded)
