"""Execution follows the check's point-to-point motion when the arm is where the check had it
(``costeer.motion.checked_motions``, issue 10 item 4): a narrow passage the joint-space
planner found from the check's start is not searched again from a start nearby."""

from __future__ import annotations

import numpy as np

from costeer.geometry import Pose
from costeer.motion.checked_motions import CheckedMotions
from costeer.motion.online import MotionPlan, MotionRequest
from costeer.motion.trajectory import TrajectoryResult

NAMES = ("j1", "j2", "finger")
KNOTS = np.array([[0.0, 0.0, 0.04], [0.5, 0.2, 0.04], [1.0, 0.4, 0.04]])


class Inner:
    """Records what it was asked; plans nothing (a passage it cannot find)."""

    def __init__(self, goal_off_m: float = 0.0):
        self.planned: list[MotionRequest] = []
        self.followed: list[np.ndarray] = []
        self.goal_off_m = goal_off_m

    def plan(self, request: MotionRequest) -> MotionPlan:
        self.planned.append(request)
        return MotionPlan(False, "no collision-free path within 3000 samples (fake)", None, 1.0)

    def goal_distance(self, request, names, q_end):  # type: ignore[no-untyped-def]
        return self.goal_off_m, 0.0

    def path_from_knots(self, request, names, times_s, knots_q, method="approved"):  # type: ignore[no-untyped-def]
        self.followed.append(np.array(knots_q))
        return f"path ({method})"


def _request(q: list[float], state: int = 12) -> MotionRequest:
    return MotionRequest("arm", "hand", ("j1", "j2"), np.array(q), Pose.identity(), 0.003, 0.05,
                         seed=state, state_index=state)


def _planner(inner: Inner, current: bool = True) -> CheckedMotions:
    traj = TrajectoryResult(True, np.array([0.0, 1.0, 2.0]), KNOTS, {}, 1, 0.0, "path")
    return CheckedMotions(inner, {12: traj}, {"arm": NAMES}, current=lambda: current)


def test_the_checked_motion_runs_from_the_measured_arm_when_it_is_near_the_checks_start():
    inner = Inner()
    plan = _planner(inner).plan(_request([0.03, -0.02]))
    assert plan.ok and plan.reason == "as checked" and not inner.planned
    followed = inner.followed[0]
    assert np.allclose(followed[0], [0.03, -0.02, 0.04])  # the first knot at the measured arm
    assert np.allclose(followed[1:], KNOTS[1:])


def test_elsewhere_or_after_a_replan_the_motion_is_planned_afresh():
    far = Inner()
    assert not _planner(far).plan(_request([0.3, 0.0])).ok and len(far.planned) == 1
    moved_goal = Inner(goal_off_m=0.05)
    assert not _planner(moved_goal).plan(_request([0.0, 0.0])).ok and moved_goal.planned
    replanned = Inner()
    assert not _planner(replanned, current=False).plan(_request([0.0, 0.0])).ok
    other_state = Inner()
    assert not _planner(other_state).plan(_request([0.0, 0.0], state=8)).ok
    assert not (far.followed or moved_goal.followed or replanned.followed
                or other_state.followed)


def test_a_motion_planned_afresh_seeks_its_goal_in_the_checked_motions_end_posture():
    """The check followed the next states from where its motion ends: a motion planned
    afresh (the goal moved with the grip, or the arm off the checked start) seeks its goal
    there first; a replan's new SCT does not (the checked motion is not its)."""
    for inner, q in ((Inner(goal_off_m=0.05), [0.0, 0.0]), (Inner(), [0.3, 0.0])):
        _planner(inner).plan(_request(q))
        assert dict(inner.planned[0].goal_posture) == {"j1": 1.0, "j2": 0.4}
    replanned = Inner()
    _planner(replanned, current=False).plan(_request([0.0, 0.0]))
    assert replanned.planned[0].goal_posture == ()


class PandaInner(Inner):
    """Measures the goal distance on a real model (the Panda's), as OnlinePlanner does."""

    def __init__(self, model):  # type: ignore[no-untyped-def]
        super().__init__()
        self.models = {"arm": model}

    def goal_distance(self, request, names, q_end):  # type: ignore[no-untyped-def]
        model = self.models["arm"]
        q = np.array(model.nominal_q, float)
        for j, n in enumerate(names):
            q[model.index(n)] = q_end[j]
        return model.fk(q, request.link).distance_to(request.T_w_link_goal)


def test_the_checked_motion_ends_on_the_goal_as_measured(panda) -> None:  # type: ignore[no-untyped-def]
    """A goal that moved a little since the check (with the held object's measured grip)
    is where the followed motion ends: its last knot moved onto it, near the checked one."""
    names = tuple(n for n, a in zip(panda.position_names, panda.active, strict=True) if a)
    q_end = np.array([panda.nominal_q[panda.index(n)] for n in names])
    q_full = np.array(panda.nominal_q, float)
    goal = panda.fk(q_full, "panda_hand") @ Pose.from_xyz_rpy([0.004, -0.003, 0.006],
                                                             [0.0, 0.02, 0.01])
    request = MotionRequest("arm", "panda_hand", names, q_end, goal, 0.003, 0.05, seed=12,
                            state_index=12)
    planner = CheckedMotions(PandaInner(panda), {}, {"arm": names})
    moved = planner.end_at_goal(request, names, q_end)
    d_m, d_rad = planner.inner.goal_distance(request, names, moved)
    assert d_m <= 2.5e-4 and d_rad <= 2.5e-3
    assert 0 < np.max(np.abs(moved - q_end)) <= 0.1
    near = panda.fk(q_full, "panda_hand")  # a goal within a millimetre: the knot stays
    request = MotionRequest("arm", "panda_hand", names, q_end, near, 0.003, 0.05)
    assert np.array_equal(planner.end_at_goal(request, names, q_end), q_end)
