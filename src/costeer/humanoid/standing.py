"""The standing whole-body program the quasi-static planners share (the DRC's planner classes).

Every whole-body plan of the standing humanoid has the same core: a Drake
``InverseKinematics`` program on the prepared G1 URDF with a free-floating pelvis, the joint
limits, each sole corner held where it is (0.1 mm), the CoM's ground projection ``margin_m``
inside the convex hull of the soles (``ComInPolyhedronConstraint``) and a posture cost to the
start. :class:`StandingProgram` builds it; a planner class (a hand reach in
:mod:`~costeer.humanoid.reach`, a posture change in :mod:`~costeer.humanoid.posture`) adds its
own constraints and costs and calls :meth:`StandingProgram.solve`. The start comes from the
MuJoCo state (:func:`positions_from_mujoco`) or, with no simulation (``plan --check``), from
the standing posture put at a stance on the ground (:func:`standing_positions`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from costeer.humanoid.g1 import G1, HumanoidSpec, prepare_humanoid

__all__ = ["StandingProgram", "WholeBodyPosture", "positions_from_mujoco", "standing_positions"]


@dataclass(frozen=True)
class WholeBodyPosture:
    """A solved standing posture: what :func:`~costeer.humanoid.walking.move_to_posture`
    needs to execute it, and how the solve went."""

    ok: bool
    status: str
    joints: dict[str, float]
    """Joint angles [rad], by joint name."""
    base_pos_m: tuple[float, float, float]
    base_quat_wxyz: tuple[float, float, float, float]
    com_m: tuple[float, float, float]
    solve_ms: float


@lru_cache(maxsize=2)
def plant_for(spec: HumanoidSpec) -> Any:
    """The Drake plant of the prepared humanoid (built once per spec)."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(prepare_humanoid(spec).urdf_path))
    plant.Finalize()
    return plant


def _hinges(plant: Any) -> list[Any]:
    from pydrake.multibody.tree import JointIndex

    joints = (plant.get_joint(JointIndex(j)) for j in range(plant.num_joints()))
    return [j for j in joints if j.num_positions() == 1]


def positions_from_mujoco(model: Any, qpos: np.ndarray, spec: HumanoidSpec = G1) -> np.ndarray:
    """Drake positions of the plant for the MuJoCo state ``qpos`` of ``model``."""
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.math import RigidTransform

    plant = plant_for(spec)
    ctx = plant.CreateDefaultContext()
    quat = np.asarray(qpos[3:7], float)
    plant.SetFreeBodyPose(ctx, plant.GetBodyByName(spec.base_link),
                          RigidTransform(Quaternion(quat / np.linalg.norm(quat)), qpos[:3]))
    for joint in _hinges(plant):
        joint.set_angle(ctx, float(qpos[model.joint(joint.name()).qposadr[0]]))
    return np.asarray(plant.GetPositions(ctx)).copy()


def standing_positions(x_m: float, y_m: float, yaw_rad: float, ground_z_m: float = 0.0,
                       spec: HumanoidSpec = G1) -> np.ndarray:
    """Drake positions of the standing posture with the feet's midpoint at (x, y) facing
    ``yaw_rad`` and the soles on level ground at ``ground_z_m`` (no simulator needed)."""
    from pydrake.math import RigidTransform, RotationMatrix

    plant = plant_for(spec)
    ctx = plant.CreateDefaultContext()
    standing = dict(spec.standing)
    for joint in _hinges(plant):
        joint.set_angle(ctx, float(standing.get(joint.name(), 0.0)))
    base = plant.GetBodyByName(spec.base_link)
    plant.SetFreeBodyPose(ctx, base, RigidTransform())
    W = plant.world_frame()
    soles = [plant.CalcRelativeTransform(ctx, W, plant.GetFrameByName(f)).translation()
             for f in spec.feet]
    mid = 0.5 * (soles[0] + soles[1])
    lowest = min(p[2] for p in soles) - spec.sole_depth_m
    R = RotationMatrix.MakeZRotation(yaw_rad)
    offset = np.array([x_m, y_m, ground_z_m]) - R.multiply(np.array([mid[0], mid[1], lowest]))
    plant.SetFreeBodyPose(ctx, base, RigidTransform(R, offset))
    return np.asarray(plant.GetPositions(ctx)).copy()


