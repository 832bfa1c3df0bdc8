"""``plan --check`` for a humanoid: every walk_to has a footstep plan, every reach a standing
whole-body posture, in order, from where the previous state leaves the robot.

The robot starts in its standing keyframe at the world origin (as :mod:`costeer.humanoid.task`
starts it). A ``walk_to`` state is feasible when the footstep planner finds steps from the
current feet to the state's stance frame on the world's terrain (N = 1..``max_steps``); the
feet are then assumed to stand on the stance and the robot in its standing posture there. A
reach state is feasible when the reach-while-standing check
(:func:`costeer.humanoid.can_reach.can_reach`: feet fixed, CoM over the soles, the point on
the target) plans it from the current posture, and a refusal says how close the closest
posture comes; the posture found is where the next state starts. Nothing is simulated: the
check is kinematic and quasi-static, as the DRC's planners were; execution adds the walking
controller.
"""

from __future__ import annotations

import time

import numpy as np

from costeer.humanoid.footsteps import FootstepPlanner, FootstepProblem, Stance
from costeer.motion.feasibility import FeasibilityReport, StateCheck
from costeer.robot.humanoid_spec import HumanoidSpec
from costeer.sct.model import SCT
from costeer.world import World

__all__ = ["check_humanoid_sct"]


def check_humanoid_sct(sct: SCT, world: World, spec: HumanoidSpec) -> FeasibilityReport:
    """Check an SCT for a humanoid (see the module); stops at the first failing state."""
    import mujoco

    from costeer.humanoid.can_reach import can_reach
    from costeer.humanoid.g1 import prepare_humanoid
    from costeer.humanoid.task import HUMANOID_OPERATIONS
    from costeer.humanoid.walking.walker import start_stance
    from costeer.humanoid.world_terrain import terrain_of_world

    t_all = time.perf_counter()
    terrain = terrain_of_world(world)
    model = mujoco.MjModel.from_xml_path(str(prepare_humanoid(spec).mjcf_path))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("standing").id)
    standing = data.qpos.copy()
    mujoco.mj_kinematics(model, data)
    stance = start_stance(model, data, spec)
    planner = FootstepPlanner()
    out: list[StateCheck] = []
    for state in sct.states:
        t0 = time.perf_counter()
        if state.operation not in HUMANOID_OPERATIONS:
            out.append(StateCheck(state.index, state.operation, state.robot, False, 0.0, 0.0,
                                  f"a humanoid executes {', '.join(HUMANOID_OPERATIONS)}"))
            break
        frame = state.target.frame
        T = frame.pose_world if frame is not None else None
        if T is None:
            out.append(StateCheck(state.index, state.operation, state.robot, False, 0.0, 0.0,
                                  "the target is not an object's frame"))
            break
        p = np.asarray(T.translation_m, float)
        if state.operation == "walk_to":
            yaw = float(np.arctan2(T.rotation[1, 0], T.rotation[0, 0]))
            goal = Stance.at(float(p[0]), float(p[1]), yaw, spec.stance_width_m,
                             z_m=terrain.height_at(p[:2]))
            n_max = int(state.transition.threshold or 10)
            plan = planner.plan(FootstepProblem(terrain, stance, goal), n_max=n_max)
            ok = plan.reached
            out.append(StateCheck(
                state.index, state.operation, state.robot, ok, time.perf_counter() - t0,
                plan.position_error_m, f"ok ({plan.n_steps} steps)" if ok else
                f"no plan of at most {n_max} steps reaches the stance (the closest ends "
                f"{plan.position_error_m:.2f} m off)", motion="footsteps"))
            if not ok:
                break
            stance = plan.final_stance()
            data.qpos[:] = _standing_at(standing, goal)
            continue
        ref = state.motion_ref
        hand = spec.hand_of_link(ref.link) if ref is not None and ref.link else None
        if ref is None or hand is None:
            out.append(StateCheck(state.index, state.operation, state.robot, False, 0.0, 0.0,
                                  "the actuated frame is not on a hand link"))
            break
        x, y, z = (float(v) for v in ref.offset.translation_m)
        point = (x, y, z)
        check = can_reach(hand, p, model=model, qpos=data.qpos, spec=spec, point_m=point)
        out.append(StateCheck(state.index, state.operation, state.robot, check.planned,
                              time.perf_counter() - t0, check.miss_m,
                              "ok" if check.planned else f"no standing reach of the {hand} "
                              f"hand: the closest posture misses by {check.miss_m:.3f} m",
                              motion="reach"))
        if not check.planned:
            break
        reach = check.posture
        for name, value in reach.joints.items():
            data.qpos[model.joint(name).qposadr[0]] = value
        data.qpos[:3] = reach.base_pos_m
        data.qpos[3:7] = reach.base_quat_wxyz
    ok = len(out) == len(sct.states) and all(s.ok for s in out)
    return FeasibilityReport(ok, tuple(out), {}, time.perf_counter() - t_all)


def _standing_at(standing: np.ndarray, goal: Stance) -> np.ndarray:
    """The standing keyframe moved onto a stance (base over the feet's midpoint, turned)."""
    q = standing.copy()
    mid = 0.5 * (goal.left.xy + goal.right.xy)
    yaw = 0.5 * (goal.left.yaw_rad + goal.right.yaw_rad)
    q[0], q[1] = mid[0] + standing[0], mid[1] + standing[1]
    q[2] = standing[2] + goal.left.z_m
    q[3:7] = (np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2))
    return q
