"""Judge one copy of an object-robot set as the check will move it: reach and collisions.

:mod:`costeer.motion.symmetric_grasp` chooses among the turned copies of a grasp set; a copy
within reach can still put the wrist into the microwave at its pre-grasp, or a fingertip
onto the microwave's panel on the straight line to the grasp, where another turn is free.
:class:`GraspScreen` judges a copy's states (pre-grasp, the straight grasp line, the lift:
every state of the set's grounded CAT from its first target on) in the scene the check uses
for them, cheaply, without planning the motions between:

- the scene is the check's (:func:`costeer.motion.feasibility.check_sct`): the world's
  static shapes from the templates, the doors and buttons where the block effects before
  the set leave them (:class:`~costeer.motion.parts.MovingParts`), the loose objects at
  rest, the one the set grasps attached to the hand from its grasp on
  (:class:`~costeer.motion.attached.LooseObjects`); all of it is registered in the
  (obstacle-free, cached) arm model for the judgement and removed afterwards;
- the arm starts where the check has it at the set's first state: the end of the check's
  own walk (:func:`~costeer.motion.feasibility.check_sct`, with the workspace box execution
  keeps) over the states before it, from the SCT's start (home, or a replan's measured
  configuration): an IK answer and a straight line depend on the posture they start from,
  and the check and execution start from that one, not from home;
- a planned state's goal: IK within the state's own tolerances (as far as the check may
  relax) from the configuration the previous state ends in (first seeded there, as the
  check's IK is); when that answer touches the scene, IK with a minimum distance near it,
  as the check looks for a clear goal. The path into it is the check's to plan (it can go
  round);
- a Cartesian state: the check's own :func:`~costeer.motion.cartesian.check_cartesian` from
  that goal, with the same allowed contacts (the target's object, the support a grasped
  object is lifted off).

The verdict says whether the copy is reachable, whether it is clear (no collision anywhere
in the judged states), and its clearance: the smallest distance of the arm to the scene at
its planned goals (the pre-grasp, where the turn decides where the wrist and elbow go). The
straight lines are judged by collision alone: at the grasp the hand is as close to the
table under the mug for every turn (link 7 of the Panda 6 mm above it), which says nothing
about which turn to take. A copy that is not clear is still *acceptable* when its lines
pass the check's own rule (an arm link grazing the scene by at most the check's allowance,
nothing out of reach, no jump): where no copy is clear, the choice takes the first
acceptable one before one whose line the check would reject (Panda demo 2, wide seeds 15
and 22: the authored grasp line into the cavity is out of reach mid-line, the copy turned
10 degrees grazes the microwave's floor by 3 mm with link 5 and is followed).
"""

from __future__ import annotations

import threading
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np

from costeer.geometry import Pose
from costeer.motion.attached import LooseObjects, allow_support_contact, detach, rest
from costeer.motion.cartesian import CONTACT_ALLOWANCE_M, check_cartesian, waypoints
from costeer.motion.constraints import MinimumDistanceConstraint, PoseConstraint
from costeer.motion.ik import solve_ik
from costeer.motion.model import KinematicModel
from costeer.motion.online import CLEARANCES_M, LIMIT_MARGIN_RAD, limit_margin
from costeer.motion.parts import MovingParts
from costeer.motion.program import SolverOptions
from costeer.motion.scene import scene_shapes
from costeer.motion.targets import (
    is_planned,
    may_touch,
    planning_tolerances,
    state_target,
    target_frame_pose,
)
from costeer.sct.turn import set_frame_prefix
from costeer.world import Atom, Literal

if TYPE_CHECKING:
    from costeer.sct.model import SCT, SCTState

__all__ = ["PREFERRED_CLEARANCE_M", "CopyVerdict", "GraspScreen", "arm_model", "judged_states",
           "set_states"]

