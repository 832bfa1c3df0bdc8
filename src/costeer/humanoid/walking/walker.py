"""Walk a footstep plan in MuJoCo: the gait plan, the whole-body controller, fall detection.

:func:`walk` simulates the G1 on a terrain from its standing keyframe, tracks the gait with
:class:`~costeer.humanoid.walking.wbc.WholeBodyController` at every physics step, and stops
on a fall: the pelvis more than 0.25 m below its start, the trunk tilted over 0.6 rad, or any
part but a sole touching the terrain. The state comes from the simulator (no estimator).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from costeer.humanoid.footsteps.types import Foot, FootPose, FootstepPlan, Stance
from costeer.humanoid.g1 import G1, HumanoidSpec
from costeer.humanoid.terrain import Terrain
from costeer.humanoid.walking.gait import GaitOptions, plan_gait
from costeer.humanoid.walking.wbc import ControllerGains, WholeBodyController

__all__ = ["PostureResult", "WalkResult", "Walker", "move_to_posture", "start_stance", "walk"]

FALL_DROP_M = 0.25
FALL_TILT_RAD = 0.6


@dataclass(frozen=True)
class WalkResult:
    """How a walk went."""

    fell: bool
    reason: str
    """Why it stopped early ("" when it finished)."""
    duration_s: float
    steps_planned: int
    landing_errors_m: tuple[float, ...]
    """Per executed step, the horizontal distance of the landed foot from its footstep [m]."""
    final_error_m: float
    """Distance of the final feet midpoint from the planned one [m]."""
    qp_failures: int = 0
    trace: dict = field(default_factory=dict, repr=False)

    @property
    def drift_m_per_step(self) -> float:
        return self.final_error_m / max(self.steps_planned, 1)


def start_stance(model: Any, data: Any, spec: HumanoidSpec = G1) -> Stance:
    """The feet's poses (sole frames) in the simulator's current state."""
    poses = []
    feet: tuple[Foot, Foot] = ("left", "right")
    for foot, link in zip(feet, spec.feet, strict=True):
        site = model.site(f"{link}_sole").id
        p = data.site_xpos[site]
        R = data.site_xmat[site].reshape(3, 3)
        poses.append(FootPose(foot, float(p[0]), float(p[1]), float(max(p[2], 0.0)),
                              float(np.arctan2(R[1, 0], R[0, 0]))))
    return Stance(poses[0], poses[1])


class Walker:
    """A simulation of the humanoid on one terrain, ready to walk plans one after another."""

    def __init__(self, terrain: Terrain, spec: HumanoidSpec = G1,
                 gains: ControllerGains | None = None):
        import mujoco

        from costeer.humanoid.scene import build_scene

        self.mujoco = mujoco
        self.terrain = terrain
        self.spec = spec
        self.model = build_scene(terrain, spec)
        self.data = mujoco.MjData(self.model)
        mujoco.mj_resetDataKeyframe(self.model, self.data, self.model.key("standing").id)
        mujoco.mj_forward(self.model, self.data)
        self.controller = WholeBodyController(self.model, spec, gains or ControllerGains())
        self.sole_geoms = {self.model.geom(f"{link}_sole").id for link in spec.feet}
        self.terrain_geoms = {i for i in range(self.model.ngeom)  # floor and patches, not tables
                              if self.model.geom_bodyid[i] == 0 and
                              not (self.model.geom(i).name or "").startswith("obstacle_")}
        self.pelvis = self.model.body(spec.base_link).id
        self.z0 = float(self.data.xpos[self.pelvis][2])

    def stance(self) -> Stance:
        return start_stance(self.model, self.data, self.spec)

    def settle(self, seconds: float = 0.5) -> None:
        """Stand still under control (lets the contacts settle after a reset)."""
        plan = FootstepPlan((), self.stance(), self.stance(), True, 0.0, 0.0, 0.0)
        self.walk(plan, GaitOptions(first_shift_s=0.0, final_rest_s=seconds))

    def _fallen(self) -> str:
        d = self.data
        if d.xpos[self.pelvis][2] < self.z0 - FALL_DROP_M + self._ground():
            return "the pelvis dropped"
        up = d.xmat[self.pelvis].reshape(3, 3)[:, 2]
        if np.arccos(np.clip(up[2], -1, 1)) > FALL_TILT_RAD:
            return "the trunk tilted over"
        for i in range(d.ncon):
            c = d.contact[i]
            pair = {int(c.geom1), int(c.geom2)}
            if pair & self.terrain_geoms and not pair & self.sole_geoms:
                name = self.model.geom(int(c.geom1 if c.geom1 not in self.terrain_geoms
                                            else c.geom2)).name
                body = self.model.body(self.model.geom_bodyid[int(c.geom1 if c.geom1 not in
                                        self.terrain_geoms else c.geom2)]).name
                return f"{name or body} touched the terrain"
        return ""

    def _ground(self) -> float:
        xy = self.data.xpos[self.pelvis][:2]
        return self.terrain.height_at(xy)

    def walk(self, plan: FootstepPlan, options: GaitOptions | None = None,
             on_tick: Callable[[float], None] | None = None, record: bool = False) -> WalkResult:
        """Execute ``plan`` from the current state; stop early on a fall."""
        mj, m, d = self.mujoco, self.model, self.data
        options = options or GaitOptions()
        mj.mj_forward(m, d)
        com0 = d.subtree_com[self.pelvis][:2].copy()
        gait = plan_gait(plan, com0, options)
        dt = m.opt.timestep
        n_ticks = round(gait.duration_s / dt)
        landing: list[float] = []
        phase_seen = -1
        failures = 0
        trace: dict[str, list] = {"t": [], "com": [], "com_ref": []}
        reason = ""
        t = 0.0
        for _k in range(n_ticks):
            ref = gait.reference(t)
            i = gait.phase_index(t)
            if i != phase_seen:
                sw = gait.phases[phase_seen].swing if phase_seen >= 0 else None
                if sw is not None:
                    landed = self.stance().foot(sw.foot)
                    landing.append(float(np.linalg.norm(landed.xy - sw.end.xy)))
                phase_seen = i
            tau = self.controller.compute(d, ref)
            failures += int(self.controller.last_status < 1)
            d.ctrl[:] = tau
            mj.mj_step(m, d)
            mj.mj_forward(m, d)
            t += dt
            if record:
                trace["t"].append(t)
                trace["com"].append(d.subtree_com[self.pelvis].copy())
                trace["com_ref"].append(ref.com_m.copy())
            if on_tick is not None:
                on_tick(t)
            reason = self._fallen()
            if reason:
                break
        planned = plan.final_stance()
        now = self.stance()
        mid_plan = 0.5 * (planned.left.xy + planned.right.xy)
        mid_now = 0.5 * (now.left.xy + now.right.xy)
        return WalkResult(bool(reason), reason, t, plan.n_steps, tuple(landing),
                          float(np.linalg.norm(mid_now - mid_plan)), failures,
                          trace if record else {})


@dataclass(frozen=True)
class PostureResult:
    """How a move to a whole-body posture went."""

    fell: bool
    reason: str
    duration_s: float
    joint_error_rad: float
    """Largest joint error at the end [rad]."""
    com_error_m: float
    """Distance of the CoM from the planned one at the end [m]."""


def _smooth(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10 - 15 * s + 6 * s * s)


def move_to_posture(walker: Walker, joints: dict[str, float], com_m: np.ndarray,
                    pelvis_quat_wxyz: np.ndarray, duration_s: float = 2.0,
                    hold_s: float = 1.0) -> PostureResult:
    """Move from the current state to a planned double-support posture (both feet stay)."""
    from costeer.humanoid.walking.gait import Reference

    mj, m, d = walker.mujoco, walker.model, walker.data
    ctrl = walker.controller
    mj.mj_forward(m, d)
    q0 = d.qpos[ctrl.act_qpos].copy()
    q1 = q0.copy()
    for a in range(m.nu):
        name = m.joint(m.actuator_trnid[a, 0]).name
        q1[a] = joints.get(name, q0[a])
    c0 = d.subtree_com[walker.pelvis].copy()
    c1 = np.asarray(com_m, float)
    quat0 = d.xquat[walker.pelvis].copy()
    quat1 = np.asarray(pelvis_quat_wxyz, float)
    if quat0 @ quat1 < 0:
        quat1 = -quat1
    R = np.zeros(9)
    stance = walker.stance()
    feet: dict[Foot, FootPose] = {"left": stance.left, "right": stance.right}
    dt = m.opt.timestep
    t, reason = 0.0, ""
    for _ in range(round((duration_s + hold_s) / dt)):
        s = _smooth(t / duration_s)
        ds = (_smooth(min(t / duration_s + 1e-3, 1.0)) - s) / (1e-3 * duration_s)
        quat = (1 - s) * quat0 + s * quat1  # normalised lerp of the pelvis orientation
        mj.mju_quat2Mat(R, quat / np.linalg.norm(quat))
        ref = Reference(c0 + s * (c1 - c0), ds * (c1 - c0), np.zeros(3), 0.0,
                        ("left", "right"), feet, None, q0 + s * (q1 - q0), R.reshape(3, 3))
        d.ctrl[:] = ctrl.compute(d, ref)
        mj.mj_step(m, d)
        mj.mj_forward(m, d)
        t += dt
        reason = walker._fallen()
        if reason:
            break
    return PostureResult(bool(reason), reason, t,
                         float(np.max(np.abs(d.qpos[ctrl.act_qpos] - q1))),
                         float(np.linalg.norm(d.subtree_com[walker.pelvis] - c1)))


def walk(terrain: Terrain, plan: FootstepPlan, options: GaitOptions | None = None) -> WalkResult:
    """Walk ``plan`` on ``terrain`` from the standing keyframe (a fresh simulation)."""
    return Walker(terrain).walk(plan, options)
