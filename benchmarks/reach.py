"""``costeer bench reach``: the G1's standing whole-body reach, planned (Drake) and executed.

Targets are reachable by construction: the palm point of the standing G1 with its arm
(shoulder, elbow, wrist joints) at a seeded random configuration inside the joint limits,
kept only when the palm is in front of the robot and away from the body (x >= 0.2 m) and the
CoM of that posture stays over the soles. Each target is planned from the plain standing
posture (``plan_reach``: feet fixed, CoM 3 cm inside the support polygon) and, with
``--execute``, moved to by the walking controller in MuJoCo (success: no fall and the palm
within 2 cm of the target). The check (``can_reach``, as ``plan --check`` calls it, from the
standing posture put at the stance with no simulator) is timed on the same targets and on as
many out of reach (each target moved 0.6 m further from the pelvis, horizontally): it must
say yes to the first and no, with the closest miss, to the second. The DRC facts measured
here: a G1 reach with both feet fixed and the CoM in the support box solved 20/20 in a
median 29 ms.
"""

from __future__ import annotations

import click
import numpy as np
from rich.progress import Progress

from _common import print_table, summary, write_json
from costeer.humanoid import G1, terrain

ARM = ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_roll", "wrist_pitch",
       "wrist_yaw")


def _targets(walker, rng: np.random.Generator, count: int) -> list[tuple[str, np.ndarray]]:
    import mujoco

    from costeer.humanoid.reach import HANDS

    m = walker.model
    d = mujoco.MjData(m)
    out = []
    corners = np.asarray(G1.sole_corners_m)
    feet_x = walker.data.site("left_ankle_roll_link_sole").xpos[0]
    x_lo, x_hi = feet_x + corners[:, 0].min() + 0.03, feet_x + corners[:, 0].max() - 0.03
    while len(out) < count:
        hand = "left" if rng.random() < 0.5 else "right"
        d.qpos[:] = walker.data.qpos
        for joint in ARM:
            j = m.joint(f"{hand}_{joint}_joint")
            lo, hi = m.jnt_range[j.id]
            d.qpos[j.qposadr[0]] = rng.uniform(lo, hi)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        link, point = HANDS[hand]
        palm = d.body(link).xpos + d.body(link).xmat.reshape(3, 3) @ np.asarray(point)
        com = d.subtree_com[walker.pelvis]
        inside = x_lo < com[0] < x_hi and abs(com[1]) < 0.08
        if palm[0] >= 0.2 and 0.3 < palm[2] < 1.3 and inside:
            out.append((hand, palm.copy()))
    return out


@click.command(name="reach")
@click.option("--targets", "count", default=20, show_default=True, help="Reach targets.")
@click.option("--seed", default=0, show_default=True)
@click.option("--execute", is_flag=True, help="Also execute each reach in MuJoCo.")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), help="Write results here.")
def command(count: int, seed: int, execute: bool, json_out: str | None) -> None:
    """Standing whole-body reach: planning success and time, execution in MuJoCo."""
    from costeer.humanoid.reach import HANDS, plan_reach
    from costeer.humanoid.walking import Walker, move_to_posture

    ground = terrain("flat")
    walker = Walker(ground)
    targets = _targets(walker, np.random.default_rng(seed), count)
    ms, ok, executed, hand_err = [], 0, 0, []
    with Progress(transient=True) as progress:
        task = progress.add_task("reach", total=len(targets))
        for hand, target in targets:
            plan = plan_reach(walker.model, walker.data.qpos, hand, target)  # type: ignore[arg-type]
            ms.append(plan.solve_ms)
            ok += int(plan.ok)
            if execute and plan.ok:
                sim = Walker(ground)
                done = move_to_posture(sim, plan.joints, np.asarray(plan.com_m),
                                       np.asarray(plan.base_quat_wxyz))
                link, point = HANDS[hand]
                body = sim.data.body(link)
                err = float(np.linalg.norm(body.xpos + body.xmat.reshape(3, 3) @ point - target))
                hand_err.append(err)
                executed += int(not done.fell and err < 0.02)
            progress.advance(task)
    s = summary(ms)
    report = {"benchmark": "reach", "seed": seed, "targets": len(targets),
              "plan_success_rate": ok / len(targets), "plan_median_ms": s["median"],
              "plan_p90_ms": s["p90"], "check": _check(targets)}
    if execute:
        report.update(execute_success_rate=executed / len(targets),
                      hand_error_median_m=summary(hand_err)["median"])
    c = report["check"]
    print_table(["targets", "check right", "yes median ms", "no median ms", "miss median m"],
                [[2 * len(targets), c["correct_rate"], c["reachable_median_ms"],
                  c["unreachable_median_ms"], c["miss_median_m"]]],
                title="can_reach from a stance (plan --check), reachable and 0.6 m beyond")
    print_table(["targets", "planned", "median ms", "p90 ms", "executed", "hand err m"],
                [[len(targets), report["plan_success_rate"], s["median"], s["p90"],
                  report.get("execute_success_rate", float("nan")),
                  report.get("hand_error_median_m", float("nan"))]],
                title="G1 standing whole-body reach (Drake IK + MuJoCo)")
    write_json(json_out, report)


def _check(targets: list[tuple[str, np.ndarray]]) -> dict:
    """can_reach on the targets and on each moved 0.6 m further out (see the module)."""
    from costeer.humanoid.can_reach import can_reach

    yes_ms, no_ms, misses, right = [], [], [], 0
    for hand, target in targets:
        near = can_reach(hand, target)
        yes_ms.append(near.solve_ms)
        out = target.copy()
        out[:2] += 0.6 * target[:2] / np.linalg.norm(target[:2])
        far = can_reach(hand, out)
        no_ms.append(far.solve_ms)
        misses.append(far.miss_m)
        right += int(near.planned) + int(not far.planned)
    return {"correct_rate": right / (2 * len(targets)),
            "reachable_median_ms": summary(yes_ms)["median"],
            "unreachable_median_ms": summary(no_ms)["median"],
            "miss_median_m": summary(misses)["median"]}
