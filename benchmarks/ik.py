"""``costeer bench ik``: single-shot IK and 5-knot trajectories, against two baselines.

For the Panda and the Jaco (prepared wheelchair models), N seeded random *reachable* targets:
the hand pose at a uniformly sampled configuration within the joint limits. Every method
starts from the robot's nominal (home) posture, never from the answer, and must bring the
hand within 1 mm (per axis, target frame) and 0.01 rad of the target; success is checked by
forward kinematics with the same rule for all methods.

- ``ik``: costeer's single-shot IK: the first attempt starts from home or, when nearer the
  target, from the posture library's nearest configurations (a fixed seeded set of 4096,
  sampled independently of the targets, built at the first solve: ``library_build_s``),
  refined by a damped Newton pre-solve; then SNOPT; restarts on failure.
- ``trajectory5``: costeer's 5-knot trajectory from home to the target (includes its IK).
- ``baseline_drake_ik``: plain pydrake ``InverseKinematics`` with the same constraints and
  posture cost, default SNOPT settings, no restarts. ``solver_success_rate`` is what SNOPT
  reported; ``success_rate`` is the FK check.
- ``mink``: iterated mink differential IK (daqp) on the MuJoCo model of the same prepared
  description, up to 300 steps of 0.1 s.
The paper (DRC, section 4.1) reports about 10 ms for single-shot IK and 0.1-0.2 s for
five-knot trajectories.
"""

from __future__ import annotations

import time

import click
import numpy as np

from _common import print_table, summary, write_json
from costeer.motion import (
    KinematicModel,
    LinkFrame,
    PoseConstraint,
    TrajectoryOptions,
    solve_ik,
    solve_trajectory,
)

ROBOTS = {"panda": "panda_wheelchair", "jaco": "jaco_wheelchair"}
POSITION_TOL_M = 1e-3
ANGLE_TOL_RAD = 1e-2
MINK_STEPS = 300
MINK_DT_S = 0.1
TARGETS = {"ik": {"median_ms": 2.0, "success_rate": 0.995}, "trajectory5": {"median_ms": 10.0}}


class _Timer:
    """Wall-clock and CPU time of each timed block: on a shared machine the wall clock also
    counts the other jobs, the process CPU time much less."""

    def __init__(self) -> None:
        self.wall_s: list[float] = []
        self.cpu_s: list[float] = []
        self._t0 = (0.0, 0.0)

    def start(self) -> None:
        self._t0 = (time.perf_counter(), time.process_time())

    def stop(self) -> None:
        self.wall_s.append(time.perf_counter() - self._t0[0])
        self.cpu_s.append(time.process_time() - self._t0[1])


def _stats(timer: _Timer, ok: list[bool], **extra: float) -> dict[str, float]:
    s = summary([1e3 * t for t in timer.wall_s])
    cpu = summary([1e3 * t for t in timer.cpu_s])
    out = {"success_rate": float(np.mean(ok)), "median_ms": s["median"], "p90_ms": s["p90"],
           "mean_ms": s["mean"], "max_ms": s["max"], "cpu_median_ms": cpu["median"],
           "cpu_p90_ms": cpu["p90"]}
    out.update(extra)
    return out


def _targets(model: KinematicModel, hand: LinkFrame, count: int, seed: int) -> list:
    rng = np.random.default_rng(seed)
    return [model.fk(model.random_q(rng), hand) for _ in range(count)]


def run_costeer(model, hand, targets) -> tuple[dict, dict]:
    ik_t, tr_t = _Timer(), _Timer()
    ik_ok, tr_ok, attempts = [], [], []
    options = TrajectoryOptions(knots=5)
    for T in targets:
        c = PoseConstraint(hand, T, position_tol_m=POSITION_TOL_M, angle_tol_rad=ANGLE_TOL_RAD)
        ik_t.start()
        r = solve_ik(model, [c])
        ik_t.stop()
        ik_ok.append(r.ok and c.satisfied(model, r.q))
        attempts.append(r.attempts)
        cw = PoseConstraint(hand, T, position_tol_m=POSITION_TOL_M, angle_tol_rad=ANGLE_TOL_RAD,
                            window=(1.0, 1.0))
        tr_t.start()
        tr = solve_trajectory(model, [cw], model.nominal_q, options=options)
        tr_t.stop()
        tr_ok.append(tr.ok and c.satisfied(model, tr.q_final))
    first = float(np.mean([a == 1 for a in attempts]))
    return (_stats(ik_t, ik_ok, first_attempt_rate=first),
            _stats(tr_t, tr_ok))


