"""Execute the motions ``plan --check`` planned, when the arm is where the check had it.

The check (:func:`costeer.motion.feasibility.check_sct`) plans every point-to-point motion
with the planner execution calls at a state's entry (the same IK, seeds, clearances and
scene), but from the configuration it predicts, not the measured one. A motion through a
narrow passage that the joint-space planner finds from the one start can be missed from a
start a few hundredths of a radian away (the Jaco's pre-place into the microwave in demo 1,
wide seed 29: found by RRT-Connect at zero clearance in the check, "no collision-free path
within 3000 samples" at execution). :class:`CheckedMotions` is the executor's planner that
follows the check's motion of a state, as the operator's approved motions are followed
(:mod:`costeer.remote.approval`), when the measured state is the one the check planned it
from (the arm within :attr:`Tolerance.start_rad` of its start, the goal as measured within
:attr:`Tolerance.goal_m` / ``goal_rad`` of its end) and the SCT is still the checked one;
otherwise it plans afresh from the measured state, its goal sought first in the posture the
checked motion ends in (:meth:`CheckedMotions.toward_checked_end`). The checked motion's last
knot is moved onto the goal as measured (IK seeded with it, within a step of it) when they
differ: the goal of a state that carries an object moves with the object's measured grip
(:mod:`costeer.execution.grip`: demo 2's wide seed 24, the mug 7 mm further out in the hand
and turned 1.1 deg), and a motion that ended where the check's did would leave the object
there, the line after it holding the turn.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from costeer.motion.cartesian import NEAR_IK
from costeer.motion.constraints import PoseConstraint
from costeer.motion.frames import LinkFrame
from costeer.motion.ik import solve_ik
from costeer.motion.online import MotionPlan, MotionRequest
from costeer.motion.trajectory import TrajectoryResult

__all__ = ["CheckedMotions", "Tolerance", "differs_from"]



@dataclass(frozen=True)
class Tolerance:
    """How far the measured state may be from the check's and its motion still runs."""

    start_rad: float = 0.1
    """Largest joint difference between the measured arm and the checked motion's start
    [rad]; the motion's first knot is then moved to the measured arm (no jump)."""
    goal_m: float = 0.01
    """Distance between the checked motion's end and the goal as measured now [m]."""
    goal_rad: float = 0.05
    """Angle between them [rad]."""
    end_m: float = 0.001
    """Distance beyond which the motion's last knot is moved onto the goal [m]."""
    end_rad: float = 0.01
    """Angle beyond which it is [rad]."""
    on_goal_m: float = 2e-4
    """How near the goal the moved knot puts the link [m]: the next state starts from this
    set-point and a line keeps its rotation (a knot moved to within ``end_rad`` left the
    mug 1 deg turned on demo 2's place line)."""
    on_goal_rad: float = 2e-3
    """The angle of the moved knot from the goal [rad]."""


