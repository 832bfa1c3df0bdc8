"""Motions planned during execution from the simulation as it is (demo 2: mug in the microwave).

The planner's answer is checked by the other engine: every sample of the joint path is put
into the MuJoCo scene and its contacts are read there.
"""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from costeer.execution import SafetyLimits
from costeer.execution.active import anchor_frame
from costeer.motion.online import MotionRequest, OnlinePlanner
from costeer.motion.scene import live_shapes
from costeer.pipeline import load_inputs, plan_task
from costeer.resources import default_cats, library_dir
from costeer.robot import robot_spec
from costeer.sim import Simulation, build_scene

HINGE = "lab_microwave/door_hinge"
ROBOT = "edan_arm/"


@pytest.fixture(scope="module")
def demo2():  # type: ignore[no-untyped-def]
    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo2.yaml", default_cats())
    sct = plan_task(world, library).sct
    sim = Simulation(build_scene(world))
    planner = OnlinePlanner.for_simulation(world, sim)
    return world, sct, sim, planner


def _set_door(sim, angle_rad: float, speed_rad_s: float = 0.0) -> None:  # type: ignore[no-untyped-def]
    j = sim.model.joint(HINGE)
    sim.data.qpos[j.qposadr[0]] = angle_rad
    sim.data.qvel[j.dofadr[0]] = speed_rad_s
    mujoco.mj_forward(sim.model, sim.data)


def _pre_grasp_request(sct, sim, **extra) -> MotionRequest:  # type: ignore[no-untyped-def]
    state = next(s for s in sct.states if s.operation == "reach_full_pose"
                 and "grasp" in s.grounded_action)
    robot = sim.robot()
    ref = state.target.frame
    goal = robot.frame_pose(anchor_frame(ref)) @ ref.offset @ state.motion_ref.offset.inverse()
    snap = robot.state()
    info = robot.info
    return MotionRequest(info.instance, state.motion_ref.link, info.joint_names, snap.q, goal,
                         position_tol_m=0.005, angle_tol_rad=0.02,
                         finger_names=info.finger_joints, fingers=snap.fingers, **extra)


def _robot_contacts_along(sim, path) -> list[tuple[str, str, float]]:  # type: ignore[no-untyped-def]
    """Contacts (robot geom, other geom, depth) with every path sample put into MuJoCo."""
    m = sim.model
    data = mujoco.MjData(m)
    data.qpos[:] = sim.data.qpos
    adr = [m.joint(f"{ROBOT}{n}").qposadr[0] for n in path.joint_names]
    found = []
    for q in path.q:
        data.qpos[adr] = q
        mujoco.mj_forward(m, data)
        for c in data.contact[:data.ncon]:
            names = [m.body(m.geom_bodyid[g]).name for g in (c.geom1, c.geom2)]
            mine = [n.startswith(ROBOT) for n in names]
            if mine[0] != mine[1] and c.dist < -1e-3:
                found.append((names[0], names[1], float(c.dist)))
    return found


def test_the_open_door_is_where_the_simulation_has_it(demo2) -> None:
    _world, sct, sim, planner = demo2
    _set_door(sim, 0.0)
    closed = _pre_grasp_request(sct, sim)
    refused = planner.plan(closed)  # the pre-grasp is inside the shut microwave
    assert not refused.ok and refused.blocked
    assert refused.reason.startswith("the target is taken") and "door_panel" in refused.reason
    _set_door(sim, 1.6)
    plan = planner.plan(_pre_grasp_request(sct, sim))
    assert plan.ok, plan.reason
    path = plan.path
    assert _robot_contacts_along(sim, path) == []
    end = path.T_w_link[-1]
    d_m, d_rad = end.distance_to(closed.T_w_link_goal)
    assert d_m <= 0.005 * np.sqrt(3) + 1e-4 and d_rad <= 0.02 + 1e-3
    assert path.clearance_m in planner.clearances_m


def test_the_path_is_timed_within_the_speed_limits(demo2) -> None:
    _world, sct, sim, planner = demo2
    _set_door(sim, 1.6)
    request = _pre_grasp_request(sct, sim, max_speed_m_s=0.1, max_rate_rad_s=0.5)
    path = planner.plan(request).path
    assert path is not None
    dt = np.diff(path.time_s)
    assert np.all(dt > 0)
    dq = np.abs(np.diff(path.q, axis=0)).max(axis=1)
    assert np.all(dq / dt <= planner.joint_speed_rad_s + 1e-9)
    moves = [a.distance_to(b) for a, b in itertools.pairwise(path.T_w_link)]
    assert np.all(np.array([m for m, _ in moves]) / dt <= 0.1 + 1e-9)
    assert np.all(np.array([r for _, r in moves]) / dt <= 0.5 + 1e-9)
    assert np.allclose(path.q[0], request.q)  # it starts where the arm is


def test_the_hand_stays_in_the_workspace_box(demo2) -> None:
    _world, sct, sim, planner = demo2
    _set_door(sim, 1.6)
    box = SafetyLimits.for_robot(robot_spec("panda_wheelchair")).workspace
    path = planner.plan(_pre_grasp_request(sct, sim, workspace=box)).path
    assert path is not None
    assert max(box.distance(T) for T in path.T_w_link) == 0.0
    from costeer.geometry import Box

    elsewhere = Box.from_bounds([0.3, 0.5, 0.45], [0.6, 0.9, 1.0])  # the goal is outside it
    refused = planner.plan(_pre_grasp_request(sct, sim, workspace=elsewhere))
    assert not refused.ok


def test_a_swinging_door_is_an_obstacle_along_the_rest_of_its_travel(demo2) -> None:
    _world, _sct, sim, _planner = demo2
    _set_door(sim, 0.6)
    still = live_shapes(sim).moving["lab_microwave"]
    _set_door(sim, 0.6, speed_rad_s=1.5)
    swinging = live_shapes(sim).moving["lab_microwave"]
    assert len(swinging) > len(still)
    copies = [s for s in swinging if "door_panel~" in s.name]
    assert copies
    # the last copy is the door at its open limit: compare with the simulated door there
    limit = float(sim.model.joint(HINGE).range[1])
    _set_door(sim, limit)
    at_limit = next(s for s in live_shapes(sim).moving["lab_microwave"]
                    if s.name.endswith("door_panel"))
    last = max(copies, key=lambda s: int(s.name.rsplit("~", 1)[1]))
    assert last.pose.isclose(at_limit.pose, 1e-9, 1e-9)


def test_the_goal_keeps_the_joints_off_their_limits(demo2) -> None:
    _world, sct, sim, planner = demo2
    _set_door(sim, 1.6)
    request = _pre_grasp_request(sct, sim)
    path = planner.plan(request).path
    assert path is not None
    model = planner.models[request.robot]
    idx = [model.index(n) for n in request.joint_names]
    lo, hi = np.asarray(model.lower)[idx], np.asarray(model.upper)[idx]
    m = planner.limit_margin_rad
    assert m > 0
    assert np.all(path.q[-1] >= lo + m - 1e-6) and np.all(path.q[-1] <= hi - m + 1e-6)
