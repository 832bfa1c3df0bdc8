"""The robot side's motion planner in a worker process (demo 2: mug in the microwave).

It must answer as the in-process planner does, from the scene as measured at each request
(the door where the simulation has it now, not where it was at start), and it must plan in
the other process: the robot side's own process spends (almost) no processor time on it, and
its link thread keeps publishing the robot state while the executor waits for the motion.
"""

from __future__ import annotations

import time

import mujoco
import numpy as np
import pytest

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.execution.active import anchor_frame
from costeer.motion.online import MotionRequest, OnlinePlanner, StartRequest
from costeer.pipeline import load_inputs, plan_task
from costeer.remote import GuardedRobot
from costeer.remote.planner_process import PlannerProcess
from costeer.resources import default_cats, library_dir
from costeer.sim import Simulation, build_scene

pytestmark = pytest.mark.slow

HINGE = "lab_microwave/door_hinge"


@pytest.fixture(scope="module")
def demo2():  # type: ignore[no-untyped-def]
    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo2.yaml", default_cats())
    sct = plan_task(world, library).sct
    sim = Simulation(build_scene(world))
    with PlannerProcess(world, sim) as remote:
        remote.wait_ready()
        yield world, sct, sim, remote


def _set_door(sim, angle_rad: float) -> None:  # type: ignore[no-untyped-def]
    j = sim.model.joint(HINGE)
    sim.data.qpos[j.qposadr[0]] = angle_rad
    sim.data.qvel[j.dofadr[0]] = 0.0
    mujoco.mj_forward(sim.model, sim.data)


def _pre_grasp(sct, sim) -> MotionRequest:  # type: ignore[no-untyped-def]
    state = next(s for s in sct.states if s.operation == "reach_full_pose"
                 and "grasp" in s.grounded_action)
    robot = sim.robot()
    ref = state.target.frame
    goal = robot.frame_pose(anchor_frame(ref)) @ ref.offset @ state.motion_ref.offset.inverse()
    snap, info = robot.state(), robot.info
    return MotionRequest(info.instance, state.motion_ref.link, info.joint_names, snap.q, goal,
                         position_tol_m=0.005, angle_tol_rad=0.02,
                         finger_names=info.finger_joints, fingers=snap.fingers)


def test_answers_from_the_scene_measured_at_each_request(demo2) -> None:
    world, sct, sim, remote = demo2
    _set_door(sim, 0.0)  # the worker was started with the door shut, as the scene begins
    shut = remote.plan(_pre_grasp(sct, sim))
    assert not shut.ok and shut.blocked  # the pre-grasp is inside the shut microwave
    _set_door(sim, 1.6)  # opened after the worker started: it must see it open
    request = _pre_grasp(sct, sim)
    opened = remote.plan(request)
    local = OnlinePlanner.for_simulation(world, sim).plan(request)
    assert opened.ok and local.ok, (opened.reason, local.reason)
    assert opened.path is not None and local.path is not None
    assert opened.path.joint_names == local.path.joint_names
    # the same planner on the same scene and seed: the same path
    np.testing.assert_allclose(opened.path.q[-1], local.path.q[-1], atol=1e-6)


def test_checks_the_start_as_the_in_process_planner_does(demo2) -> None:
    world, _sct, sim, remote = demo2
    _set_door(sim, 0.0)
    robot = sim.robot()
    snap, info = robot.state(), robot.info
    request = StartRequest(info.instance, "panda_hand", info.joint_names, snap.q,
                           info.finger_joints, snap.fingers)
    answer, local = remote.check_start(request), OnlinePlanner.for_simulation(
        world, sim).check_start(request)
    assert answer.ok and local.ok and answer.reason == local.reason == "ok"


def test_plans_in_the_other_process_while_the_state_goes_on(demo2, networks, listen) -> None:
    _world, sct, sim, remote = demo2
    _set_door(sim, 1.6)
    request = _pre_grasp(sct, sim)
    states = listen(networks[0], "^ROBOT_STATE$")
    with GuardedRobot(sim.robot(), networks[0]):
        while not states.on("ROBOT_STATE"):  # (bounded by the test's own timeout)
            time.sleep(0.01)
        cpu0, t0 = time.process_time(), time.time()
        answer = remote.plan(request)
        cpu, t1 = time.process_time() - cpu0, time.time()
    assert answer.ok or answer.blocked, answer.reason
    # processor time, not wall time (the machine may be loaded): the worker spent it on the
    # planning; this process (the link thread, LCM, the pipe) far less
    assert remote.last_cpu_s > 0.05 and cpu < 0.5 * remote.last_cpu_s, (cpu, remote.last_cpu_s)
    during = [t.robot_state_t.decode(d).utime / 1e6 for _, d in states.on("ROBOT_STATE")]
    assert any(t0 < u < t1 for u in during), "no robot state published while planning"
