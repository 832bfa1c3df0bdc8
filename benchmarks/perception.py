"""Perception: the DRC's Table I views (bytes, codec times) and affordance fitting.

Views are made on demo 1 from the simulated sensors with their stated noise (head depth
camera: sd 1 mm + 2.5 mm/m^2 z^2; LIDAR: sd 10 mm, 1081 rays at 40 Hz, the scan plane turning
a half turn in 8 s, accumulated for 8 s). Each 8-bit map is compressed with every codec and
the smallest is reported (all are in ``codecs[]``). Fitting: the mug and the microwave from a
seeded simulated click (truth's projection + 10-20 px) on the points of a 224 x 224 window
(about 50k points), against a baseline in the same run: the same fit with plain RANSAC (one
hypothesis scored at a time, uniform sampling: the structure of pyransac3d).
"""

from __future__ import annotations

import dataclasses
import os
import time
from pathlib import Path

# One BLAS thread, set before numpy loads: the fits are timed in CPU time (the machine is
# shared), and idle BLAS worker threads spinning would count in it.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import click
import numpy as np

from _common import print_table, summary, write_json

ROOT = Path(__file__).resolve().parents[1]
DEMO1 = ROOT / "library" / "kitchen" / "demo1.yaml"
TABLE1 = {"head_256x136_q50": 4900, "head_512x272_q50": 16200, "chest_256x320_q50": 7600,
          "chip_200x200_q70": 4700, "range_map_200x200": 8300, "height_map_200x133": 8600}


def _views(sim, seed: int) -> tuple[list[dict], list[dict]]:
    from costeer.perception import codecs
    from costeer.perception.mounts import DEFAULT_SENSORS, SensorSet, look_at
    from costeer.perception.server import PerceptionServer
    from costeer.perception.views import (
        CloudRequest,
        HeightMapRequest,
        ImageRequest,
        RangeMapRequest,
    )

    lidar = dataclasses.replace(DEFAULT_SENSORS.lidars[0], spin_rate_rad_s=np.pi / 8)
    server = PerceptionServer(sim, sensors=SensorSet(DEFAULT_SENSORS.cameras, (lidar,)),
                              seed=seed)
    server.sweep(8.0)
    mug = sim.scene.world.instance("red_mug").pose.translation_m
    u, v = server.frame("head").project(np.array([mug + np.array([0, 0, 0.05])]))[0]
    chip = (int(u) - 100, int(v) - 100, 200, 200)
    images = {"head_256x136_q50": ImageRequest("head", 256, 136, 50),
              "head_512x272_q50": ImageRequest("head", 512, 272, 50),
              "chest_256x320_q50": ImageRequest("chest", 256, 320, 50),
              "chip_200x200_q70": ImageRequest("head", quality=70, chip=chip)}
    maps = {"range_map_200x200": RangeMapRequest(look_at((0.0, 0.0, 1.4), (0.8, -0.1, 0.75))),
            "height_map_200x133": HeightMapRequest((0.3, 1.3), (-0.7, 0.7))}
    rows, codec_rows = [], []
    for name, req in images.items():
        view = server.request(req)
        t0 = time.perf_counter()
        codecs.decode_jpeg(view.payload)
        rows.append(_row(name, view.shape, view.codec, view.bytes, view.encode_ms,
                         (time.perf_counter() - t0) * 1e3))
    for name, req in maps.items():
        view = server.request(req)
        image = codecs.decompress(view.payload, view.codec, view.shape)
        best = None
        for codec in (*codecs.BYTE_CODECS, *(f"delta+{c}" for c in codecs.BYTE_CODECS)):
            enc_ms, payload = _timed(lambda c=codec, im=image: codecs.compress(im, c))
            dec_ms, _ = _timed(lambda c=codec, p=payload, sh=image.shape:
                               codecs.decompress(p, c, sh))
            entry = {"view": name, "codec": codec, "bytes": len(payload),
                     "encode_ms": enc_ms, "decode_ms": dec_ms}
            codec_rows.append(entry)
            if best is None or len(payload) < best["bytes"]:
                best = entry
        assert best is not None
        row = _row(name, view.shape, best["codec"], best["bytes"], best["encode_ms"],
                   best["decode_ms"])
        row["valid_fraction"] = float((image > 0).mean())
        rows.append(row)
    cloud = server.request(CloudRequest((0.3, -0.8, 0.6), (1.3, 0.8, 1.3)))
    rows.append({**_row("cloud_1cm_11bit", (1, cloud.shape[0]), cloud.codec, cloud.bytes,
                        cloud.encode_ms, float("nan")), "points": cloud.shape[0]})
    server.close()
    return rows, codec_rows


