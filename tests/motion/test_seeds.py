"""The restart seed library: deterministic, nearest the pose target first."""

from __future__ import annotations

import numpy as np

from costeer.motion import JointLimits, PoseConstraint, PositionConstraint, SolverOptions, solve_ik
from costeer.motion.seeds import ranked_seeds

from .conftest import reachable_targets


def test_a_library_configuration_ranks_first_for_its_own_pose(panda, hand):
    library = ranked_seeds(panda, [PoseConstraint(hand, panda.fk(panda.nominal_q, hand))], 48, 48)
    for q in library[::7]:
        (first,) = ranked_seeds(panda, [PoseConstraint(hand, panda.fk(q, hand))], 48, 1)
        assert np.array_equal(first, q)


def test_ranking_follows_the_distance_and_repeats(panda, hand):
    (_q, T), = reachable_targets(panda, hand, 1, 5)
    c = PositionConstraint(hand, T)
    seeds = ranked_seeds(panda, [c], 48, 10)
    d = [np.linalg.norm(panda.fk(q, hand).translation_m - T.translation_m) for q in seeds]
    assert d == sorted(d)
    again = ranked_seeds(panda, [c], 48, 10)
    assert all(np.array_equal(a, b) for a, b in zip(seeds, again, strict=True))


def test_no_pose_target_means_no_ranking(panda):
    assert ranked_seeds(panda, [JointLimits.fixed({"panda_joint1": 0.1})], 48, 5) == []
    assert ranked_seeds(panda, [], 48, 5) == []


_HOME_ONLY = SolverOptions(restarts=0, seed_library_size=0, presolve_iterations=0)


def test_library_restarts_need_fewer_attempts_than_uniform_ones(panda, hand):
    # targets whose first attempt from home fails, restarted from the library or uniformly
    hard = [T for _q, T in reachable_targets(panda, hand, 40, 11)
            if not solve_ik(panda, [PoseConstraint(hand, T)], options=_HOME_ONLY).ok]
    assert len(hard) >= 10
    attempts = {}
    for size in (4096, 0):
        results = [solve_ik(panda, [PoseConstraint(hand, T)],
                            options=SolverOptions(random_seed=1, seed_library_size=size))
                   for T in hard]
        assert all(r.ok for r in results)
        attempts[size] = sum(r.attempts for r in results)
    assert attempts[4096] < attempts[0]


def test_the_first_attempt_starts_from_the_nearest_posture(panda, hand):
    # from home alone about half of random reachable targets fail the first attempt; from
    # the library posture nearest each target, refined by the Newton pre-solve, almost none
    targets = [T for _q, T in reachable_targets(panda, hand, 40, 23)]
    home = [solve_ik(panda, [PoseConstraint(hand, T)], options=_HOME_ONLY).ok for T in targets]
    first = [solve_ik(panda, [PoseConstraint(hand, T)], options=SolverOptions(restarts=0))
             for T in targets]
    assert sum(home) <= 0.75 * len(targets)
    assert sum(r.ok for r in first) >= 0.95 * len(targets)
    for r, T in zip(first, targets, strict=True):  # verified answers, not the pre-solve's
        if r.ok:
            assert PoseConstraint(hand, T).satisfied(panda, r.q)


def test_a_warm_start_is_kept_when_it_reaches(panda, hand):
    # a warm start near the answer stays in its branch: the answer is near the seed
    (q, T), = reachable_targets(panda, hand, 1, 31)
    seed = np.array(q)
    seed[panda.active] += 0.05
    r = solve_ik(panda, [PoseConstraint(hand, T)], seed_q=seed, nominal_q=seed)
    assert r.ok and r.attempts == 1
    assert np.max(np.abs(r.q - seed)) < 0.3
