"""``costeer bench sim``: real-time factor of the kitchen simulation with the arm moving.

Three measurements on the same scene, in the same run, so they compare on this machine at
this moment (other load included):

- ``raw_physics``: MuJoCo stepping alone (``mj_step`` with ``nstep``), the ceiling;
- ``holding``: the full simulation loop (latches, sensors, controller ticks) with the arm
  holding still;
- ``arm_moving``: the same with the hand tracking a moving Cartesian target through the
  mink differential-IK controller at its control rate -- the headline ``real_time_factor``.

Each is the median of ``--repeats`` runs of ``--seconds`` simulated seconds. Target: 20x.
"""

from __future__ import annotations

import os
import statistics
import time
from pathlib import Path

import click
import numpy as np

from _common import print_table, write_json

TARGET_RTF = 20.0
LIBRARY = Path(__file__).resolve().parents[1] / "library" / "kitchen"


def _moving(sim, seconds: float) -> float:
    from costeer.geometry import Pose

    robot = sim.robot()
    frame = robot.info.hand_frame
    T0 = robot.frame_pose(frame)
    tick = 1.0 / robot.info.control_rate_hz
    start = time.perf_counter()
    t = 0.0
    while t < seconds:  # a 12 cm circle at 0.5 Hz in the hand's Y-Z plane, commanded per tick
        phase = 2 * np.pi * 0.5 * t
        offset = 0.06 * np.array([0.0, np.cos(phase) - 1.0, np.sin(phase)])
        robot.command_pose(frame, Pose(T0.rotation, T0.translation_m + offset))
        robot.step(tick)
        t += tick
    return seconds / (time.perf_counter() - start)


def _holding(sim, seconds: float) -> float:
    sim.robot().hold()
    start = time.perf_counter()
    sim.step(seconds)
    return seconds / (time.perf_counter() - start)


def _raw(sim, seconds: float) -> float:
    import mujoco

    n = int(seconds / sim.model.opt.timestep)
    start = time.perf_counter()
    mujoco.mj_step(sim.model, sim.data, nstep=n)
    return seconds / (time.perf_counter() - start)


@click.command(name="sim")
@click.option("--json", "json_out", type=click.Path(path_type=Path), default=None,
              help="Write the results as JSON here.")
@click.option("--world", "world_path", type=click.Path(path_type=Path),
              default=LIBRARY / "demo1.yaml", show_default=True)
@click.option("--seconds", default=5.0, show_default=True, type=click.FloatRange(0.1, 600))
@click.option("--repeats", default=3, show_default=True, type=click.IntRange(1, 50))
@click.option("--control-rate", "rate_hz", default=100.0, show_default=True,
              type=click.FloatRange(10, 500), help="Cartesian controller rate [Hz].")
def command(json_out: Path | None, world_path: Path, seconds: float, repeats: int,
            rate_hz: float) -> None:
    """Real-time factor of the kitchen scene with the arm moving (target >= 20x)."""
    from costeer.sim import open_world

    results: dict[str, list[float]] = {"raw_physics": [], "holding": [], "arm_moving": []}
    failed = 0
    for _ in range(repeats):
        for name, run in (("raw_physics", _raw), ("holding", _holding),
                          ("arm_moving", _moving)):
            sim = open_world(world_path, control_rate_hz=rate_hz)
            sim.step(0.2)
            results[name].append(run(sim, seconds))
            failed += sim.robot().controller.failed_ticks
    medians = {k: statistics.median(v) for k, v in results.items()}
    rtf = medians["arm_moving"]
    rows = [(k, f"{medians[k]:.1f}x", f"{min(v):.1f}x", f"{max(v):.1f}x")
            for k, v in results.items()]
    print_table(["phase", "median RTF", "min", "max"], rows,
                title=f"costeer bench sim: {world_path.name}, {seconds:g} s x {repeats}, "
                      f"control {rate_hz:g} Hz, {os.cpu_count()} CPUs, "
                      f"load {os.getloadavg()[0]:.1f}")
    verdict = "meets" if rtf >= TARGET_RTF else "MISSES"
    print(f"real_time_factor {rtf:.1f}x {verdict} the {TARGET_RTF:g}x target "
          f"({rtf / medians['raw_physics']:.0%} of raw MuJoCo); IK failures: {failed}")
    write_json(json_out, {
        "real_time_factor": rtf,
        "target": TARGET_RTF,
        "meets_target": rtf >= TARGET_RTF,
        "raw_physics_rtf": medians["raw_physics"],
        "holding_rtf": medians["holding"],
        "samples": results,
        "seconds": seconds,
        "repeats": repeats,
        "control_rate_hz": rate_hz,
        "world": world_path.name,
        "ik_failed_ticks": failed,
        "load_average": os.getloadavg()[0],
    })
