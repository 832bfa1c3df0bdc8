"""The approved plan as the station sends it on ``PLAN``: the SCT the operator reviewed."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.bus import now_us

__all__ = ["approved_plan"]


def approved_plan(task: Any, level: str, motions: Sequence[t.motion_path_t] = (),
                  local_replan: bool = False) -> t.plan_t:
    """A ``plan_t`` of a planned task (its goal, grounded CATs and SCT), approved, at
    ``level`` (``supervised`` or ``shared``), with a fresh plan id; with the planned
    ``motions`` the operator reviewed (:func:`costeer.remote.motion_msg.reviewed_motions`)
    and whether the robot side may replan a motion without asking
    (:mod:`costeer.remote.approval`)."""
    from costeer.sct.export import to_json

    plan = t.plan_t()
    plan.plan_id = f"plan-{now_us()}"
    plan.goal = str(task.result.goal)
    plan.steps = [str(s) for s in task.sct.plan]
    plan.num_steps = len(plan.steps)
    plan.sct_json = to_json(task.sct, indent=None)
    plan.approved = True
    plan.level = level
    plan.num_motions, plan.motions = len(motions), list(motions)
    plan.local_replan = bool(local_replan)
    return plan