def run_drake_baseline(model, hand, targets) -> dict:
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.inverse_kinematics import InverseKinematics
    from pydrake.solvers import Solve

    times, ok, solver_ok = _Timer(), [], []
    plant, frame = model.plant, model.frame(hand.link)
    tol = np.full(3, POSITION_TOL_M)
    for T in targets:
        X = RigidTransform(RotationMatrix(np.asarray(T.rotation)), np.asarray(T.translation_m))
        times.start()
        context = plant.CreateDefaultContext()
        ik = InverseKinematics(plant, context)
        ik.AddPositionConstraint(frame, np.zeros(3), plant.world_frame(), X, -tol, tol)
        ik.AddOrientationConstraint(frame, RotationMatrix(), plant.world_frame(), X.rotation(),
                                    ANGLE_TOL_RAD)
        prog = ik.get_mutable_prog()
        prog.AddQuadraticErrorCost(np.diag(model.active.astype(float)), model.nominal_q, ik.q())
        result = Solve(prog, model.nominal_q)
        times.stop()
        q = result.GetSolution(ik.q())
        c = PoseConstraint(hand, T, position_tol_m=POSITION_TOL_M, angle_tol_rad=ANGLE_TOL_RAD)
        solver_ok.append(result.is_success())
        ok.append(c.satisfied(model, q))
    return _stats(times, ok, solver_success_rate=float(np.mean(solver_ok)))


def run_mink(model, hand, targets) -> dict:
    import mink
    import mujoco

    mj = mujoco.MjModel.from_xml_path(str(model.description.mjcf_path))
    names = [mj.joint(i).name for i in range(mj.njnt)]
    address = [int(mj.jnt_qposadr[names.index(n)]) for n in model.position_names]
    q_home = np.zeros(mj.nq)
    q_home[address] = model.nominal_q
    configuration = mink.Configuration(mj)
    task = mink.FrameTask(hand.link, "body", position_cost=1.0, orientation_cost=1.0)
    limits = [mink.ConfigurationLimit(mj)]
    times, ok, steps = _Timer(), [], []
    for T in targets:
        target = mink.SE3.from_rotation_and_translation(
            mink.SO3.from_matrix(np.asarray(T.rotation)), np.asarray(T.translation_m))
        c = PoseConstraint(hand, T, position_tol_m=POSITION_TOL_M, angle_tol_rad=ANGLE_TOL_RAD)
        times.start()
        configuration.update(q_home)
        task.set_target(target)
        done, used = False, 0
        for _ in range(MINK_STEPS):
            used += 1
            v = mink.solve_ik(configuration, [task], MINK_DT_S, "daqp", damping=1e-3,
                              limits=limits)
            configuration.integrate_inplace(v, MINK_DT_S)
            X = configuration.get_transform_frame_to_world(hand.link, "body")
            err = (T.inverse().as_matrix() @ X.as_matrix())
            if (np.all(np.abs(err[:3, 3]) <= POSITION_TOL_M)
                    and np.arccos(np.clip((np.trace(err[:3, :3]) - 1) / 2, -1, 1))
                    <= ANGLE_TOL_RAD):
                done = True
                break
        times.stop()
        q = np.asarray(configuration.q)[address]
        ok.append(done and c.satisfied(model, model.clip(q)))
        steps.append(used)
    return _stats(times, ok, median_steps=float(np.median(steps)))


@click.command(name="ik")
@click.option("--targets", "count", default=200, show_default=True, help="Targets per robot.")
@click.option("--seed", default=0, show_default=True)
@click.option("--robot", "robots", multiple=True, type=click.Choice(sorted(ROBOTS)),
              help="Robots to run (default: all).")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write results here.")
def command(count: int, seed: int, robots: tuple[str, ...], json_out: str | None) -> None:
    """IK and 5-knot trajectory speed and success vs plain Drake IK and mink."""
    out: dict = {"robots": {}, "targets": count, "seed": seed,
                 "tolerance": {"position_m": POSITION_TOL_M, "angle_rad": ANGLE_TOL_RAD},
                 "goals": TARGETS, "paper": {"ik_ms": 10.0, "trajectory5_ms": [100.0, 200.0]}}
    rows = []
    for key in robots or tuple(ROBOTS):
        model = KinematicModel.for_robot(ROBOTS[key])
        hand = LinkFrame(model.description.hand_link)
        targets = _targets(model, hand, count, seed)
        t0 = time.perf_counter()
        solve_ik(model, [PoseConstraint(hand, targets[0])])  # warm up; builds the library
        build_s = time.perf_counter() - t0
        ik, trajectory = run_costeer(model, hand, targets)
        result = {"ik": ik, "trajectory5": trajectory,
                  "baseline_drake_ik": run_drake_baseline(model, hand, targets),
                  "mink": run_mink(model, hand, targets)}
        base = result["baseline_drake_ik"]["median_ms"]
        result["ik"]["speedup_vs_baseline"] = base / ik["median_ms"]
        result["ik"]["library_build_s"] = build_s
        out["robots"][key] = result
        for method, r in result.items():
            rows.append([key, method, r["success_rate"], r["median_ms"], r["p90_ms"],
                         r["cpu_median_ms"], base / r["median_ms"]])
    print_table(["robot", "method", "success", "median ms", "p90 ms", "cpu median ms",
                 "baseline/this"], rows,
                title=f"costeer bench ik: {count} reachable targets per robot (seed {seed})")
    write_json(json_out, out)
