"""Quasi-static whole-body reach for the humanoid: one hand to a point, both feet fixed, the
centre of mass over the support polygon (the DRC's whole-body IK planner class).

A Drake ``InverseKinematics`` program on the prepared G1 URDF with a free-floating pelvis:
each sole corner stays where it is, the CoM's ground projection stays ``margin_m`` inside the
convex hull of the soles (``ComInPolyhedronConstraint``), the hand's palm point reaches the
target within ``tolerance_m``, and the posture stays close to the current one. SNOPT solves
it. The answer is a joint-space posture that :meth:`Walker.move_to_posture` executes with the
walking controller in double support.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal

import numpy as np

from costeer.humanoid.g1 import G1, HumanoidSpec, prepare_humanoid

__all__ = ["HANDS", "ReachPlan", "plan_reach"]

HANDS = {name: (hand.link, hand.palm_point_m) for name, hand in G1.hands}
"""Per hand of the G1: the link and the palm point in its frame [m] that reaches the target
(the spec's ``hands``; other specs: :meth:`HumanoidSpec.hand`)."""


@dataclass(frozen=True)
class ReachPlan:
    """A whole-body posture that puts a hand on a point while standing."""

    ok: bool
    status: str
    joints: dict[str, float]
    """Joint angles of the posture [rad], by joint name."""
    base_pos_m: tuple[float, float, float]
    base_quat_wxyz: tuple[float, float, float, float]
    com_m: tuple[float, float, float]
    hand_m: tuple[float, float, float]
    """Where the palm point ends [m] (world)."""
    solve_ms: float


@lru_cache(maxsize=2)
def _plant(spec: HumanoidSpec) -> Any:
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(prepare_humanoid(spec).urdf_path))
    plant.Finalize()
    return plant


def _set_from_mujoco(plant: Any, ctx: Any, model: Any, qpos: np.ndarray,
                     spec: HumanoidSpec) -> None:
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.math import RigidTransform
    from pydrake.multibody.tree import JointIndex

    quat = np.asarray(qpos[3:7], float)
    plant.SetFreeBodyPose(ctx, plant.GetBodyByName(spec.base_link),
                          RigidTransform(Quaternion(quat / np.linalg.norm(quat)), qpos[:3]))
    for j in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(j))
        if joint.num_positions() == 1:
            joint.set_angle(ctx, float(qpos[model.joint(joint.name()).qposadr[0]]))


def plan_reach(model: Any, qpos: np.ndarray, hand: Literal["left", "right"],
               target_m: np.ndarray, spec: HumanoidSpec = G1, margin_m: float = 0.03,
               tolerance_m: float = 0.002,
               point_m: tuple[float, float, float] | None = None) -> ReachPlan:
    """Plan a standing reach from the MuJoCo state ``qpos`` (of ``model``): the hand's palm
    point (or ``point_m`` in the hand's link) to ``target_m``."""
    from pydrake.multibody.inverse_kinematics import (
        ComInPolyhedronConstraint,
        InverseKinematics,
    )
    from pydrake.multibody.tree import JointIndex
    from pydrake.solvers import Solve
    from scipy.spatial import ConvexHull

    t0 = time.perf_counter()
    plant = _plant(spec)
    ctx = plant.CreateDefaultContext()
    _set_from_mujoco(plant, ctx, model, qpos, spec)
    q_now = plant.GetPositions(ctx).copy()
    W = plant.world_frame()
    ik = InverseKinematics(plant, with_joint_limits=True)
    q = ik.q()
    support = []
    for foot in spec.feet:
        F = plant.GetFrameByName(foot)
        X = plant.CalcRelativeTransform(ctx, W, F)
        for cx, cy in spec.sole_corners_m:
            p_F = np.array([cx, cy, -spec.sole_depth_m])
            p_W = X.multiply(p_F)
            ik.AddPositionConstraint(F, p_F, W, p_W - 1e-4, p_W + 1e-4)
            support.append(p_W[:2])
    hull = ConvexHull(np.asarray(support))
    A = np.zeros((len(hull.equations), 3))
    A[:, :2] = hull.equations[:, :2]
    b = -hull.equations[:, 2] - margin_m
    ik.prog().AddConstraint(ComInPolyhedronConstraint(plant, None, W, A, np.full(len(b), -np.inf),
                                                      b, ik.context()), q)
    link = spec.hand(hand).link
    point = point_m if point_m is not None else spec.hand(hand).palm_point_m
    target = np.asarray(target_m, float)
    ik.AddPositionConstraint(plant.GetFrameByName(link), np.asarray(point), W,
                             target - tolerance_m, target + tolerance_m)
    ik.prog().AddQuadraticErrorCost(np.eye(len(q_now)), q_now, q)
    ik.prog().SetInitialGuess(q, q_now)
    result = Solve(ik.prog())
    qs = result.GetSolution(q)
    plant.SetPositions(ctx, qs)
    hand_m = plant.CalcRelativeTransform(ctx, W, plant.GetFrameByName(link)).multiply(
        np.asarray(point))
    joints = {}
    for j in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(j))
        if joint.num_positions() == 1:
            joints[joint.name()] = float(joint.get_angle(ctx))
    base = plant.GetFreeBodyPose(ctx, plant.GetBodyByName(spec.base_link))
    quat = base.rotation().ToQuaternion()
    ok = bool(result.is_success()) and float(np.linalg.norm(hand_m - target)) <= 2 * tolerance_m
    return ReachPlan(ok, str(result.get_solution_result()).split(".")[-1], joints,
                     tuple(base.translation()), (quat.w(), quat.x(), quat.y(), quat.z()),
                     tuple(plant.CalcCenterOfMassPositionInWorld(ctx)), tuple(hand_m),
                     (time.perf_counter() - t0) * 1e3)
