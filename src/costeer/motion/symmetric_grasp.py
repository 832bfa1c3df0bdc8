"""Choose the symmetric copy of a grasp the arm can reach without touching the scene.

An object-robot set is authored in its object's frame, so it turns with the object: a mug
turned half round asks the hand to come from behind it, out of reach. When the object's
template declares a symmetry (:mod:`costeer.objects.symmetry`), every turn of the set about
the axis that keeps the excepted shapes (the handle) behind the body grasps the same body.
:func:`choose_symmetric_grasps` judges the copies, nearest the authored one first, in the
check's scene (:class:`~costeer.motion.grasp_screen.GraspScreen`: the pre-grasp, the straight
grasp line and the lift). It keeps the authored set when it is free of collisions, else takes
the first turned copy that keeps :data:`~costeer.motion.grasp_screen.PREFERRED_CLEARANCE_M`
from the scene; else the clearest copy free of collisions; else the first acceptable one
(its lines graze the scene within the check's allowance,
:attr:`~costeer.motion.grasp_screen.CopyVerdict.acceptable`); else the first reachable one
(or the authored one), so that the check names what is in the way (or what is out of reach).
When no copy is clear or acceptable, the copies half-way between (every 5 degrees) are
judged the same way, and the first of them that is clear or acceptable is taken (Panda demo
2, wide seed 22: turned 10 degrees the lift out of the cavity is out of reach, 20 degrees
puts link 5 into the microwave's divider, 15 degrees passes).
It runs inside :func:`costeer.pipeline.plan_task`, so ``plan --check``, execution and every
replan read the same, turned frames (one rule, one place).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.grasp_screen import (
    PREFERRED_CLEARANCE_M,
    CopyVerdict,
    GraspScreen,
    arm_model,
    judged_states,
    set_states,
)
from costeer.motion.model import KinematicModel
from costeer.objects.symmetry import TURN_STEP_RAD, Symmetry, clear_turns, symmetry_of
from costeer.robot.models import any_robot_spec
from costeer.robot.spec import RobotSpec
from costeer.sct.model import SCT, SCTState
from costeer.sct.turn import set_frame_prefix, turn_set_frames
from costeer.world import Atom

__all__ = ["choose_symmetric_grasps", "symmetric_sets"]

_THOROUGH = 1
"""How many touching copies get the thorough judgement when no copy is clear (the least
colliding: each costs ~1 s, and the check searches a clear goal again)."""
_MIN_RADIUS_M = 1e-3
"""A target closer than this to the axis says nothing about the hand's side."""


def symmetric_sets(sct: SCT, world: Any) -> list[tuple[int, str, Symmetry]]:
    """(grounded CAT index, set prefix, symmetry) of each set a state targets whose object's
    template declares a symmetry."""
    found: dict[tuple[int, str], Symmetry] = {}
    cache: dict[str, Symmetry | None] = {}
    for s in sct.states:
        ref = s.target.frame if s.target.kind == "frame" else None
        prefix = set_frame_prefix(ref)
        if ref is None or prefix is None or (s.action_index, prefix) in found:
            continue
        if ref.anchor not in cache:
            cache[ref.anchor] = symmetry_of(world, ref.anchor)
        sym = cache[ref.anchor]
        if sym is not None:
            found[(s.action_index, prefix)] = sym
    return [(i, p, sym) for (i, p), sym in found.items()]


def _hand_side(states: list[SCTState], sym: Symmetry) -> np.ndarray | None:
    """The set's target nearest the axis, off it (the grasp: where the hand meets the body)."""
    best = None
    for s in states:
        assert s.target.frame is not None
        p = np.asarray(s.target.frame.offset.translation_m, dtype=float)
        axis = np.zeros(3)
        axis["xyz".index(sym.axis)] = 1.0
        radial = float(np.linalg.norm(p - (p @ axis) * axis))
        if radial > _MIN_RADIUS_M and (best is None or radial < best[0]):
            best = (radial, p)
    return None if best is None else best[1]


def choose_symmetric_grasps(sct: SCT, world: Any,
                            models: Mapping[str, KinematicModel] | None = None,
                            facts: Iterable[Atom] | None = None,
                            q_start: Mapping[str, Mapping[str, float]] | None = None) -> SCT:
    """``sct`` with each symmetric object's set turned to the copy the arm reaches clear of
    the scene (see the module's docstring for the order of preference). ``facts``: what the
    SCT starts from when not the world's initial facts (a replan: the doors as they are);
    ``q_start``: where each robot starts, by instance and position name (a replan: as
    measured; default home)."""
    chosen = sct
    built: dict[str, KinematicModel] = dict(models or {})
    for index, prefix, sym in symmetric_sets(sct, world):
        states = set_states(sct, index, prefix)
        side = _hand_side(states, sym)
        robot = states[0].robot
        if side is None:
            continue
        if robot not in built:
            r = world.instance(robot)
            if r.robot is None or not isinstance(any_robot_spec(r.robot), RobotSpec):
                continue  # a humanoid's reach is judged by its own standing check
            built[robot] = arm_model(r.robot, r.pose or Pose.identity())
        first = min(s.index for s in states)
        with GraspScreen(built[robot], world, chosen, first, facts, robot=robot,
                         q_start=(q_start or {}).get(robot)) as screen:
            turns = clear_turns(sym, side)
            pick, good = _choose(screen, chosen, index, prefix, sym, turns, first)
            if not good:  # none clear or accepted: the copies half-way between too
                finer = tuple(t for t in clear_turns(sym, side, step_rad=TURN_STEP_RAD / 2)
                              if all(abs(t - u) > 1e-9 for u in turns))
                between, good = _choose(screen, chosen, index, prefix, sym, finer, first)
                pick = between if good else pick
            chosen = pick
    return chosen


def _choose(screen: GraspScreen, sct: SCT, index: int, prefix: str, sym: Symmetry,
            turns: tuple[float, ...], first: int) -> tuple[SCT, bool]:
    """The copy of the set to use among ``turns``, by the order of preference of the
    module's docstring, and whether it is clear or acceptable: the quick judgement of every
    copy first; the thorough one (a clear goal searched with restarts) only when no copy is
    clear, on the :data:`_THOROUGH` least colliding ones whose goal was taken."""
    clearest: tuple[CopyVerdict, SCT] | None = None
    touching: list[tuple[float, int, SCT, bool, bool]] = []
    for k, turn in enumerate(turns):
        candidate = turn_set_frames(sct, index, prefix, sym.turn(turn)) if turn else sct
        verdict = screen.judge(judged_states(candidate, index, first))
        if not verdict.reachable:
            continue
        if verdict.clear and (turn == 0.0 or verdict.clearance_m >= PREFERRED_CLEARANCE_M):
            return candidate, True  # the author's word stands while it is clear
        if verdict.clear and (clearest is None
                              or verdict.clearance_m > clearest[0].clearance_m):
            clearest = (verdict, candidate)
        if not verdict.clear:
            touching.append((-verdict.clearance_m, k, candidate, verdict.goal_taken,
                             verdict.acceptable))
    if clearest is not None:
        return clearest[1], True
    best = min(touching, key=lambda t: (not t[4], t[1])) if touching else None
    reachable = sct if best is None else best[2]
    taken = sorted((t for t in touching if t[3]), key=lambda t: t[:2])
    for _depth, _k, candidate, _taken, _ok in taken[:_THOROUGH]:
        verdict = screen.judge(judged_states(candidate, index, first), thorough=True)
        if verdict.clear:
            return candidate, True
    return reachable, best is not None and best[4]
