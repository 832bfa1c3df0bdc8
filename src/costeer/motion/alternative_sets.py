"""Choose among a set's declared alternatives the one the arm reaches (a mug by its handle).

A mug turned with its handle towards the arm has no grasp across its body within reach: every
symmetric copy (:mod:`costeer.motion.symmetric_grasp`) that keeps the handle clear of the
fingers asks the hand to come from behind the mug. A person takes it by the handle. A world
file says so as data: the grasp set lists ``alternatives: [grasp_by_handle]``
(:mod:`costeer.sct.alternatives`). After the symmetric screen, :func:`choose_alternative_sets`
keeps each grounding's authored sets when the arm follows them clear of the scene (as
turned), and otherwise takes the first declared alternative it does, judged by the
symmetric screen's :class:`~costeer.motion.grasp_screen.GraspScreen` (reach, then collisions
in the check's scene along the set's states); failing that the first one it reaches; when
none is reached, the first variant that is not excluded stays, so the check names its
target. A variant in ``excluded`` (its motion failed in the check or in
execution) is skipped, so a replan tries the next variant before the planner gives up the
grounding. It runs inside :func:`costeer.pipeline.plan_task`: ``plan --check``, ``run``,
every replan and the benchmark choose alike.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import replace
from typing import Any

from costeer.cat.library import CatLibrary
from costeer.geometry import Pose
from costeer.motion.grasp_screen import GraspScreen, arm_model, judged_states, set_states
from costeer.motion.model import KinematicModel
from costeer.robot.models import any_robot_spec
from costeer.robot.spec import RobotSpec
from costeer.sct.alternatives import alternatives_of, set_uses, variants
from costeer.sct.generate import generate
from costeer.sct.model import SCT
from costeer.world.model import World
from costeer.world.state import WorldState

__all__ = ["choose_alternative_sets"]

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
                            excluded: Collection[str] = (),
                            q_start: Mapping[str, Mapping[str, float]] | None = None) -> SCT:
    """``sct`` with each grounding that has variants grounded as the first one, not in
    ``excluded`` (names as ``str(grounding)``), whose sets the arm follows clear of the scene;
    else the first it reaches; the first variant not excluded when none does. ``q_start``:
    where each robot starts, by instance and position name (default home)."""
    models: dict[str, KinematicModel | None] = {}
    chosen = sct
    for index, step in enumerate(sct.plan):
        options = variants(library, world, step)
        if len(options) == 1:
            continue
        left = [v for v in options if str(v) not in excluded] or options[-1:]
        reachable = None
        pick = None
        for variant in left:
            candidate = chosen if variant == step else _splice(chosen, index, variant,
                                                               library, world, state)
            verdict = _judge(candidate, index, variant, library, world, state, models,
                             q_start or {})
            if verdict == "clear":
                pick = candidate
                break
            if verdict == "reachable" and reachable is None:
                reachable = candidate
        pick = pick or reachable
        if pick is None and left[0] != step:
            pick = _splice(chosen, index, left[0], library, world, state)
        chosen = pick or chosen
    return chosen


def _judge(sct: SCT, index: int, variant: Any, library: CatLibrary, world: World,
           state: WorldState, models: dict[str, KinematicModel | None],
           q_start: Mapping[str, Mapping[str, float]]) -> str:
    """``clear``, ``reachable`` or ``out of reach``: the variant's sets judged as the
    symmetric screen judges a copy (:class:`costeer.motion.grasp_screen.GraspScreen`: reach,
    then collisions in the check's own scene along the set's states), so planning picks the
    variant the check will accept."""
    verdict = "clear"
    for prefix in _prefixes(library, world, variant):
        states = set_states(sct, index, prefix)
        if not states:
            continue
        robot = states[0].robot
        if robot not in models:
            r = world.instance(robot)
            arm = r.robot is not None and isinstance(any_robot_spec(r.robot), RobotSpec)
            models[robot] = arm_model(r.robot, r.pose or Pose.identity()) if arm else None
        model = models[robot]
        if model is None:
            continue  # a humanoid's reach is judged by its own standing check
        first = min(s.index for s in states)
        with GraspScreen(model, world, sct, first, state.facts, robot=robot,
                         q_start=q_start.get(robot)) as screen:
            found = screen.judge(judged_states(sct, index, first))
        if not found.reachable:
            return "out of reach"
        if not found.clear:
            verdict = "reachable"
    return verdict