def _row(name, shape, codec, nbytes, enc_ms, dec_ms) -> dict:
    return {"name": name, "width": int(shape[1]) if len(shape) > 1 else None,
            "height": int(shape[0]), "codec": codec, "bytes": int(nbytes),
            "table1_bytes": TABLE1.get(name), "encode_ms": enc_ms, "decode_ms": dec_ms}


def _timed(fn, repeat: int = 3):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, (time.perf_counter() - t0) * 1e3)
    return best, out


# -- the baseline fitter: plain RANSAC ---------------------------------------------------
_MAX_TILT_RAD = np.radians(8.0)


def _loop_plane(points, rng, hypotheses=192, tol=0.006, max_tilt=_MAX_TILT_RAD):
    best, best_n = None, -1
    for _ in range(hypotheses):
        a, b, c = points[rng.integers(0, len(points), 3)]
        n = np.cross(b - a, c - a)
        if np.linalg.norm(n) < 1e-9:
            continue
        n = n / np.linalg.norm(n)
        if abs(n[2]) < np.cos(max_tilt):
            continue
        count = int((np.abs((points - a) @ n) < tol).sum())
        if count > best_n:
            best, best_n = (n, a), count
    return best


def _loop_mug(points, hint, rng):
    from costeer.geometry import Pose
    from costeer.perception.fitting.fit import select_near_ray

    region = select_near_ray(points, hint, 0.15)
    n, a = _loop_plane(region, rng)
    z0 = float(a @ n / n[2]) if n is not None else float(np.median(region[:, 2]))
    above = region[(region[:, 2] > z0 + 0.006) & (region[:, 2] < z0 + 0.17)][:, :2]
    best, best_n = None, -1
    for _ in range(256):
        p1, p2, p3 = above[rng.integers(0, len(above), 3)]
        A = np.array([[p2[0] - p1[0], p2[1] - p1[1]], [p3[0] - p1[0], p3[1] - p1[1]]]) * 2
        rhs = np.array([p2 @ p2 - p1 @ p1, p3 @ p3 - p1 @ p1])
        if abs(np.linalg.det(A)) < 1e-12:
            continue
        c = np.linalg.solve(A, rhs)
        r = np.linalg.norm(p1 - c)
        if not 0.0175 <= r <= 0.0525:
            continue
        count = int((np.abs(np.linalg.norm(above - c, axis=1) - r) < 0.004).sum())
        if count > best_n:
            best, best_n = (c, r), count
    c, r = best
    inl = above[np.abs(np.linalg.norm(above - c, axis=1) - r) < 0.004]
    M = np.column_stack([inl, np.ones(len(inl))])  # algebraic (Kasa) refit
    sol = np.linalg.lstsq(M, (inl**2).sum(axis=1), rcond=None)[0]
    return Pose.from_xyz_rpy([sol[0] / 2, sol[1] / 2, z0], [0, 0, 0])


def _fitting(sim, runs: int) -> list[dict]:
    from costeer.geometry import angle_between_rotations
    from costeer.perception.fitting.affordance import fit_instance, fitter_for
    from costeer.perception.fitting.fit import FitError, Hint
    from costeer.perception.mounts import DEFAULT_SENSORS
    from costeer.perception.sensors import DepthCamera

    world = sim.scene.world
    out = []
    for name, lift in (("red_mug", 0.05), ("lab_microwave", 0.15)):
        truth = world.instance(name).pose
        errs, rots, times, npts, base_errs, base_times = [], [], [], [], [], []
        failures: list[str] = []
        cpus: list[float] = []
        base_cpus: list[float] = []
        for seed in range(runs):
            rng = np.random.default_rng(seed)
            cam = DepthCamera(DEFAULT_SENSORS.camera("head"), seed=seed)
            frame = cam.read(sim)
            cam.close()
            uv = frame.project(np.array([truth.translation_m + np.array([0, 0, lift])]))[0]
            angle = rng.uniform(0, 2 * np.pi)
            uv = uv + rng.uniform(10, 20) * np.array([np.cos(angle), np.sin(angle)])
            c0 = time.process_time()
            try:
                fit = fit_instance(world, name, frame, tuple(uv), seed=seed)
                cpus.append((time.process_time() - c0) * 1e3)
            except FitError as exc:
                failures.append(f"seed {seed}: {exc}")
                continue
            errs.append(float(np.linalg.norm(fit.T_world_object.translation_m
                                             - truth.translation_m)))
            rots.append(angle_between_rotations(fit.T_world_object.rotation, truth.rotation))
            times.append(fit.time_ms)
            npts.append(fit.points)
            if name == "red_mug":
                h = fitter_for(world, name).window_px // 2
                pts = frame.points_world_m(window=(uv[0] - h, uv[1] - h, uv[0] + h, uv[1] + h))
                origin, direction = frame.ray(*uv)
                t0, c0 = time.perf_counter(), time.process_time()
                pose = _loop_mug(pts, Hint(origin, direction), np.random.default_rng(seed))
                base_times.append((time.perf_counter() - t0) * 1e3)
                base_cpus.append((time.process_time() - c0) * 1e3)
                base_errs.append(float(np.linalg.norm(pose.translation_m[:2]
                                                      - truth.translation_m[:2])))
        row = {"template": world.instance(name).class_name, "instance": name, "runs": runs,
               "failures": failures,
               "points_median": summary(npts)["median"],
               "pos_err_m_median": summary(errs)["median"],
               "pos_err_m_max": summary(errs)["max"],
               "rot_err_rad_median": summary(rots)["median"],
               "rot_err_rad_max": summary(rots)["max"],
               "time_ms_median": summary(times)["median"],
               "cpu_ms_median": summary(cpus)["median"]}
        if base_times:
            row["baseline"] = {"method": "plain RANSAC (one hypothesis at a time)",
                               "pos_err_m_median": summary(base_errs)["median"],
                               "time_ms_median": summary(base_times)["median"],
                               "cpu_ms_median": summary(base_cpus)["median"]}
            row["speedup"] = row["baseline"]["cpu_ms_median"] / row["cpu_ms_median"]
        out.append(row)
    return out


