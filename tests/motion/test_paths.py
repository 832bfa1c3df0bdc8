"""Joint-space paths around obstacles (RRT-Connect, shortcuts, knot trajectory) and objects
attached to the hand."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion import KinematicModel, LinkFrame, Obstacle
from costeer.motion.attached import LooseObjects, allow_support_contact, attach, detach
from costeer.motion.rrt import PathOptions, edge_free, path_trajectory, plan_path, shortcut

FINE_RAD = 0.005  # four times finer than the planner's collision resolution


@pytest.fixture(scope="module")
def walled() -> KinematicModel:
    """The Panda with a table top and a thin wall standing on it, across the hand's way."""
    table = Obstacle("table/top", "box", (0.6, 1.2, 0.04), Pose.from_xyz_rpy([0.8, 0.0, 0.70]))
    wall = Obstacle("wall/board", "box", (0.3, 0.02, 0.4), Pose.from_xyz_rpy([0.75, 0.25, 0.92]))
    return KinematicModel.for_robot("panda_wheelchair", obstacles=[table, wall])


def _blocked_pairs(model, seed, count):
    """Free (start, goal) pairs whose straight joint-space segment collides."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        a, b = model.random_q(rng), model.random_q(rng)
        if model.in_collision(a) or model.in_collision(b) or edge_free(model, a, b):
            continue
        out.append((a, b))
    return out


def _penetration_m(model, qs):
    """Deepest penetration [m] over configurations ``qs`` (0 when none), by signed distance."""
    return max((max(0.0, -model.min_distance(q, 0.01)[0]) for q in qs), default=0.0)


def _dense(path, step):
    out = [path[0]]
    for a, b in itertools.pairwise(path):
        n = max(1, int(np.ceil(np.abs(b - a).max() / step)))
        out.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
    return out


@pytest.mark.parametrize("seed", range(3))
def test_path_goes_around_what_the_straight_motion_hits(walled, seed):
    for start, goal in _blocked_pairs(walled, seed, 2):
        path = plan_path(walled, start, goal, PathOptions(random_seed=seed))
        assert path is not None
        assert np.array_equal(path[0], start) and np.array_equal(path[-1], goal)
        assert _penetration_m(walled, _dense(path, FINE_RAD)) <= 1e-3
        short = shortcut(walled, path, PathOptions(random_seed=seed))
        length = [sum(np.abs(b - a).max() for a, b in itertools.pairwise(p))
                  for p in (path, short)]
        assert length[1] <= length[0] + 1e-12 and np.array_equal(short[-1], goal)
        traj = path_trajectory(walled, short, PathOptions(random_seed=seed))
        assert traj is not None
        assert np.allclose(traj.knots_q[0], start) and np.allclose(traj.q_final, goal)
        assert np.allclose(traj.velocities(traj.times_s[[0, -1]]), 0.0)
        _t, qs = traj.sample(400)
        assert _penetration_m(walled, qs) <= 1e-3


def test_equal_seeds_give_equal_paths(walled):
    ((start, goal),) = _blocked_pairs(walled, 7, 1)
    p1 = plan_path(walled, start, goal, PathOptions(random_seed=3))
    p2 = plan_path(walled, start, goal, PathOptions(random_seed=3))
    assert len(p1) == len(p2) and all(np.array_equal(a, b) for a, b in zip(p1, p2, strict=True))


def test_attached_box_collides_where_the_bare_hand_does_not(walled):
    hand = LinkFrame("panda_hand")
    q0 = np.array(walled.nominal_q)
    T = walled.fk(q0, hand)
    # a 10 cm cube 15 cm ahead of the hand, held from now on
    box = Obstacle("cube/body", "box", (0.1, 0.1, 0.1),
                   Pose(T.rotation, T.translation_m + 0.15 * T.rotation[:, 2]))
    before = walled.min_distance(q0, 0.5)[0]
    a = attach(walled, "cube", [box], "panda_hand", q0)
    try:
        after, first, second = walled.min_distance(q0, 0.5)
        assert after < before  # the cube is nearer the scene than the bare arm
        assert "held/cube/body" in first + second
        # moving the arm moves the cube: its distance follows the hand, not the world
        q1 = q0.copy()
        q1[walled.index("panda_joint1")] += 0.2
        X0, X1 = (walled.fk(q, hand) for q in (q0, q1))
        assert not np.allclose(X0.translation_m, X1.translation_m)
        labels = [p for d, *p in walled.distances(q1, 1.0) if "held/cube/body" in "".join(p)]
        assert labels
    finally:
        detach(walled, a)
    assert walled.min_distance(q0, 0.5)[0] == pytest.approx(before)
    assert not any("held/" in a + b for _d, a, b in walled.distances(q0, 1.0))


def test_contact_at_the_grasp_is_allowed_only_with_the_support(walled):
    q0 = np.array(walled.nominal_q)
    # a box resting on the table, "grasped" where it is: it touches the table top
    box = Obstacle("box/body", "box", (0.06, 0.06, 0.06), Pose.from_xyz_rpy([0.75, 0.3, 0.75]))
    a = attach(walled, "box", [box], "panda_hand", q0)
    try:
        assert a.supports == ("table",)
        assert walled.in_collision(q0, 1e-3)
        with allow_support_contact(walled, [a]):
            assert not walled.in_collision(q0, 1e-3)
        assert walled.in_collision(q0, 1e-3)
    finally:
        detach(walled, a)


def test_loose_object_rests_is_carried_and_is_put_down(walled):
    hand = LinkFrame("panda_hand")
    q0 = np.array(walled.nominal_q)
    T0 = walled.fk(q0, hand)
    # a 4 cm cube just ahead of the fingertips, "on a shelf" in the air
    tip = T0.translation_m + 0.16 * T0.rotation[:, 2]
    cube = Obstacle("cube/body", "box", (0.04, 0.04, 0.04), Pose(T0.rotation, tip))
    loose = LooseObjects(walled, {"cube": [cube]})
    try:
        q1 = q0.copy()
        q1[walled.index("panda_joint1")] += 0.3
        near = lambda q: [(d, a, b) for d, a, b in walled.distances(q, 1.0)  # noqa: E731
                          if "cube/body" in a + b]
        rest_labels = {a if "cube" in a else b for _d, a, b in near(q0)}
        assert rest_labels == {"world:cube/body"}  # an obstacle named after its instance
        d_rest = min(d for d, *_ in near(q1))
        loose.grasp("cube", "panda_hand", q0)
        assert loose.held_names == ("cube",)
        held = near(q1)
        assert held and all("held/cube/body" in a + b for _d, a, b in held)
        assert min(d for d, *_ in held) != pytest.approx(d_rest)  # it moved with the hand
        loose.release("cube", q1)
        assert loose.held_names == () and "cube" in loose.resting
        X = walled.fk(q1, hand)
        put = loose.resting["cube"].shapes[0].pose
        assert np.allclose(put.translation_m, X.translation_m + 0.16 * X.rotation[:, 2])
    finally:
        loose.clear()
    assert not any("cube" in a + b for _d, a, b in walled.distances(q0, 1.0))


def test_a_place_touches_the_target_with_the_held_object_only(walled):
    # a place lets the mug touch the microwave, not the elbow (it pushed the open door and
    # blocked the hand): allow_contact(..., by=held) keeps the arm's links checked
    q0 = np.array(walled.nominal_q)
    T = walled.fk(q0, LinkFrame("panda_hand"))
    cube = Obstacle("cube/body", "box", (0.04, 0.04, 0.04),
                    Pose(T.rotation, T.translation_m + 0.12 * T.rotation[:, 2]))
    a = attach(walled, "cube", [cube], "panda_hand", q0)

    def with_wall() -> set[str]:
        return {x for _d, *p in walled.distances(q0, 2.0) if any("world:wall/" in s for s in p)
                for x in p if not x.startswith("world:")}

    try:
        everything = with_wall()
        assert any("held/cube/" in x for x in everything)
        assert any("held/" not in x for x in everything)
        with walled.allow_contact(["wall"]):
            assert not with_wall()  # a press: every robot part may touch
        with walled.allow_contact(["wall"], by=["cube"]):
            left = with_wall()
        assert left and not any("held/cube/" in x for x in left)
        assert left == {x for x in everything if "held/" not in x}
    finally:
        detach(walled, a)