PREFERRED_CLEARANCE_M = CLEARANCES_M[1]
"""A turned copy whose planned goals keep this far from the scene is taken at once (a
clearance a planned motion can still keep; the Panda's pre-grasp of the shipped demo has
link 7 6 mm above the table); closer ones only when no copy does."""
_FROM_PREVIOUS = SolverOptions(restarts=0)
"""IK for reach, first: one attempt seeded at the previous state's end (the check's first)."""
_REACH = SolverOptions(restarts=3)
"""IK for reach: a few restarts (a copy it misses is judged by the check's own IK when no
copy passes; each failed solve with the default 10 restarts took ~2 s)."""
_NUDGE = SolverOptions(restarts=0)
"""The quick judgement's IK for a clear goal: one attempt from the first answer."""
_CLEAR = SolverOptions(restarts=3, local_restarts=3, local_spread_rad=0.3)
"""The thorough judgement's: restarts near the first answer (the check's ``_clear_goal``
tries 12); each attempt with the minimum distance takes ~0.2 s."""
_GOAL_MARGIN_M = 0.005
"""Above the clearance asked of a clear goal, as the check asks it."""
_NEAR_M = 0.05
"""Distances beyond this are not measured (a copy this clear is clear)."""
_GRASPED = "grasped"
_STARTS: dict[tuple[Any, ...], tuple[Any, np.ndarray]] = {}
"""The check's configuration at a set's first state, by what it depends on (the arm model,
the world, the facts, the start and the states before): the screens of one plan (the
symmetric copies', then each alternative set's) share one walk of the check (1-15 s)."""
_STARTS_KEPT = 8


@dataclass(frozen=True)
class CopyVerdict:
    """What :meth:`GraspScreen.judge` found for one copy of a set."""

    reachable: bool
    """Every planned target of the copy is within reach (collisions aside)."""
    clear: bool
    """Reachable, and no judged configuration touches the scene."""
    clearance_m: float
    """The smallest distance of a robot part to the scene at the planned goals, or the
    penetration that failed a line (at most 5 cm; negative: in collision) [m]."""
    reason: str
    """``ok`` or the first problem found (for logs and tests)."""
    goal_taken: bool = False
    """A planned goal touches the scene wherever the IK looked (a search with more
    restarts may still find a clear one; a line that collides it would not change)."""
    acceptable: bool = False
    """Not clear, but every judged state passes the check's own rule from the screen's
    configurations: its lines graze the scene with the arm's links by at most the check's
    allowance (:data:`~costeer.motion.cartesian.CONTACT_ALLOWANCE_M`), none is out of reach
    or jumps, no planned goal touches the scene."""


_SCREENS = threading.RLock()
"""Held while a :class:`GraspScreen` has its scene registered in a model: the models of
:func:`arm_model` are shared by every thread of a process (a planner thread still screening
when the next plan starts registered the same geometry names twice in Drake)."""


@lru_cache(maxsize=8)
def arm_model(robot: str, T_world_robot: Pose) -> KinematicModel:
    """The arm's kinematics without obstacles (``robot``: its spec's name or file), kept per
    process: a model builds its IK seed library once, and every plan (each replan too) asks
    again. A :class:`GraspScreen` registers its scene in it and removes it afterwards."""
    return KinematicModel.for_robot(robot, T_world_robot=T_world_robot, obstacles=[])


def set_states(sct: SCT, index: int, prefix: str) -> list[SCTState]:
    """The states of grounded CAT ``index`` whose target is a frame of the object-robot set
    ``prefix`` (``instance/set/robot/``, :func:`~costeer.sct.turn.set_frame_prefix`)."""
    return [s for s in sct.states if s.action_index == index and s.target.kind == "frame"
            and set_frame_prefix(s.target.frame) == prefix]


def judged_states(sct: SCT, index: int, first: int) -> list[SCTState]:
    """The states :meth:`GraspScreen.judge` judges a set on: its grounded CAT's from the
    set's first target (state ``first``) on (the pre-grasp, the grasp line, the closing
    fingers, the lift)."""
    return [s for s in sct.states if s.action_index == index and s.index >= first]