def _perceive(runs: int, progress, task) -> list[dict]:
    from costeer.pipeline import load_inputs
    from costeer.resources import default_cats
    from costeer.run import RunSetup, run_task

    out = []
    for demo in (1, 2, 3):
        world, library, _ = load_inputs(ROOT / "library" / "kitchen" / f"demo{demo}.yaml",
                                        default_cats())
        per_seed = []
        for seed in range(runs):
            try:
                report = run_task(RunSetup(autonomy="auto", seed=seed, perceive=True),
                                  world, library)
                r = report.result
                per_seed.append({"seed": seed, "success": bool(r.success),
                                 "fault": str(r.fault) if r.fault else None,
                                 "perception": report.perception})
            except Exception as exc:  # a run that cannot start counts as a failure
                per_seed.append({"seed": seed, "success": False, "fault": repr(exc)})
            progress.update(task, advance=1)
        out.append({"demo": demo, "runs": runs, "source": "auto",
                    "success_rate": sum(p["success"] for p in per_seed) / runs,
                    "per_seed": per_seed})
    return out


@click.command(name="perception")
@click.option("--runs", type=click.IntRange(1, 1000), default=20, show_default=True,
              help="Fits per object.")
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--perceive-runs", type=click.IntRange(0, 1000), default=3, show_default=True,
              help="Runs of `costeer run --perceive` (Automaton) per demo; 0 skips them.")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), default=None,
              help="Write the results as JSON here.")
def command(runs: int, seed: int, perceive_runs: int, json_out: str | None) -> None:
    """Table I view sizes and codec times; affordance fitting error and time vs plain RANSAC."""
    from rich.progress import Progress

    from costeer.sim import open_world

    with Progress(transient=True) as progress:
        task = progress.add_task("sensing demo 1 ...", total=2 + 3 * perceive_runs)
        sim = open_world(DEMO1)
        views, codec_rows = _views(sim, seed)
        progress.update(task, advance=1, description=f"fitting ({runs} runs per object) ...")
        fitting = _fitting(sim, runs)
        progress.update(task, advance=1, description="run --perceive ...")
        perceive = _perceive(perceive_runs, progress, task) if perceive_runs else []
    print_table(["view", "w", "h", "codec", "bytes", "Table I", "enc ms", "dec ms"],
                [[r["name"], r["width"], r["height"], r["codec"], r["bytes"],
                  r["table1_bytes"] or "-", r["encode_ms"], r["decode_ms"]] for r in views],
                title="Views (demo 1, sensor noise as stated in benchmarks/perception.py)")
    print()
    print_table(["template", "runs", "points", "pos err mm", "rot err deg", "wall ms", "CPU ms",
                 "baseline CPU ms", "speed-up"],
                [[f["template"], f["runs"], f["points_median"], 1e3 * f["pos_err_m_median"],
                  np.degrees(f["rot_err_rad_median"]), f["time_ms_median"], f["cpu_ms_median"],
                  f.get("baseline", {}).get("cpu_ms_median", "-"), f.get("speedup", "-")]
                 for f in fitting],
                title="Affordance fitting from a click (medians; CPU time: the machine is shared)")
    if perceive:
        print()
        print_table(["demo", "runs", "success"],
                    [[p["demo"], p["runs"], f"{100 * p['success_rate']:.0f}%"] for p in perceive],
                    title="costeer run --perceive (Automaton; priors +-10 cm / 30 deg)")
    print(f"\nload average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    write_json(json_out, {"views": views, "codecs": codec_rows, "fitting": fitting,
                          "perceive": perceive, "load_average": os.getloadavg()[0]})
