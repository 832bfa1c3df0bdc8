"""Do ``plan --check`` and execution agree? Issue 10's table of scenes, rerun.

Run as a script (it is not collected by pytest: it starts real runs, a minute or more per
scene)::

    python tests/check_sweep.py [--only NAME ...] [--autonomy auto,shared,mixed] [--json OUT]

Each scene is a copy of a shipped world with an object moved or turned, written to a
temporary folder (the files in ``library/`` are never changed). For each it runs
``costeer plan --check --json`` and ``costeer run --autonomy A --seed 0 --json`` for each
autonomy level asked (default ``auto``; ``--shared`` is ``auto,shared``) as separate
processes and prints one row:
scene | check | run | agree. The check agrees with a run when it accepts a plan the run
completes, or rejects one the run cannot complete; a run that fails where the check
accepted is a disagreement, with the run's fault as its first clue.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[1]
KITCHEN = ROOT / "library" / "kitchen"


@dataclass(frozen=True)
class Scene:
    name: str
    base: str
    """A world file under library/kitchen."""
    edit: Callable[[dict[str, Any]], None] = lambda w: None
    goal: str | None = None
    arm: Callable[[Path, str], Path] | None = None
    """Writes the base world for another arm into a folder (the UR5), instead of ``base``."""


def _move(instance: str, dx: float = 0.0, dy: float = 0.0, dyaw_rad: float = 0.0,
          at: tuple[float, float] | None = None) -> Callable[[dict[str, Any]], None]:
    def edit(world: dict[str, Any]) -> None:
        pose = world["instances"][instance]["pose"]
        xyz, rpy = list(pose["xyz"]), list(pose.get("rpy", [0, 0, 0]))
        if at is not None:
            xyz[0], xyz[1] = at
        xyz[0] += dx
        xyz[1] += dy
        rpy[2] = float(rpy[2]) + dyaw_rad
        pose["xyz"], pose["rpy"] = [round(float(v), 5) for v in xyz], rpy
    return edit


def _both(*edits: Callable[[dict[str, Any]], None]) -> Callable[[dict[str, Any]], None]:
    def edit(world: dict[str, Any]) -> None:
        for e in edits:
            e(world)
    return edit


def _swap_mugs(world: dict[str, Any]) -> None:
    """demo 2's mug in the microwave and a second mug on the table: the goal swaps them."""
    inst = world["instances"]
    blue = json.loads(json.dumps(inst["red_mug"]))
    blue["pose"]["xyz"] = [0.66, -0.30, 0.72]
    inst["blue_mug"] = blue
    world["init"].append("(on blue_mug lab_table)")


def _ur5(folder: Path, base: str) -> Path:
    """``base`` (a Panda demo world) on the UR5 of ``tests/sim/third_arm.py``, in ``folder``."""
    sys.path.insert(0, str(ROOT / "tests" / "sim"))
    from third_arm import write_ur5

    return write_ur5(folder)[base.removesuffix(".yaml")]


def _jaco(world: dict[str, Any]) -> None:
    world["instances"]["edan_arm"]["robot"] = "jaco_wheelchair"


SCENES = [
    Scene("demo1", "demo1.yaml"),
    Scene("mw (0.76, 0.01) -0.15 rad, mug (0.67, -0.40)", "demo1.yaml",
          _both(_move("lab_microwave", at=(0.76, 0.01), dyaw_rad=-0.15),
                _move("red_mug", at=(0.67, -0.40)))),
    Scene("mw (0.738, 0.033) yaw 3.3716 (the finger at home in the shut door)", "demo1.yaml",
          _move("lab_microwave", at=(0.738, 0.033), dyaw_rad=0.23)),
    Scene("mw (0.85, 0.01) +0.15 rad, mug (0.72, -0.45)", "demo1.yaml",
          _both(_move("lab_microwave", at=(0.85, 0.01), dyaw_rad=0.15),
                _move("red_mug", at=(0.72, -0.45)))),
    Scene("mw (0.85, 0.09) +0.15 rad, mug (0.72, -0.35)", "demo1.yaml",
          _both(_move("lab_microwave", at=(0.85, 0.09), dyaw_rad=0.15),
                _move("red_mug", at=(0.72, -0.35)))),
    Scene("mw +20 deg", "demo1.yaml", _move("lab_microwave", dyaw_rad=math.radians(20))),
    Scene("mw +20 deg, mug (0.72, -0.30)", "demo1.yaml",
          _both(_move("lab_microwave", dyaw_rad=math.radians(20)),
                _move("red_mug", at=(0.72, -0.30)))),
    Scene("mw -20 deg", "demo1.yaml", _move("lab_microwave", dyaw_rad=math.radians(-20))),
    Scene("mw +10 deg", "demo1.yaml", _move("lab_microwave", dyaw_rad=math.radians(10))),
    Scene("jaco demo1 (library/kitchen/jaco)", "jaco/demo1.yaml"),
    Scene("jaco demo2", "jaco/demo2.yaml"),
    Scene("demo1 with robot: jaco_wheelchair (Panda frames)", "demo1.yaml", _jaco),
    Scene("pour (shipped)", "pour.yaml"),
    Scene("two mugs swapped (demo2 + blue mug)", "demo2.yaml", _swap_mugs,
          goal="(and (on red_mug lab_table) (on blue_mug lab_microwave))"),
    Scene("cupboard (+3 cm, -3 cm, +0.05 rad)", "cupboard.yaml",
          _move("cupboard", 0.03, -0.03, 0.05)),
    Scene("cupboard (0, +5 cm, +0.10 rad)", "cupboard.yaml", _move("cupboard", 0.0, 0.05, 0.10)),
    Scene("cupboard (-3 cm, +3 cm, -0.05 rad)", "cupboard.yaml",
          _move("cupboard", -0.03, 0.03, -0.05)),
    Scene("drawer (+3 cm, -3 cm, +0.05 rad)", "drawer.yaml",
          _move("drawers", 0.03, -0.03, 0.05)),
    Scene("drawer (-3 cm, +3 cm, -0.05 rad)", "drawer.yaml",
          _move("drawers", -0.03, 0.03, -0.05)),
    Scene("ur5 demo1 (tests/sim/third_arm.py)", "demo1.yaml", arm=_ur5),
]