class GraspScreen:
    """The scene of one SCT's set for one arm, and the judgement of a copy's states in it.

    Use as a context manager: the scene is registered in ``model`` on entry and removed on
    exit, so a cached model comes back as it was. ``robot``: the instance whose arm
    ``model`` is (default: the one of ``first_state``); ``q_start``: where the SCT starts,
    by position name (a replan's measured arm joints and fingers; the others and the
    default: home, as the check's).
    """

    def __init__(self, model: KinematicModel, world: Any, sct: SCT, first_state: int,
                 facts: Iterable[Atom] | None = None, *, robot: str | None = None,
                 q_start: Mapping[str, float] | None = None):
        self.model = model
        self.world = world
        self.sct = sct
        self.first_state = first_state
        facts = frozenset(facts) if facts is not None else None
        self.facts = None if facts == frozenset(world.init) else facts
        """The facts the SCT starts from (a replan's), when not the world's initial ones."""
        self.robot = robot if robot is not None else sct.states[first_state].robot
        self.q_start = np.array(model.nominal_q, dtype=float)
        for name, value in (q_start or {}).items():
            if name in model.position_names:
                self.q_start[model.index(name)] = value
        self.start_q: np.ndarray | None = None
        """The arm's configuration at ``first_state``: where the check's walk over the states
        before it ends (set on entry)."""
        static, self.free = scene_shapes(world)
        self._static = static
        self._registered: list[Any] = []
        arm = [n for n, a in zip(model.position_names, model.active, strict=True) if a]
        self._margin = limit_margin(model, arm, LIMIT_MARGIN_RAD)

    def __enter__(self) -> GraspScreen:
        _SCREENS.acquire()  # the cached arm model holds one screen's scene at a time
        parts = MovingParts(self.world)
        if self.facts is not None:  # a replan starts where the task is now (a door open)
            init = frozenset(self.world.init)
            parts.apply([*(Literal(a) for a in self.facts - init),
                         *(Literal(a, False) for a in init - self.facts)])
        for s in self.sct.states[:self.first_state]:  # where the plan leaves doors, buttons
            parts.apply(s.block_effect)
        self._registered = [rest(self.model, "scene", self._static)]
        try:
            self.start_q = self._check_start()
            self._registered += [rest(self.model, inst, shapes)
                                 for inst, shapes in parts.shapes().items()]
        except BaseException:
            self.__exit__()
            raise
        return self

    def _check_start(self) -> np.ndarray:
        """Where the check leaves the arm at ``first_state``: its walk over the states before
        it (the check's own :func:`~costeer.motion.feasibility.check_sct`, with the static
        scene registered, the workspace box execution keeps), from :attr:`q_start`; where
        that walk stops at a failure, the last configuration it reached (the check names
        that failure itself)."""
        from costeer.motion.feasibility import check_sct

        before = self.sct.states[:self.first_state]
        q = self.model.clip(self.q_start)
        if not any(s.robot == self.robot and s.target.kind == "frame" for s in before):
            return q
        key = (id(self.model), id(self.world), self.robot, self.facts, q.tobytes(),
               tuple(repr(s) for s in before))
        cached = _STARTS.get(key)
        if cached is not None and cached[0] is self.world:
            return cached[1].copy()
        world = self.world if self.facts is None else replace(self.world, init=self.facts)
        report = check_sct(replace(self.sct, states=before), world,
                           models={self.robot: self.model}, q_start={self.robot: q},
                           shapes=self.free, workspace=_workspace(world, self.robot))
        for check in report.states:
            if check.robot == self.robot and check.q is not None:
                q = np.array(check.q)
        while len(_STARTS) >= _STARTS_KEPT:
            del _STARTS[next(iter(_STARTS))]
        _STARTS[key] = (self.world, q)
        return q.copy()

    def __exit__(self, *exc: object) -> None:
        try:
            for a in self._registered:
                detach(self.model, a)
            self._registered = []
        finally:
            _SCREENS.release()

    def judge(self, states: Sequence[SCTState], thorough: bool = False) -> CopyVerdict:
        """Judge ``states`` (one copy: the set's CAT from its first target on), in order.

        A planned goal that touches the scene gets one IK with a minimum distance near it;
        ``thorough``: a search with restarts, as the check's (for when no copy passed the
        quick judgement)."""
        loose = LooseObjects(self.model, self.free)
        try:
            return self._walk(states, loose, _CLEAR if thorough else _NUDGE)
        finally:
            loose.clear()

    def _walk(self, states: Sequence[SCTState], loose: LooseObjects,
              search: SolverOptions) -> CopyVerdict:
        model = self.model
        q = np.array(model.nominal_q if self.start_q is None else self.start_q)
        link = ""
        clearance = _NEAR_M
        graze = ""
        for s in states:
            target = state_target(s, model, q)
            if target is not None:
                frame, goal = target
                link = frame.link
                tol = planning_tolerances(s.transition)
                c = PoseConstraint(frame, goal,
                                   position_tol_m=tol.position_tol_m + tol.relax_position_m,
                                   angle_tol_rad=tol.angle_tol_rad + tol.relax_angle_rad,
                                   name="target")
                if is_planned(s):  # from the previous end first, as the check's IK
                    ik = solve_ik(model, [c], nominal_q=q, seed_q=q, options=_FROM_PREVIOUS)
                    if not ik.ok:
                        ik = solve_ik(model, [c], nominal_q=q, options=_REACH)
                    if not ik.ok:
                        return CopyVerdict(False, False, clearance,
                                           f"state {s.index} out of reach")
                    q, (d_all, d_scene) = self._clear_goal(c, np.array(ik.q), search)
                    clearance = min(clearance, d_scene)
                    if d_all < 0.0:
                        return CopyVerdict(True, False, clearance,
                                           f"state {s.index}: every goal found touches the "
                                           f"scene ({d_all * 100:.1f} cm)", goal_taken=True)
                else:
                    T_target = target_frame_pose(s, model, q) or goal
                    path = waypoints(s, model.fk(q, frame), goal, T_target)
                    with model.allow_contact(may_touch(s)), \
                            allow_support_contact(model, loose.fresh):
                        v = check_cartesian(model, q, c, path, collisions=True,
                                            min_distance_m=-CONTACT_ALLOWANCE_M)
                    loose.fresh = []
                    if v.min_distance_m is not None and v.min_distance_m < 0.0:
                        clearance = min(clearance, v.min_distance_m)
                        graze = graze or f"state {s.index}: the arm's links graze the " \
                            f"scene on the straight path ({v.min_distance_m * 100:.1f} cm)"
                    if not v.ok or v.q is None:
                        return CopyVerdict(True, False, clearance, f"state {s.index}: {v.reason}")
                    q = np.array(v.q)
            for lit in s.block_effect:  # the grasped object rides on the hand from here
                atom = lit.atom
                if (atom.predicate == _GRASPED and len(atom.args) == 2 and lit.positive
                        and atom.args[1] == s.robot and link):
                    loose.grasp(atom.args[0], link, q)
        if graze:  # what the check accepts, not clear: taken when no copy is clear
            return CopyVerdict(True, False, clearance, graze, acceptable=True)
        return CopyVerdict(True, True, clearance, "ok")

    def _clear_goal(self, c: PoseConstraint, q: np.ndarray, search: SolverOptions
                    ) -> tuple[np.ndarray, tuple[float, float]]:
        """``q`` when it is clear of the scene, else a clear goal for ``c`` near it if one is
        found (the clearest found otherwise): (configuration, its (any pair, scene)
        distances)."""
        model = self.model
        best = (q, _clearance(model, q))
        if min(best[1]) >= 0.0:
            return best
        avoid = MinimumDistanceConstraint(min_m=_GOAL_MARGIN_M)
        ik = solve_ik(model, [c, avoid, *self._margin], nominal_q=q, seed_q=q, options=search)
        if ik.ok:
            found = np.array(ik.q)
            d = _clearance(model, found)
            if min(d) > min(best[1]):
                best = (found, d)
        return best


def _workspace(world: Any, robot: str) -> Any:
    """The box execution keeps the robot's commanded link in (its spec's, placed with the
    robot), or None for a robot without an arm's spec."""
    from costeer.robot.models import any_robot_spec
    from costeer.robot.spec import RobotSpec

    inst = world.instance(robot)
    spec = any_robot_spec(inst.robot) if inst.robot is not None else None
    if not isinstance(spec, RobotSpec):
        return None
    return spec.workspace_in_world(inst.pose or Pose.identity())


def _clearance(model: KinematicModel, q: np.ndarray) -> tuple[float, float]:
    """(smallest distance of any unfiltered pair, of a robot part to the scene) at ``q`` [m],
    at most :data:`_NEAR_M`. Self-distances count as collisions, not as clearance (a wrist
    2 cm from the elbow is how the arm is built)."""
    pairs = model.distances(model.clip(q), _NEAR_M)
    scene = [d for d, a, b in pairs if a.startswith("world:") != b.startswith("world:")]
    return (min([_NEAR_M, *(d for d, _a, _b in pairs)]), min([_NEAR_M, *scene]))
