"""One walking job: plan footsteps to a goal on a named terrain, walk them in MuJoCo.

The composition behind ``costeer walk`` (and any UI that wants the same): a fresh simulation
of the G1 standing at the origin, the DRC-style footstep search, the walking controller.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from costeer.humanoid.footsteps import FootstepPlan, FootstepPlanner, FootstepProblem, Stance
from costeer.humanoid.g1 import G1
from costeer.humanoid.terrain import terrain as named_terrain

__all__ = ["WalkJob", "plan_and_walk"]


@dataclass(frozen=True)
class WalkJob:
    """A planned (and maybe walked) goal."""

    terrain: str
    plan: FootstepPlan
    plan_ms: float
    result: Any | None
    """The :class:`~costeer.humanoid.walking.WalkResult`, or None when not walked."""
    walker: Any | None = None
    """The simulation after the walk (for pictures), or None."""
    reach: Any | None = None
    """The :class:`~costeer.humanoid.reach.ReachPlan` after the walk, if one was asked."""
    reach_result: Any | None = None
    """The :class:`~costeer.humanoid.walking.walker.PostureResult` of executing it."""
    hand_error_m: float | None = None
    """Distance of the palm point from the reach target in the simulation at the end [m]."""
    chunks: tuple = ()
    """With replanning, each (plan, walk result) walked, in order."""

    def to_dict(self) -> dict:
        steps = [{"foot": s.foot, "x_m": s.x_m, "y_m": s.y_m, "z_m": s.z_m,
                  "yaw_rad": s.yaw_rad, "patch": s.patch} for s in self.plan.steps]
        out: dict = {"terrain": self.terrain, "reached": self.plan.reached,
                     "n_steps": self.plan.n_steps, "plan_ms": self.plan_ms,
                     "plan_error_m": self.plan.position_error_m, "steps": steps}
        if self.result is not None:
            r = self.result
            out["walk"] = {"fell": r.fell, "reason": r.reason, "duration_s": r.duration_s,
                           "final_error_m": r.final_error_m,
                           "drift_m_per_step": r.drift_m_per_step,
                           "landing_errors_m": list(r.landing_errors_m),
                           "qp_failures": r.qp_failures}
        if self.chunks:
            out["plans"] = [{"n_steps": p.n_steps, "fell": r.fell,
                             "final_error_m": r.final_error_m} for p, r in self.chunks]
        if self.reach is not None:
            out["reach"] = {"planned": self.reach.ok, "status": self.reach.status,
                            "solve_ms": self.reach.solve_ms, "com_m": list(self.reach.com_m)}
            if self.reach_result is not None:
                out["reach"].update(fell=self.reach_result.fell,
                                    reason=self.reach_result.reason,
                                    hand_error_m=self.hand_error_m)
        return out


def plan_and_walk(terrain_name: str, x_m: float, y_m: float, yaw_rad: float,
                  max_steps: int = 10, walk: bool = True, picture: Path | None = None,
                  picture_at_s: float | None = None,
                  reach: tuple[str, float, float, float] | None = None,
                  steps_per_plan: int | None = None) -> WalkJob:
    """Plan footsteps from the standing G1 to the feet centred on (x, y) facing ``yaw_rad``;
    walk them when the plan reaches the goal and ``walk`` is set; then, with ``reach`` =
    (hand, x, y, z), plan a standing whole-body reach and execute it. With ``picture``, draw
    the robot and the footsteps into that PNG at ``picture_at_s`` (default: the end). With
    ``steps_per_plan``, walk in plans that short, replanning from the measured feet."""
    import time

    from costeer.humanoid.render import render_walk
    from costeer.humanoid.walking import Walker

    ground = named_terrain(terrain_name)
    walker = Walker(ground)
    goal = Stance.at(x_m, y_m, yaw_rad, G1.stance_width_m,
                     z_m=ground.height_at(np.array([x_m, y_m])))
    t0 = time.perf_counter()
    plan = FootstepPlanner().plan(FootstepProblem(ground, walker.stance(), goal),
                                  n_max=max_steps)
    plan_ms = (time.perf_counter() - t0) * 1e3
    if not (plan.reached and walk):
        if picture is not None:
            render_walk(walker.model, walker.data, picture, plan)
        return WalkJob(terrain_name, plan, plan_ms, None, walker)
    taken: list[Path] = []

    def snap(t: float) -> None:
        if picture is not None and picture_at_s is not None and not taken \
                and t >= picture_at_s:
            taken.append(render_walk(walker.model, walker.data, picture, plan))

    if steps_per_plan is not None:
        from costeer.humanoid.walking import walk_replanning

        done = walk_replanning(walker, goal, steps_per_plan=steps_per_plan, max_steps=max_steps)
        result = done.chunks[-1][1] if done.chunks else walker.walk(plan)
        job = WalkJob(terrain_name, plan, plan_ms, result, walker, chunks=done.chunks)
    else:
        result = walker.walk(plan, on_tick=snap)
        job = WalkJob(terrain_name, plan, plan_ms, result, walker)
    if reach is not None and not result.fell:
        job = _reach(job, reach)
    if picture is not None and not taken:
        render_walk(walker.model, walker.data, picture, plan)
    return job


def _reach(job: WalkJob, reach: tuple[str, float, float, float]) -> WalkJob:
    from dataclasses import replace

    from costeer.humanoid.reach import HANDS, plan_reach
    from costeer.humanoid.walking.walker import move_to_posture

    walker = job.walker
    assert walker is not None
    hand, target = reach[0], np.asarray(reach[1:], dtype=float)
    if hand not in HANDS:
        from costeer.errors import InputError, format_choices

        raise InputError(f"unknown hand {hand!r}; {format_choices(hand, HANDS, 'hands')}")
    planned = plan_reach(walker.model, walker.data.qpos, hand, target)  # type: ignore[arg-type]
    if not planned.ok:
        return replace(job, reach=planned)
    done = move_to_posture(walker, planned.joints, np.asarray(planned.com_m),
                           np.asarray(planned.base_quat_wxyz))
    link, point = HANDS[hand]
    body = walker.data.body(link)
    palm = body.xpos + body.xmat.reshape(3, 3) @ np.asarray(point)
    return replace(job, reach=planned, reach_result=done,
                   hand_error_m=float(np.linalg.norm(palm - target)))