class StandingProgram:
    """The shared program (see the module) from the start positions ``q_start``."""

    def __init__(self, q_start: np.ndarray, spec: HumanoidSpec = G1, margin_m: float = 0.03):
        from pydrake.multibody.inverse_kinematics import InverseKinematics
        from scipy.spatial import ConvexHull

        self.t0 = time.perf_counter()
        self.spec = spec
        self.plant = plant = plant_for(spec)
        self.ctx = plant.CreateDefaultContext()
        plant.SetPositions(self.ctx, q_start)
        self.q_start = np.asarray(q_start, float)
        self.W = W = plant.world_frame()
        self.ik = InverseKinematics(plant, with_joint_limits=True)
        self.q = self.ik.q()
        support: list[np.ndarray] = []
        self.sole_centres_m: list[np.ndarray] = []
        for foot in spec.feet:
            F = plant.GetFrameByName(foot)
            X = plant.CalcRelativeTransform(self.ctx, W, F)
            corners = []
            for cx, cy in spec.sole_corners_m:
                p_F = np.array([cx, cy, -spec.sole_depth_m])
                p_W = X.multiply(p_F)
                self.ik.AddPositionConstraint(F, p_F, W, p_W - 1e-4, p_W + 1e-4)
                corners.append(p_W)
            support.extend(c[:2] for c in corners)
            self.sole_centres_m.append(np.mean(corners, axis=0))
        hull = ConvexHull(np.asarray(support))
        A = np.zeros((len(hull.equations), 3))
        A[:, :2] = hull.equations[:, :2]
        b = -hull.equations[:, 2] - margin_m
        self.support_A, self.support_b = A[:, :2], b
        """The support polygon shrunk by the margin: ``A xy <= b``."""
        self.com_in_box_inequalities(A, b)
        self.ik.prog().AddQuadraticErrorCost(np.eye(len(self.q_start)), self.q_start, self.q)
        self.ik.prog().SetInitialGuess(self.q, self.q_start)

    def com_in_box_inequalities(self, A: np.ndarray, b: np.ndarray) -> None:
        """Add ``A com <= b`` (``A`` is k x 3, world frame) as a constraint on the CoM."""
        from pydrake.multibody.inverse_kinematics import ComInPolyhedronConstraint

        self.ik.prog().AddConstraint(ComInPolyhedronConstraint(
            self.plant, None, self.W, A, np.full(len(b), -np.inf), b, self.ik.context()), self.q)

    def feet_yaw_rad(self) -> float:
        """The feet's mean heading at the start [rad]."""
        yaws = []
        for foot in self.spec.feet:
            R = self.plant.CalcRelativeTransform(self.ctx, self.W,
                                                 self.plant.GetFrameByName(foot)).rotation()
            yaws.append(R.ToRollPitchYaw().yaw_angle())
        return float(np.arctan2(np.mean(np.sin(yaws)), np.mean(np.cos(yaws))))

    def point_m(self, frame: str, p_F: Any) -> np.ndarray:
        """Where point ``p_F`` of ``frame`` is in the world at the solved (or start) posture."""
        return np.asarray(self.plant.CalcRelativeTransform(
            self.ctx, self.W, self.plant.GetFrameByName(frame)).multiply(np.asarray(p_F, float)))

    def solve(self, solver: Any = None) -> tuple[Any, WholeBodyPosture]:
        """Solve (SNOPT by default; ``solver`` e.g. Drake's ``IpoptSolver()``); afterwards
        :attr:`ctx` holds the solution. Returns Drake's result and the posture."""
        from pydrake.solvers import Solve

        prog = self.ik.prog()
        result = Solve(prog) if solver is None else solver.Solve(prog)
        plant, ctx = self.plant, self.ctx
        plant.SetPositions(ctx, result.GetSolution(self.q))
        joints = {j.name(): float(j.get_angle(ctx)) for j in _hinges(plant)}
        base = plant.GetFreeBodyPose(ctx, plant.GetBodyByName(self.spec.base_link))
        quat = base.rotation().ToQuaternion()
        posture = WholeBodyPosture(
            bool(result.is_success()), str(result.get_solution_result()).split(".")[-1], joints,
            tuple(base.translation()), (quat.w(), quat.x(), quat.y(), quat.z()),
            tuple(plant.CalcCenterOfMassPositionInWorld(ctx)),
            (time.perf_counter() - self.t0) * 1e3)
        return result, posture
