"""Whole-body control by an inverse-dynamics QP on the MuJoCo model (solved by daqp).

Unknowns: joint accelerations ``qdd`` (floating base included) and a force at each corner of
each stance sole. Constraints: the floating base's equations of motion (``M qdd + h = J_c' f``
on the six unactuated rows), stance soles do not accelerate, forces inside linearised
friction cones with a minimum normal force, and joint torques within the motors' limits.
Costs: CoM acceleration (plan + PD), pelvis and torso orientation, the swing sole's path, a
posture, small forces. The torques follow from the rows of the actuated joints.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from costeer.humanoid.g1 import G1, HumanoidSpec
from costeer.humanoid.walking.gait import Reference

__all__ = ["ControllerGains", "WholeBodyController"]


@dataclass(frozen=True)
class ControllerGains:
    com_kp: float = 80.0
    com_kd: float = 18.0
    com_w: float = 20.0
    swing_kp: float = 600.0
    swing_kd: float = 50.0
    swing_w: float = 10.0
    pelvis_kp: float = 300.0
    pelvis_kd: float = 35.0
    pelvis_w: float = 5.0
    torso_w: float = 2.0
    posture_kp: float = 100.0
    posture_kd: float = 20.0
    posture_w: float = 0.05
    stance_kd: float = 20.0
    force_w: float = 1e-5
    friction: float = 0.7
    """Friction coefficient assumed by the cones (the scene has 1.0)."""
    min_force_n: float = 2.0


def _rz(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _orientation_error(R: np.ndarray, R_des: np.ndarray) -> np.ndarray:
    """Small-angle rotation (world frame) that turns ``R`` towards ``R_des``."""
    return 0.5 * (np.cross(R[:, 0], R_des[:, 0]) + np.cross(R[:, 1], R_des[:, 1])
                  + np.cross(R[:, 2], R_des[:, 2]))


class WholeBodyController:
    """Torques for one control tick from the measured state and the gait's reference."""

    def __init__(self, model: Any, spec: HumanoidSpec = G1,
                 gains: ControllerGains = ControllerGains()):
        import mujoco

        self.mujoco = mujoco
        self.m = model
        self.spec = spec
        self.gains = gains
        self.nv = model.nv
        self.foot_body = {"left": model.body(spec.feet[0]).id, "right": model.body(spec.feet[1]).id}
        self.sole_site = {"left": model.site(f"{spec.feet[0]}_sole").id,
                          "right": model.site(f"{spec.feet[1]}_sole").id}
        self.pelvis = model.body(spec.base_link).id
        self.torso = model.body("torso_link").id
        self.act_dof = np.array([model.jnt_dofadr[model.actuator_trnid[a, 0]]
                                 for a in range(model.nu)])
        self.act_qpos = np.array([model.jnt_qposadr[model.actuator_trnid[a, 0]]
                                  for a in range(model.nu)])
        self.tau_max = model.actuator_ctrlrange[:, 1].copy()
        self.q_nominal = model.key("standing").qpos[self.act_qpos].copy()
        corners = np.asarray(spec.sole_corners_m)
        self.corners_local = np.column_stack([corners, np.full(len(corners), -spec.sole_depth_m)])
        self._M = np.zeros((self.nv, self.nv))
        self._jp = np.zeros((3, self.nv))
        self._jr = np.zeros((3, self.nv))
        self.last_status = 0

    def _jac_site(self, data: Any, site: int) -> tuple[np.ndarray, np.ndarray]:
        self.mujoco.mj_jacSite(self.m, data, self._jp, self._jr, site)
        return self._jp.copy(), self._jr.copy()

    def _jdot_qdot(self, data: Any, body: int, point: np.ndarray) -> np.ndarray:
        jp, jr = np.zeros((3, self.nv)), np.zeros((3, self.nv))
        self.mujoco.mj_jacDot(self.m, data, jp, jr, point, body)
        return np.concatenate([jp @ data.qvel, jr @ data.qvel])

    def compute(self, data: Any, ref: Reference) -> np.ndarray:
        """Joint torques (one per actuator) for the state in ``data`` (after mj_forward)."""
        import daqp

        mj, m, g, nv = self.mujoco, self.m, self.gains, self.nv
        qvel = data.qvel
        mj.mj_fullM(m, data, self._M)
        M = self._M
        h = data.qfrc_bias - data.qfrc_passive
        # contact points of the stance soles
        contacts = []
        for foot in ref.stance:
            body = self.foot_body[foot]
            R = data.xmat[body].reshape(3, 3)
            for c in self.corners_local:
                point = data.xpos[body] + R @ c
                jp = np.zeros((3, nv))
                mj.mj_jac(m, data, jp, None, point, body)
                contacts.append(jp)
        nc = len(contacts)
        nx = nv + 3 * nc
        Jc = np.vstack(contacts) if contacts else np.zeros((0, nv))
        H = np.zeros((nx, nx))
        f = np.zeros(nx)

        def task(J: np.ndarray, b: np.ndarray, w: float) -> None:
            H[:nv, :nv] += 2 * w * J.T @ J
            f[:nv] -= 2 * w * J.T @ b

        # CoM
        jcom = np.zeros((3, nv))
        mj.mj_jacSubtreeCom(m, data, jcom, self.pelvis)
        com = data.subtree_com[self.pelvis]
        vcom = jcom @ qvel
        a_com = (ref.com_acc_m_s2 + g.com_kp * (ref.com_m - com)
                 + g.com_kd * (ref.com_vel_m_s - vcom))
        task(jcom, a_com, g.com_w)
        # pelvis and torso upright, facing the reference heading
        R_des = _rz(ref.yaw_rad) if ref.pelvis_R is None else ref.pelvis_R
        trunk = ((self.pelvis, g.pelvis_w),) if ref.posture_rad is not None else \
            ((self.pelvis, g.pelvis_w), (self.torso, g.torso_w))
        for body, w in trunk:
            jr = np.zeros((3, nv))
            mj.mj_jacBody(m, data, None, jr, body)
            R = data.xmat[body].reshape(3, 3)
            err = _orientation_error(R, R_des)
            task(jr, g.pelvis_kp * err - g.pelvis_kd * (jr @ qvel), w)
        # swing sole
        if ref.swing is not None:
            foot, p_ref, v_ref, a_ref, yaw = ref.swing
            site = self.sole_site[foot]
            jp, jr = self._jac_site(data, site)
            bias = self._jdot_qdot(data, self.foot_body[foot], data.site_xpos[site])
            p = data.site_xpos[site]
            v = jp @ qvel
            R = data.site_xmat[site].reshape(3, 3)
            a_lin = a_ref + g.swing_kp * (p_ref - p) + g.swing_kd * (v_ref - v)
            a_ang = g.swing_kp * _orientation_error(R, _rz(yaw)) - g.swing_kd * (jr @ qvel)
            task(np.vstack([jp, jr]), np.concatenate([a_lin, a_ang]) - bias, g.swing_w)
        # posture of the actuated joints
        q = data.qpos[self.act_qpos]
        qd = qvel[self.act_dof]
        S = np.zeros((len(self.act_dof), nv))
        S[np.arange(len(self.act_dof)), self.act_dof] = 1.0
        if ref.posture_rad is None:
            task(S, g.posture_kp * (self.q_nominal - q) - g.posture_kd * qd, g.posture_w)
        else:  # moving to a planned whole-body posture: the posture leads
            task(S, g.posture_kp * (ref.posture_rad - q) - g.posture_kd * qd, 20 * g.posture_w)
        H[:nv, :nv] += 1e-6 * np.eye(nv)
        H[nv:, nv:] += 2 * g.force_w * np.eye(3 * nc)

        rows, lo, hi, sense = [], [], [], []

        def add(A: np.ndarray, lower: np.ndarray, upper: np.ndarray, eq: bool) -> None:
            rows.append(A)
            lo.append(lower)
            hi.append(upper)
            sense.append(np.full(len(lower), 5 if eq else 0, dtype=np.int32))

        # floating base: M_b qdd - Jc_b' f = -h_b
        add(np.hstack([M[:6], -Jc[:, :6].T]), -h[:6], -h[:6], True)
        # stance soles do not accelerate (damped)
        for foot in ref.stance:
            site = self.sole_site[foot]
            jp, jr = self._jac_site(data, site)
            J = np.vstack([jp, jr])
            b = -self._jdot_qdot(data, self.foot_body[foot], data.site_xpos[site]) \
                - g.stance_kd * (J @ qvel)
            add(np.hstack([J, np.zeros((6, 3 * nc))]), b, b, True)
        # friction pyramids and minimum normal force
        if nc:
            mu = g.friction
            cone = np.array([[1, 0, -mu], [-1, 0, -mu], [0, 1, -mu], [0, -1, -mu], [0, 0, -1]])
            A = np.zeros((5 * nc, nx))
            for i in range(nc):
                A[5 * i:5 * i + 5, nv + 3 * i:nv + 3 * i + 3] = cone
            upper = np.tile([0, 0, 0, 0, -g.min_force_n], nc).astype(float)
            add(A, np.full(5 * nc, -1e30), upper, False)
        # torque limits
        Ma = M[self.act_dof]
        A = np.hstack([Ma, -Jc[:, self.act_dof].T])
        add(A, -self.tau_max - h[self.act_dof], self.tau_max - h[self.act_dof], False)

        A = np.vstack(rows)
        lower, upper = np.concatenate(lo), np.concatenate(hi)
        x, _fval, status, _info = daqp.solve(H, f, A, upper, lower, np.concatenate(sense))
        self.last_status = int(status)
        if status < 1:
            return self._fallback(data)
        qdd, forces = x[:nv], x[nv:]
        tau = Ma @ qdd + h[self.act_dof] - Jc[:, self.act_dof].T @ forces
        return np.clip(tau, -self.tau_max, self.tau_max)

    def _fallback(self, data: Any) -> np.ndarray:
        """Joint PD to the standing posture with gravity's torque, if the QP fails."""
        q = data.qpos[self.act_qpos]
        qd = data.qvel[self.act_dof]
        tau = 150.0 * (self.q_nominal - q) - 5.0 * qd + data.qfrc_bias[self.act_dof]
        return np.clip(tau, -self.tau_max, self.tau_max)
