"""Planned motions as they cross the link (``motion_path_t``): the reviewed ones with the plan,
a replanned one in a ``motion_request_t``; and the review line of one, for both stations."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.geometry import Pose

__all__ = ["ApprovedMotion", "motion_line", "path_msg", "reviewed_motions"]

MAX_SAMPLES = 40
"""A replanned path's samples sent for review (its first and last among them)."""


@dataclass(frozen=True, eq=False)
class ApprovedMotion:
    """One reviewed motion as the robot side keeps it: the knots over model positions."""

    state_index: int
    names: tuple[str, ...]
    times_s: np.ndarray
    knots_q: np.ndarray
    """``knots x len(names)`` [rad]."""

    @classmethod
    def from_msg(cls, msg: t.motion_path_t) -> ApprovedMotion:
        q = np.asarray(msg.knots_q, float).reshape(msg.num_knots, msg.num_joints)
        return cls(int(msg.state_index), tuple(msg.joint_names), np.asarray(msg.times_s, float), q)

    def starting_at(self, request: Any) -> np.ndarray:
        """The knots with the first one at the measured arm joints of a motion request."""
        q = np.array(self.knots_q, float)
        index = {n: i for i, n in enumerate(self.names)}
        for name, value in zip(request.joint_names, np.asarray(request.q, float), strict=True):
            if name in index:
                q[0, index[name]] = value
        return q

    def at(self, names: Sequence[str], knot: int) -> np.ndarray:
        """The values of joints ``names`` at knot ``knot`` (a joint not in it: NaN)."""
        index = {n: i for i, n in enumerate(self.names)}
        return np.array([self.knots_q[knot, index[n]] if n in index else np.nan for n in names])


def path_msg(state_index: int, robot: str, link: str, names: Sequence[str],
             times_s: Sequence[float], q: np.ndarray, poses: Sequence[Pose]) -> t.motion_path_t:
    """A ``motion_path_t`` of knots (or samples) ``q`` (``len(times_s) x len(names)``)."""
    msg = t.motion_path_t()
    msg.state_index, msg.robot, msg.link = int(state_index), robot, link
    msg.num_joints, msg.joint_names = len(names), list(names)
    msg.num_knots, msg.times_s = len(times_s), [float(v) for v in times_s]
    msg.knots_q = [[float(v) for v in row] for row in np.asarray(q, float)]
    msg.T_world_link = []
    for pose in poses:
        p = t.pose_t()
        p.position_m = [float(v) for v in pose.translation_m]
        p.quat_wxyz = [float(v) for v in pose.quat_wxyz]
        msg.T_world_link.append(p)
    return msg


def sampled_path_msg(state_index: int, robot: str, link: str, path: Any) -> t.motion_path_t:
    """A replanned :class:`~costeer.motion.online.JointPath` as at most ``MAX_SAMPLES`` of
    its samples (the first and the last among them), for review and drawing."""
    n = len(path.time_s)
    keep = np.unique(np.linspace(0, n - 1, min(n, MAX_SAMPLES)).round().astype(int))
    return path_msg(state_index, robot, link, path.joint_names,
                    [float(path.time_s[i]) for i in keep], np.asarray(path.q)[keep],
                    [path.T_w_link[i] for i in keep])


def reviewed_motions(report: Any, sct: Any, world: Any) -> list[t.motion_path_t]:
    """The point-to-point motions of a feasibility report (:func:`costeer.motion.feasibility
    .check_sct`) that execution plans, as the plan carries them: each state's knots and the
    commanded link's pose at each (forward kinematics of the world's robot model)."""
    from costeer.motion.feasibility import robot_models
    from costeer.motion.targets import actuated_frame, is_planned

    models: dict[str, Any] = {}
    out = []
    for index, traj in sorted(report.trajectories.items()):
        state = sct.states[index]
        frame = actuated_frame(state, None)
        if not is_planned(state) or frame is None:
            continue
        if not models:
            models = robot_models(world, collisions=False)
        model = models.get(state.robot)
        if model is None:
            continue
        knots = np.asarray(traj.knots_q, float)
        poses = [model.fk(q, frame.link) for q in knots]
        out.append(path_msg(index, state.robot, frame.link, model.position_names,
                            [float(v) for v in traj.times_s], knots, poses))
    return out


def motion_line(msg: t.motion_request_t) -> str:
    """One line of a replanning request, as the plan review shows a planned motion."""
    near = (f", clearance {msg.min_distance_m * 1e3:.0f} mm" if msg.min_distance_m >= 0 else "")
    return (f"#{msg.state_index} {msg.state_name} ({msg.method}, {msg.duration_s:.1f} s{near}): "
            f"replanned because {msg.reason}")
