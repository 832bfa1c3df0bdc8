"""Choose among a set's declared alternatives the one the arm reaches (a mug by its handle).

A mug turned with its handle towards the arm has no grasp across its body within reach: every
symmetric copy (:mod:`costeer.motion.symmetric_grasp`) that keeps the handle clear of the
fingers asks the hand to come from behind the mug. A person takes it by the handle. A world
file says so as data: the grasp set lists ``alternatives: [grasp_by_handle]``
(:mod:`costeer.sct.alternatives`). After the symmetric screen, :func:`choose_alternative_sets`
keeps each grounding's authored sets when the arm reaches their targets (as turned), and
otherwise takes the first declared alternative it reaches (the same IK screen as the
symmetric one); when none is reached, the first variant that is not excluded stays, so the
check names its target. A variant in ``excluded`` (its motion failed in the check or in
execution) is skipped, so a replan tries the next variant before the planner gives up the
grounding. It runs inside :func:`costeer.pipeline.plan_task`: ``plan --check``, ``run``,
every replan and the benchmark choose alike.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import replace
from typing import Any

import numpy as np

from costeer.cat.library import CatLibrary
from costeer.geometry import Pose
from costeer.motion.constraints import PoseConstraint
from costeer.motion.ik import solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.program import SolverOptions
from costeer.motion.symmetric_grasp import _arm, _group
from costeer.motion.targets import actuated_frame
from costeer.robot.models import any_robot_spec
from costeer.robot.spec import RobotSpec
from costeer.sct.alternatives import alternatives_of, set_uses, variants
from costeer.sct.generate import generate
from costeer.sct.model import SCT, SCTState
from costeer.world.model import World
from costeer.world.state import WorldState

__all__ = ["choose_alternative_sets"]

_SCREEN = SolverOptions(restarts=3)
"""IK for the screen, as the symmetric screen's: a few restarts (the check judges the
chosen variant with its own IK)."""


def _prefixes(library: CatLibrary, world: World, step: Any) -> list[str]:
    """The frame prefixes (``instance/set/robot/``) of the sets the variant uses that have
    alternatives, or are one."""
    used = {(i, s): alt for i, s, alt in getattr(step, "sets", ())}
    out = []
    for instance, set_name, robot in set_uses(library, world, step):
        if (instance, set_name) in used:
            out.append(f"{instance}/{used[(instance, set_name)]}/{robot}/")
        elif alternatives_of(world, instance, set_name, robot):
            out.append(f"{instance}/{set_name}/{robot}/")
    return out


def _splice(sct: SCT, index: int, variant: Any, library: CatLibrary, world: World,
            state: WorldState) -> SCT:
    """``sct`` with the states of grounded CAT ``index`` grounded as ``variant``."""
    plan = tuple(variant if i == index else s for i, s in enumerate(sct.plan))
    other = generate(plan, library, world, state, goal=sct.goal)
    assert len(other.states) == len(sct.states)  # one CAT, one state per operation
    states = tuple(b if b.action_index == index else a
                   for a, b in zip(sct.states, other.states, strict=True))
    return replace(sct, states=states, plan=plan)


def choose_alternative_sets(sct: SCT, library: CatLibrary, world: World, state: WorldState,
                            excluded: Collection[str] = ()) -> SCT:
    """``sct`` with each grounding that has variants grounded as the first one, not in
    ``excluded`` (names as ``str(grounding)``), whose set targets the arm reaches; the first
    variant not excluded when none does."""
    models: dict[str, KinematicModel | None] = {}
    chosen = sct
    for index, step in enumerate(sct.plan):
        options = variants(library, world, step)
        if len(options) == 1:
            continue
        left = [v for v in options if str(v) not in excluded] or options[-1:]
        pick = None
        for variant in left:
            candidate = chosen if variant == step else _splice(chosen, index, variant,
                                                               library, world, state)
            if _reaches(candidate, index, variant, library, world, models):
                pick = candidate
                break
        if pick is None and left[0] != step:
            pick = _splice(chosen, index, left[0], library, world, state)
        chosen = pick or chosen
    return chosen


def _reaches(sct: SCT, index: int, variant: Any, library: CatLibrary, world: World,
             models: dict[str, KinematicModel | None]) -> bool:
    for prefix in _prefixes(library, world, variant):
        states = _group(sct, index, prefix)
        if not states:
            continue
        robot = states[0].robot
        if robot not in models:
            r = world.instance(robot)
            arm = r.robot is not None and isinstance(any_robot_spec(r.robot), RobotSpec)
            models[robot] = _arm(r.robot, r.pose or Pose.identity()) if arm else None
        model = models[robot]
        if model is not None and not _reachable(model, states):
            return False
    return True


def _reachable(model: KinematicModel, states: list[SCTState]) -> bool:
    """IK from the arm's nominal posture at each pose target of the set (a ``reach_position``
    target with the rotation the hand brings from the set's previous pose target), within
    the state's tolerances; no collisions (the check judges the motions themselves)."""
    rotation = None
    for s in states:
        frame = actuated_frame(s)
        ref = s.target.frame
        if frame is None or ref is None or ref.pose_world is None:
            continue
        if s.operation == "reach_full_pose":
            goal = ref.pose_world
        elif s.operation == "reach_position" and rotation is not None:
            goal = Pose(rotation, ref.pose_world.translation_m)
        else:
            continue
        rotation = goal.rotation
        c = PoseConstraint(frame, goal, position_tol_m=s.transition.tolerance_m / np.sqrt(3.0),
                           angle_tol_rad=s.transition.angle_tolerance_rad, name="target")
        if not solve_ik(model, [c], nominal_q=model.nominal_q, options=_SCREEN).ok:
            return False
    return True