class CheckedMotions:
    """A motion planner (``inner``: :class:`~costeer.motion.online.OnlinePlanner`) that
    follows ``trajectories`` (by state index, over the model's positions ``names``) while
    ``current()`` says the executor runs the checked SCT (see the module docstring)."""

    def __init__(self, inner: Any, trajectories: Mapping[int, TrajectoryResult],
                 names: Mapping[str, tuple[str, ...]], *,
                 current: Callable[[], bool] = lambda: True,
                 tolerance: Tolerance = Tolerance()):
        self.inner = inner
        self.trajectories = dict(trajectories)
        self.names = dict(names)
        """robot -> the model positions the knots are over."""
        self.current = current
        self.tolerance = tolerance

    def __getattr__(self, name: str) -> Any:
        return getattr(self.inner, name)  # check_cartesian, models, ...

    def plan(self, request: MotionRequest) -> MotionPlan:
        t0 = time.perf_counter()
        traj = self.trajectories.get(request.state_index)
        names = self.names.get(request.robot)
        if traj is not None and names is not None and self.current() \
                and not self.differs(traj, names, request):
            knots = np.array(traj.knots_q, float)
            index = {n: i for i, n in enumerate(names)}
            for name, value in zip(request.joint_names, np.asarray(request.q, float),
                                   strict=True):
                if name in index:
                    knots[0, index[name]] = value
            knots[-1] = self.end_at_goal(request, names, knots[-1])
            path = self.inner.path_from_knots(request, names, np.asarray(traj.times_s),
                                              knots, method="checked")
            if path is not None:
                return MotionPlan(True, "as checked", path, time.perf_counter() - t0)
        if traj is not None and names is not None and self.current():
            request = self.toward_checked_end(request, names, traj)
        return self.inner.plan(request)

    @staticmethod
    def toward_checked_end(request: MotionRequest, names: tuple[str, ...],
                           traj: TrajectoryResult) -> MotionRequest:
        """``request`` with its goal first sought in the posture the checked motion ends in
        (:attr:`~costeer.motion.online.MotionRequest.goal_posture`): the check followed the
        next states from there. A motion planned afresh because the goal moved (a held
        object's grip, :mod:`costeer.execution.grip`) otherwise ends wherever the goal's IK
        from the measured arm lands: demo 2's wide seed 17, the goal 4.4 deg from the
        checked end, a fresh plan put joints 2 and 5 at their limits, and the place line the
        check had accepted from its own posture was out of reach from there."""
        end = np.asarray(traj.knots_q[-1], float)
        index = {n: i for i, n in enumerate(names)}
        posture = tuple((n, float(end[index[n]])) for n in request.joint_names if n in index)
        return replace(request, goal_posture=posture) if posture else request

    def end_at_goal(self, request: MotionRequest, names: tuple[str, ...],
                    q_end: np.ndarray) -> np.ndarray:
        """``q_end`` (the positions ``names``) moved onto ``request``'s goal when it ends
        further than :attr:`Tolerance.end_m` / ``end_rad`` from it, by IK seeded with it and
        no joint further than :attr:`Tolerance.start_rad` from it; else ``q_end``."""
        tol = self.tolerance
        found = self.inner.goal_distance(request, names, q_end)
        model = getattr(self.inner, "models", {}).get(request.robot)
        if found is None or model is None or (found[0] <= tol.end_m
                                               and found[1] <= tol.end_rad):
            return q_end
        q = np.array(model.nominal_q, float)
        at = [(j, model.index(n)) for j, n in enumerate(names) if n in model.position_names]
        for j, i in at:
            q[i] = q_end[j]
        c = PoseConstraint(LinkFrame(request.link), request.T_w_link_goal,
                           position_tol_m=tol.on_goal_m, angle_tol_rad=tol.on_goal_rad,
                           name="target")
        ik = solve_ik(model, [c], nominal_q=q, seed_q=q, options=NEAR_IK)
        moved = np.array(q_end, float)
        for j, i in at:
            moved[j] = ik.q[i]
        if not ik.ok or float(np.max(np.abs(moved - q_end), initial=0.0)) > tol.start_rad:
            return q_end
        return moved

    def differs(self, traj: TrajectoryResult, names: tuple[str, ...],
                request: MotionRequest) -> str:
        """Why the measured state is not the one the check planned ``traj`` from ('' if it is)."""
        return differs_from(self.inner, self.tolerance, names, traj.knots_q, request, "checked")


def differs_from(planner: Any, tolerance: Tolerance, names: tuple[str, ...],
                 knots_q: Any, request: MotionRequest, what: str) -> str:
    """Why the measured state is not the one a motion (``knots_q`` over ``names``) was
    planned from ('' if it is): the arm beyond ``tolerance.start_rad`` of its start, or the
    goal as measured (``planner.goal_distance``) beyond ``goal_m`` / ``goal_rad`` of its end.
    ``what`` names the motion in the reason ("checked", "approved")."""
    index = {n: i for i, n in enumerate(names)}
    if any(n not in index for n in request.joint_names):
        return f"the {what} motion does not name every arm joint"
    start = np.array([knots_q[0][index[n]] for n in request.joint_names], float)
    dq = float(np.max(np.abs(start - np.asarray(request.q, float)), initial=0.0))
    if dq > tolerance.start_rad:
        return (f"the arm is {dq:.3f} rad from the {what} motion's start "
                f"(tolerance {tolerance.start_rad:g} rad)")
    distance = getattr(planner, "goal_distance", None)
    found = distance(request, names, knots_q[-1]) if distance is not None else None
    if found is None:
        return f"no model to compare the {what} motion's end"
    d_m, d_rad = found
    if d_m > tolerance.goal_m or d_rad > tolerance.goal_rad:
        return (f"the goal as measured is {d_m * 1e3:.0f} mm, {np.degrees(d_rad):.1f} deg "
                f"from the {what} motion's end (tolerance {tolerance.goal_m * 1e3:g} mm, "
                f"{np.degrees(tolerance.goal_rad):.1f} deg)")
    return ""