def _costeer(*args: str, timeout_s: float = 900.0) -> tuple[int, dict[str, Any], float]:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MUJOCO_GL": "egl"}
    t0 = time.perf_counter()
    try:
        p = subprocess.run([sys.executable, "-m", "costeer", *args, "--json"], env=env,
                           capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return -1, {"reason": f"no answer within {timeout_s:g} s"}, time.perf_counter() - t0
    line = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else "{}"
    try:
        out = json.loads(line)
    except json.JSONDecodeError:
        out = {"reason": (p.stderr.strip().splitlines() or ["?"])[-1]}
    return p.returncode, out, time.perf_counter() - t0


def _check_text(code: int, out: dict[str, Any]) -> tuple[bool, str]:
    if code == 0:
        last = out["check"]["attempts"][-1]["check"]
        relaxed = [f"{s['index']}: {s['relaxed']}" for s in last["states"] if s["relaxed"]]
        note = f" (relaxed {'; '.join(relaxed)})" if relaxed else ""
        n = len(out["check"]["attempts"])
        return True, f"feasible{note}" + (f" after {n} attempts" if n > 1 else "")
    if "check" in out:
        return False, f"exit {code}: {out['check']['attempts'][0]['reason']}"
    return False, f"exit {code}: {out.get('reason') or out}"


def _run_text(code: int, out: dict[str, Any]) -> tuple[bool, str]:
    if code == 0 and out.get("success"):
        rec = out.get("recoveries", 0)
        return True, "success" + (f" after {rec} recoveries" if rec else "")
    fault = out.get("fault") or {}
    failures = out.get("failures") or []
    first = failures[0] if failures else fault
    kind = first.get("kind", "?") if isinstance(first, dict) else str(first)
    state = first.get("state", "?") if isinstance(first, dict) else "?"
    detail = first.get("message", "") if isinstance(first, dict) else ""
    where = f" in state {state}" if state is not None else ""
    return False, f"exit {code}: {kind}{where}: {detail}"[:300] or str(out)[:300]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="*", help="substrings of scene names to run")
    ap.add_argument("--shared", action="store_true", help="also run shared control, seed 0")
    ap.add_argument("--autonomy", default="", help="comma-separated levels to run "
                    "(auto, shared, mixed; default auto, or auto,shared with --shared)")
    ap.add_argument("--json", type=Path, help="write the rows as JSON here")
    args = ap.parse_args()
    levels = tuple(args.autonomy.split(",")) if args.autonomy else (
        ("auto", "shared") if args.shared else ("auto",))
    scenes = [s for s in SCENES if not args.only or any(o in s.name for o in args.only)]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, scene in enumerate(scenes):
            folder = Path(tmp) / f"scene{k}"
            folder.mkdir()
            base = scene.arm(folder, scene.base) if scene.arm else KITCHEN / scene.base
            world = yaml.safe_load(base.read_text())
            scene.edit(world)
            path = folder / "world.yaml"
            path.write_text(yaml.safe_dump(world, sort_keys=False))
            extra = ["--goal", scene.goal] if scene.goal else []
            cats = ["--cats", str(KITCHEN / "cats")]
            c_code, c_out, c_s = _costeer("plan", "--world", str(path), *cats, *extra,
                                          "--check")
            ok, check = _check_text(c_code, c_out)
            row = {"scene": scene.name, "check_ok": ok, "check": check, "check_s": c_s}
            for autonomy in levels:
                r_code, r_out, r_s = _costeer("run", "--world", str(path), *cats, *extra,
                                              "--autonomy", autonomy, "--seed", "0")
                r_ok, run = _run_text(r_code, r_out)
                row[autonomy] = run
                row[f"{autonomy}_ok"] = r_ok
                row[f"{autonomy}_s"] = r_s
            row["agree"] = all(row[f"{a}_ok"] == ok for a in levels)
            rows.append(row)
            runs = " | ".join(row[a] for a in levels)
            print(f"| {scene.name} | {check} | {runs} | {'yes' if row['agree'] else '**no**'} |",
                  flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
