"""``costeer bench robot_link``: the robot side's link thread while a motion is planned.

The robot side's process runs the simulation, the executor and a link thread
(:class:`costeer.remote.GuardedRobot`: the robot state at 20 Hz, the heartbeat judge, Stop).
A motion planned at a state's entry takes up to seconds; planned in that process it starved
the link thread. Here the same requests (demo 2's pre-grasp into the open microwave, with a
different seed each) are planned alternately by an in-process
:class:`~costeer.motion.online.OnlinePlanner` (the baseline: as the robot side did) and by
:class:`~costeer.remote.planner_process.PlannerProcess` (its worker process: as it does now),
with the guard running on its own LCM network, and a Stop pressed 0.2 s into each planning.
Reported per planner: the longest gap between two ``ROBOT_STATE`` messages during a planning
(the guard publishes every 50 ms), Stop from the press to the arm holding (the ack's time),
the planning's wall time, and the processor time the robot side's own process spent meanwhile.
"""

from __future__ import annotations

import itertools
import os
import threading
import time
from typing import Any

import click

from _common import print_table, summary, write_json


def _plan_once(planner: Any, request: Any, url: str, acks: dict[int, int],
               states: list[float]) -> dict[str, float]:
    from costeer.comms.lcmtypes import costeer_lcm as t
    from costeer.remote import Bus, now_us

    bus = Bus(url)
    stop = t.stop_t()
    stop.stop_id = now_us()

    def press() -> None:
        time.sleep(0.2)
        stop.utime, stop.reason = now_us(), "bench"
        bus.publish("STOP", stop)

    presser = threading.Thread(target=press)
    n0 = len(states)
    cpu0, t0 = time.process_time(), time.time()
    presser.start()
    answer = planner.plan(request)
    cpu, t1 = time.process_time() - cpu0, time.time()
    presser.join()
    deadline = time.monotonic() + 10.0
    while stop.stop_id not in acks and time.monotonic() < deadline:
        time.sleep(0.01)
    resume = t.operator_command_t()
    resume.utime, resume.kind = now_us(), "resume"
    bus.publish("OPERATOR_COMMAND", resume)
    during = [t0] + [s for s in states[n0:] if t0 <= s <= t1] + [t1]
    return {"plan_s": t1 - t0, "cpu_s": cpu, "ok": float(answer.ok),
            "max_gap_s": max(b - a for a, b in itertools.pairwise(during)),
            "stop_s": (acks[stop.stop_id] - stop.utime) / 1e6 if stop.stop_id in acks
            else float("nan")}


@click.command(name="robot_link")
@click.option("--repeats", type=int, default=5, show_default=True,
              help="Plannings per planner (alternating).")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), default=None,
              help="Write the results here.")
def command(repeats: int, json_out: str | None) -> int:
    """The robot state and Stop while a motion is planned: in-process vs worker process."""
    import lcm
    import mujoco

    from costeer.comms.lcmtypes import costeer_lcm as t
    from costeer.execution.active import anchor_frame
    from costeer.motion.online import MotionRequest, OnlinePlanner
    from costeer.pipeline import load_inputs, plan_task
    from costeer.remote import GuardedRobot
    from costeer.remote.planner_process import PlannerProcess
    from costeer.resources import default_cats, library_dir
    from costeer.sim import Simulation, build_scene

    world, library, _ = load_inputs(library_dir() / "kitchen" / "demo2.yaml", default_cats())
    sct = plan_task(world, library).sct
    sim = Simulation(build_scene(world))
    hinge = sim.model.joint("lab_microwave/door_hinge")

    def open_door() -> None:
        """Open and still (the door swings shut once the physics runs: a moving door sweeps
        its travel, and the pre-grasp inside the microwave is then blocked)."""
        sim.data.qpos[hinge.qposadr[0]] = 1.6
        sim.data.qvel[hinge.dofadr[0]] = 0.0
        mujoco.mj_forward(sim.model, sim.data)

    open_door()
    state = next(s for s in sct.states if s.operation == "reach_full_pose"
                 and "grasp" in s.grounded_action)
    robot = sim.robot()
    ref = state.target.frame
    goal = robot.frame_pose(anchor_frame(ref)) @ ref.offset @ state.motion_ref.offset.inverse()
    snap, info = robot.state(), robot.info

    def request(seed: int) -> MotionRequest:
        return MotionRequest(info.instance, state.motion_ref.link, info.joint_names, snap.q,
                             goal, position_tol_m=0.005, angle_tol_rad=0.02,
                             finger_names=info.finger_joints, fingers=snap.fingers, seed=seed)

    url = f"udpm://239.255.76.67:{26000 + os.getpid() % 500 * 2}?ttl=0&recv_buf_size=4194304"
    states: list[float] = []
    acks: dict[int, int] = {}
    lc = lcm.LCM(url)
    lc.subscribe("^ROBOT_STATE$", lambda _c, d: states.append(
        t.robot_state_t.decode(d).utime / 1e6))
    lc.subscribe("^STOP_ACK$", lambda _c, d: acks.setdefault(
        t.stop_ack_t.decode(d).stop_id, t.stop_ack_t.decode(d).utime_holding))
    done = threading.Event()

    def read() -> None:
        while not done.is_set():
            lc.handle_timeout(20)

    threading.Thread(target=read, daemon=True).start()
    planners: dict[str, Any] = {"in_process": OnlinePlanner.for_simulation(world, sim),
                                "worker_process": PlannerProcess(world, sim)}
    planners["worker_process"].wait_ready()
    rows: dict[str, list[dict[str, float]]] = {name: [] for name in planners}
    loads = [os.getloadavg()[0]]
    with GuardedRobot(sim.robot(), url) as guard:
        while not states:
            time.sleep(0.01)
        for i in range(repeats):
            for name, planner in planners.items():
                open_door()  # (the guard's thread reads only the arm meanwhile)
                rows[name].append(_plan_once(planner, request(i), url, acks, states))
                guard.idle(0.01)
        loads.append(os.getloadavg()[0])
    planners["worker_process"].close()
    done.set()
    results = {}
    for name, runs in rows.items():
        def stat(key: str, runs: list[dict[str, float]] = runs) -> dict[str, float]:
            return summary([r[key] for r in runs])
        results[name] = {"plannings": len(runs), "ok": sum(r["ok"] for r in runs),
                         "max_gap_s": stat("max_gap_s")["max"],
                         "max_gap_median_s": stat("max_gap_s")["median"],
                         "stop_p99_s": stat("stop_s")["p99"], "stop_max_s": stat("stop_s")["max"],
                         "plan_median_s": stat("plan_s")["median"],
                         "cpu_per_plan_s": stat("cpu_s")["median"], "runs": runs}
    base, new = results["in_process"], results["worker_process"]
    ratio = base["max_gap_s"] / new["max_gap_s"] if new["max_gap_s"] > 0 else float("inf")
    keys = ["plannings", "ok", "max_gap_median_s", "max_gap_s", "stop_p99_s", "stop_max_s",
            "plan_median_s", "cpu_per_plan_s"]
    print_table(["planner", *keys], [[n, *[r[k] for k in keys]] for n, r in results.items()],
                f"robot state and Stop while planning (load average {loads[0]:.1f}-"
                f"{loads[-1]:.1f}; longest gap in-process / worker: {ratio:.1f}x)")
    write_json(json_out, {"planners": results, "load_average": loads,
                          "gap_ratio_in_process_to_worker": ratio})
    return 0
