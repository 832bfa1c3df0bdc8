"""Check a whole SCT before executing it, and backtrack when it is not feasible.

The CATs paper names this as future work (section V): "simulations with feasibility checks and
backtracking mechanisms as in the Action Templates approach". :func:`check_sct` walks the
states in order with one configuration per robot, each state starting where the previous one
ends, and checks each motion the way execution will do it: a point-to-point state by the
planner execution calls at its entry (:func:`~costeer.motion.online.plan_to_pose`: the same
IK, tolerances, clearances, joint-limit margin and workspace box), a Cartesian state by
following its straight path or arc (:mod:`costeer.motion.cartesian`), including states that
move a frame of a held object (a bottle's tip while pouring). Contact with the target's own
object is allowed where the state is meant to touch it. :func:`check_and_repair` replans
without a failing grounded CAT, so the planner picks another grounding (another instance of
the class, another object-robot set), until a plan checks out or none is left.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, TypedDict, Unpack

import numpy as np

from costeer.geometry import Box, Pose
from costeer.motion.attached import LooseObjects, allow_support_contact, detach, rest
from costeer.motion.cartesian import (
    CONTACT_ALLOWANCE_M,
    check_cartesian,
    waypoints,
)
from costeer.motion.constraints import PoseConstraint
from costeer.motion.frames import LinkFrame
from costeer.motion.model import KinematicModel, Obstacle
from costeer.motion.motion_check import (
    MotionVerdict,
    check_motion,
    start_collision,
)
from costeer.motion.online import (
    CLEARANCES_M,
    LIMIT_MARGIN_RAD,
    limit_margin,
    plan_to_pose,
    posture_q,
)
from costeer.motion.parts import MovingParts
from costeer.motion.scene import obstacles_from_world, scene_shapes
from costeer.motion.shortfall import goal_posture, stopped_short
from costeer.motion.targets import (
    actuated_frame,
    is_planned,
    may_touch,
    planning_tolerances,
    state_target,
    target_frame_pose,
)
from costeer.motion.trajectory import TrajectoryOptions, TrajectoryResult
from costeer.world import Atom, WorldState

if TYPE_CHECKING:
    import numpy.typing as npt

    from costeer.cat import CatLibrary
    from costeer.pipeline import PlannedTask
    from costeer.sct.model import SCT, SCTState
    from costeer.symbolic import GroundedAction
    from costeer.world import Formula, World

__all__ = ["FeasibilityReport", "RepairAttempt", "RepairReport", "StateCheck", "check_and_repair",
           "check_sct", "robot_models"]

_OPTIONS = TrajectoryOptions(knots=5)
_GRASPED = "grasped"
"""The predicate whose block effects attach (positive) and release (negative) an object."""
_FREE = "free"
"""The predicate of a hand that holds nothing."""


@dataclass(frozen=True)
class StateCheck:
    """The verdict on one SCT state."""

    index: int
    operation: str
    robot: str
    ok: bool
    solve_time_s: float
    residual: float
    """Largest violation of the state's target at the answer [m or rad]; 0 when it holds."""
    reason: str
    """``ok``, ``not a motion`` or why the state fails."""
    min_distance_m: float | None = None
    """Closest approach to the scene along the motion into the state (None: not checked)."""
    q: tuple[float, ...] | None = None
    """The configuration at the end of the state."""
    motion: str = "-"
    """How the motion was found: ``trajectory`` (the 5-knot optimum), ``path`` (a
    collision-free joint-space path around the scene, RRT-Connect), ``-`` (none)."""
    held: tuple[str, ...] = ()
    """Objects attached to the robot (carried) during the state."""
    relaxed: str = ""
    """``relaxed by 0.4 mm, 0.6 deg`` when the target was relaxed (within the state's own
    tolerance, as execution would), else empty."""
    parts: tuple[tuple[str, str, float], ...] = ()
    """(instance, joint, value [rad or m]) of the doors' and drawers' joints the state was
    checked with: where the motions and effects before it leave them
    (:class:`~costeer.motion.parts.MovingParts`)."""
    adapted: str = ""
    """How the state was adapted to the arm, as execution does it too, else empty:
    ``stops 3.0 cm short of its target`` (:mod:`~costeer.motion.shortfall`)."""
    at_start: bool = False
    """The robot's start configuration failed, before any motion: no other plan starts
    elsewhere, so :func:`check_and_repair` does not replan around it."""


@dataclass(frozen=True, eq=False)
class FeasibilityReport:
    """Per-state verdicts of an SCT, in order; checking stops at the first failure."""

    ok: bool
    states: tuple[StateCheck, ...]
    trajectories: Mapping[int, TrajectoryResult] = field(default_factory=dict)
    """The checked motion into each motion state, by state index (for the Automaton)."""
    time_s: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "trajectories", MappingProxyType(dict(self.trajectories)))

    @property
    def failure(self) -> StateCheck | None:
        return next((s for s in self.states if not s.ok), None)

    def to_dict(self) -> dict[str, Any]:
        return {"ok": self.ok, "time_s": self.time_s,
                "states": [{"index": s.index, "operation": s.operation, "robot": s.robot,
                            "ok": s.ok, "solve_time_ms": 1e3 * s.solve_time_s,
                            "residual": s.residual, "reason": s.reason,
                            "min_distance_m": s.min_distance_m, "motion": s.motion,
                            "held": list(s.held), "relaxed": s.relaxed,
                            "parts": [list(p) for p in s.parts], "adapted": s.adapted}
                           for s in self.states]}


@dataclass(frozen=True)
class RepairAttempt:
    """One plan tried by :func:`check_and_repair`."""

    plan: tuple[str, ...]
    """The grounded CATs, empty when the planner found none."""
    excluded: tuple[str, ...]
    """Grounded CATs the planner was told to avoid."""
    report: FeasibilityReport | None
    reason: str


@dataclass(frozen=True, eq=False)
class RepairReport:
    """The outcome of checking and repairing: the last attempt is the answer."""

    ok: bool
    attempts: tuple[RepairAttempt, ...]
    task: PlannedTask | None = None
    """The feasible plan and its SCT when ok."""

    def to_dict(self) -> dict[str, Any]:
        return {"ok": self.ok, "attempts": [
            {"plan": list(a.plan), "excluded": list(a.excluded), "reason": a.reason,
             "check": a.report.to_dict() if a.report else None} for a in self.attempts]}


def robot_models(world: World, collisions: bool = True,
                 obstacles: Sequence[Obstacle] | None = None) -> dict[str, KinematicModel]:
    """A Drake model per robot instance, placed at its pose, with the scene's obstacles.

    ``obstacles``: the static obstacles when the caller has them (a running simulation's);
    by default they are taken from the world's scene.
    """
    if obstacles is None:
        obstacles = obstacles_from_world(world) if collisions else []
    return {r.name: KinematicModel.for_robot(r.robot, T_world_robot=r.pose or Pose.identity(),
                                             obstacles=obstacles)
            for r in world.robots if r.robot is not None}


def _fail(state: SCTState, t0: float, residual: float, reason: str) -> StateCheck:
    return StateCheck(state.index, state.operation, state.robot, False, time.perf_counter() - t0,
                      residual, reason)


@dataclass(frozen=True)
class _Settings:
    """How the check moves, as execution will (see :func:`check_sct`)."""

    options: TrajectoryOptions
    min_distance_m: float
    collisions: bool
    workspace: Box | None
    clearances_m: tuple[float, ...]
    limit_margin_rad: float


def _verdict(model: KinematicModel, state: SCTState, q_prev: np.ndarray, frame: LinkFrame,
             goal: Pose, T_target: Pose, loose: LooseObjects, how: _Settings) -> MotionVerdict:
    tol = planning_tolerances(state.transition)
    relax = (tol.relax_position_m, tol.relax_angle_rad)
    c = PoseConstraint(frame, goal, position_tol_m=tol.position_tol_m,
                       angle_tol_rad=tol.angle_tol_rad, name="target")
    if is_planned(state):  # execution plans a joint path at the state's entry
        prefer = posture_q(model, goal_posture(state))
        if not how.collisions:
            return check_motion(model, q_prev, c, options=how.options, collisions=False,
                                seed=state.index, relax=relax, prefer_q=prefer)
        arm = [n for n, a in zip(model.position_names, model.active, strict=True) if a]
        verdict, _clearance = plan_to_pose(
            model, q_prev, c, workspace=how.workspace, clearances_m=how.clearances_m,
            limit_margin=limit_margin(model, arm, how.limit_margin_rad),
            options=how.options, seed=state.index, relax=relax, prefer_q=prefer)
        return verdict
    allowed = list(may_touch(state))
    path = waypoints(state, model.fk(q_prev, frame), goal, T_target)
    with allow_support_contact(model, loose.fresh):
        return check_cartesian(model, q_prev, c, path, collisions=how.collisions,
                               min_distance_m=how.min_distance_m, workspace=how.workspace,
                               relax=relax, may_touch=allowed, held=loose.held_names)


def _check_state(model: KinematicModel, state: SCTState, q_prev: np.ndarray, frame: LinkFrame,
                 goal: Pose, T_target: Pose, loose: LooseObjects, how: _Settings,
                 parts: tuple[tuple[str, str, float], ...] = ()
                 ) -> tuple[StateCheck, TrajectoryResult | None]:
    t0 = time.perf_counter()
    v = _verdict(model, state, q_prev, frame, goal, T_target, loose, how)
    q = None if v.q is None else tuple(float(x) for x in v.q)
    short = stopped_short(state)
    adapted = f"stops {short * 100:.1f} cm short of its target" if short > 0 else ""
    return StateCheck(state.index, state.operation, state.robot, v.ok, time.perf_counter() - t0,
                      v.residual, v.reason, v.min_distance_m, q, v.method,
                      loose.held_names, v.relaxation_text(), parts, adapted), v.trajectory


def _grasp_effects(state: SCTState) -> list[tuple[str, str, bool]]:
    """(object, robot, grasped) for each ``(grasped ?object ?robot)`` effect of the state."""
    out = []
    for lit in state.block_effect:
        atom = lit.atom
        if atom.predicate == _GRASPED and len(atom.args) == 2:
            out.append((atom.args[0], atom.args[1], lit.positive))
    return out


def check_sct(sct: SCT, world: World, *, models: Mapping[str, KinematicModel] | None = None,
              q_start: Mapping[str, npt.ArrayLike] | None = None, collisions: bool = True,
              min_distance_m: float = -CONTACT_ALLOWANCE_M,
              options: TrajectoryOptions = _OPTIONS,
              shapes: Mapping[str, Sequence[Obstacle]] | None = None,
              workspace: Box | None = None,
              clearances_m: tuple[float, ...] = CLEARANCES_M,
              limit_margin_rad: float = LIMIT_MARGIN_RAD) -> FeasibilityReport:
    """Check every state of ``sct`` in sequence, each from where the previous one ends.

    ``shapes``: collision shapes of the loose objects by instance (default: from the world's
    scene). They are obstacles where they rest, and ride on the hand while a
    ``(grasped ?object ?robot)`` effect holds (:class:`~costeer.motion.attached.LooseObjects`).
    ``workspace``, ``clearances_m`` and ``limit_margin_rad`` are execution's: the box the
    commanded link stays in, the clearances a planned motion tries, its goal's margin from
    the joint limits. ``min_distance_m``: clearance of the Cartesian states (default: a graze
    of at most :data:`~costeer.motion.cartesian.CONTACT_ALLOWANCE_M`, execution's rule).
    """
    t0 = time.perf_counter()
    how = _Settings(options, min_distance_m, collisions, workspace, tuple(clearances_m),
                    limit_margin_rad)
    models = dict(models) if models is not None else robot_models(world, collisions)
    if shapes is None:
        shapes = scene_shapes(world)[1] if collisions else {}
    q = {r: np.array(m.nominal_q) for r, m in models.items()}
    for r, value in (q_start or {}).items():
        q[r] = models[r].clip(value)
    checks: list[StateCheck] = []
    trajectories: dict[int, TrajectoryResult] = {}
    loose = {r: LooseObjects(m, shapes) for r, m in models.items()}
    objects = _ObjectPoses(world)
    moving = MovingParts(world, collisions)
    closed = {r: False for r in models}
    link: dict[str, str] = {}
    started: set[str] = set()
    try:
        for state in sct.states:
            model = models.get(state.robot)
            if model is not None and state.robot not in started and collisions:
                started.add(state.robot)
                # a start given (measured, or where the check's own grazing path left the
                # arm) may graze as a Cartesian path may; home must be clear
                with _parts_at_rest(model, moving):
                    start = start_collision(model, q[state.robot],
                                            CONTACT_ALLOWANCE_M
                                            if state.robot in (q_start or {}) else 0.0)
                if start:
                    checks.append(StateCheck(state.index, state.operation, state.robot, False,
                                             0.0, 0.0, start,
                                             q=tuple(float(x) for x in q[state.robot]),
                                             at_start=True))
                    break
            if model is None:
                checks.append(StateCheck(state.index, state.operation, state.robot, False, 0.0,
                                         0.0, f"no robot model for {state.robot!r}"))
                break
            if state.target.kind == "fingers" and state.target.fingers is not None:
                closed[state.robot] = _closing(world, state.robot, state.target.fingers)
            held = objects.held_frames(state.robot)
            target = state_target(state, model, q[state.robot], held)
            if target is None:
                ref = state.motion_ref
                unresolved = (state.target.kind == "frame" and ref is not None
                              and actuated_frame(state, held) is None)
                reason = (f"the actuated frame {ref.name} is on {ref.anchor}, which "
                          f"{state.robot} does not hold"
                          if unresolved and ref is not None else "not a motion")
                checks.append(StateCheck(state.index, state.operation, state.robot,
                                         not unresolved, 0.0, 0.0, reason,
                                         held=loose[state.robot].held_names))
                if unresolved:
                    break
            else:
                frame, pose = target
                link[state.robot] = frame.link
                T_target = target_frame_pose(state, model, q[state.robot]) or pose
                with _parts_at_rest(model, moving):
                    # a hand that holds a door's handle or a drawer's moves it along
                    anchor = state.target.frame.anchor if state.target.frame else None
                    pinched = (moving.held_link(model, q[state.robot], anchor)
                               if closed[state.robot] and not is_planned(state) else None)
                    check, traj = _check_state(model, state, q[state.robot], frame, pose,
                                               T_target, loose[state.robot], how,
                                               moving.values())
                loose[state.robot].fresh = []
                checks.append(check)
                if not check.ok:
                    break
                if traj is not None:
                    trajectories[state.index] = traj
                if check.q is not None:
                    q_end = np.array(check.q)
                    if pinched is not None and anchor is not None:
                        p0, p1 = (model.fk(x, frame.link).translation_m
                                  for x in (q[state.robot], q_end))
                        _ride(moving, moving.carry(anchor, pinched, p0, p1), objects, loose)
                    q[state.robot] = q_end
            _ride(moving, moving.apply(state.block_effect), objects, loose)
            for obj, robot, grasped in _grasp_effects(state):
                if robot not in loose:
                    continue
                if not grasped:
                    objects.release(obj, models[robot], q[robot])
                    loose[robot].release(obj, q[robot])
                elif robot in link:
                    objects.grasp(obj, robot, link[robot], models[robot], q[robot])
                    loose[robot].grasp(obj, link[robot], q[robot])
    finally:
        for attached in loose.values():
            attached.clear()
    ok = len(checks) == len(sct.states) and all(c.ok for c in checks)
    return FeasibilityReport(ok, tuple(checks), trajectories, time.perf_counter() - t0)


def _closing(world: Any, robot: str, fingers: Any) -> bool:
    """Whether a finger target closes the hand (nearer the spec's closed than open values)."""
    from costeer.errors import CosteerError
    from costeer.robot import robot_spec

    f = np.asarray(fingers, dtype=float)
    try:
        spec = robot_spec(world.instances[robot].robot)
    except (CosteerError, KeyError, AttributeError):
        return True  # no spec: let the geometry decide (see MovingParts.held_link)
    if len(spec.finger_open) != len(f) or len(spec.finger_closed) != len(f):
        return True
    return bool(np.linalg.norm(f - np.asarray(spec.finger_closed))
                < np.linalg.norm(f - np.asarray(spec.finger_open)))


def _ride(moving: MovingParts, moved: Mapping[str, Pose], objects: _ObjectPoses,
          loose: Mapping[str, LooseObjects]) -> None:
    """Loose objects on a support of a moved door or drawer move with it."""
    if not moved:
        return
    at_rest = {n: objects.T_world[n] for a in loose.values() for n in a.resting
               if n in objects.T_world and n not in objects.held}
    for obj, T_new in moving.riders(moved, at_rest).items():
        T_delta = T_new @ objects.T_world[obj].inverse()
        objects.T_world[obj] = T_new
        for attached in loose.values():
            attached.move(obj, T_delta)


@contextmanager
def _parts_at_rest(model: KinematicModel, moving: MovingParts) -> Iterator[None]:
    """Within the block, ``model`` has the doors, drawers and buttons where the check has
    them now. The start check needs them as much as a state's motion does: without them a
    home posture with the fingers in a shut microwave door was "clear" (issue 10)."""
    parts = [rest(model, inst, shapes) for inst, shapes in moving.shapes().items()]
    try:
        yield
    finally:
        for part in parts:
            detach(model, part)


class _ObjectPoses:
    """Where each instance is during the check, and which robot link holds it."""

    def __init__(self, world: World):
        self.T_world = {name: inst.pose for name, inst in world.instances.items()
                        if inst.pose is not None}
        self.held: dict[str, tuple[str, LinkFrame]] = {}
        """instance -> (robot, holding link at ``T_link_object``)."""

    def held_frames(self, robot: str) -> dict[str, LinkFrame]:
        return {inst: frame for inst, (r, frame) in self.held.items() if r == robot}

    def grasp(self, instance: str, robot: str, link: str, model: KinematicModel,
              q: np.ndarray) -> None:
        T = self.T_world.get(instance)
        if T is not None:
            self.held[instance] = (robot, LinkFrame(link, model.fk(q, link).inverse() @ T))

    def release(self, instance: str, model: KinematicModel, q: np.ndarray) -> None:
        held = self.held.pop(instance, None)
        if held is not None:
            self.T_world[instance] = model.fk(q, held[1])


def _goal_holds_before(task: PlannedTask, index: int, state: WorldState | None) -> bool:
    """Whether the goal holds with the block effects of the states before ``index``: a
    state that fails after it (a back-off from the button blocked by the arm's own links)
    stops execution, whose recovery reads the facts back and finds the goal reached."""
    goal, sct = task.result.goal, task.sct
    if goal is None or sct is None:
        return False
    facts = state if state is not None else WorldState.initial(task.world)
    for earlier in sct.states[:index]:
        facts = facts.apply(earlier.block_effect)
    return facts.satisfies(goal)


def _as_recovered(world: World, library: CatLibrary, goal: Formula | str | None,
                  task: PlannedTask, report: FeasibilityReport, index: int,
                  state: WorldState | None, timeout_s: float,
                  checker: Callable[[SCT, World], FeasibilityReport] | None,
                  check: CheckOptions, recoveries: int) -> RepairReport | None:
    """The check of what execution's recovery does when state ``index`` fails: replan from
    the facts the block effects before it left (a door the swing opened is open: the
    templates' rule puts it there) and from the arm where the check had it then; None when
    the states before it changed nothing or carried an object (whose new pose the world
    file does not have). The hand, holding nothing then, is free, as the recovery reads it
    back from the physics."""
    from dataclasses import replace

    sct = task.sct
    assert sct is not None
    earlier = sct.states[:index]
    start = state if state is not None else WorldState.initial(world)
    facts = start
    for s in earlier:
        facts = facts.apply(s.block_effect)
    if recoveries < 1 or any(_grasp_effects(s) for s in earlier):
        return None
    # the recovery reads the hand back: holding nothing, it is free (costeer.sim.facts),
    # whatever the block the failed state is in was going to say at its end
    hands = {r.name for r in world.robots}
    facts = replace(facts, facts=frozenset(
        {a for a in facts.facts if not (a.predicate == _GRASPED and a.args[-1:] and
                                        a.args[-1] in hands)}
        | {Atom(_FREE, (r,)) for r in hands}))
    if facts.facts == start.facts:  # nothing changed: the recovery would replan the same
        return None
    q_end = {c.robot: c.q for c in report.states if c.q is not None and c.index < index}
    resumed = replace(world, init=facts.facts)
    options = dict(check)
    options["q_start"] = {**(check.get("q_start") or {}), **q_end}
    return check_and_repair(resumed, library, goal, max_attempts=1, timeout_s=timeout_s,
                            checker=checker, max_recoveries=recoveries - 1,
                            **options)  # type: ignore[arg-type]


class CheckOptions(TypedDict, total=False):
    """The keywords of :func:`check_sct` that :func:`check_and_repair` passes on."""

    models: Mapping[str, KinematicModel] | None
    q_start: Mapping[str, npt.ArrayLike] | None
    collisions: bool
    min_distance_m: float
    options: TrajectoryOptions
    shapes: Mapping[str, Sequence[Obstacle]] | None
    workspace: Box | None
    clearances_m: tuple[float, ...]
    limit_margin_rad: float


def _from_line_posture(task: PlannedTask, report: FeasibilityReport, world: World,
                       check: CheckOptions) -> tuple[PlannedTask, FeasibilityReport]:
    """``task`` checked again with the pose state before its failing line seeded with a
    posture that follows the whole line (:func:`~costeer.motion.shortfall.seed_line_posture`),
    when there is one and the check then gets further; else ``task`` and ``report`` as they
    were. Execution runs the seeded SCT: its planner seeds that state's goal alike."""
    from costeer.motion.shortfall import seed_line_posture

    failure = report.failure
    if failure is None or task.sct is None:
        return task, report
    seeded = seed_line_posture(task.sct, world, failure.index)
    if seeded is None:
        return task, report
    again = check_sct(seeded, world, **check)
    later = again.failure
    if again.ok or (later is not None and later.index > failure.index):
        return replace(task, sct=seeded), again
    return task, report


def check_and_repair(world: World, library: CatLibrary, goal: Formula | str | None = None, *,
                     max_attempts: int = 4, timeout_s: float = 30.0,
                     state: WorldState | None = None, max_recoveries: int = 2,
                     checker: Callable[[SCT, World], FeasibilityReport] | None = None,
                     **check: Unpack[CheckOptions]) -> RepairReport:
    """Plan, check, and replan without each failing grounded CAT until a plan checks out.

    A plan whose first failing state comes after the goal already holds (by the block
    effects before it) checks out too, with the failure in its reason: execution stops
    there and its recovery finds the goal reached. So does one whose failure comes after
    its blocks changed the facts (a door swung open) when a plan from those facts, from the
    arm where the check had it, checks out: that is what execution's recovery replans and
    runs (:func:`_as_recovered`), for up to ``max_recoveries`` recoveries in a row.

    ``checker`` checks one SCT instead of the arms' :func:`check_sct` (with ``check``'s
    options): a humanoid's is :func:`costeer.humanoid.check.check_humanoid_sct`.
    """
    from costeer.pipeline import plan_task

    if checker is None:
        check["models"] = check.get("models") or robot_models(world,
                                                              check.get("collisions", True))
        if check.get("shapes") is None:  # the loose objects' shapes, once for every attempt
            check["shapes"] = scene_shapes(world)[1] if check.get("collisions", True) else {}
    excluded: list[GroundedAction] = []
    attempts: list[RepairAttempt] = []
    from costeer.sct.alternatives import VARIANT_ATTEMPTS, groundings_tried

    while groundings_tried(excluded) < max_attempts and \
            len(attempts) < max_attempts * VARIANT_ATTEMPTS:
        task = plan_task(world, library, goal, state=state, timeout_s=timeout_s,
                         exclude=excluded)
        names = tuple(str(e) for e in excluded)
        if not task.found or task.sct is None:
            attempts.append(RepairAttempt((), names, None,
                                          f"no plan avoiding {', '.join(names) or 'nothing'}: "
                                          f"{task.result.reason}"))
            return RepairReport(False, tuple(attempts))
        report = (checker(task.sct, world) if checker is not None
                  else check_sct(task.sct, world, **check))
        plan = tuple(str(s) for s in task.sct.plan)  # with the alternative sets chosen
        if report.ok:
            attempts.append(RepairAttempt(plan, names, report, "feasible"))
            return RepairReport(True, tuple(attempts), task)
        if checker is None:  # a line the pose state's posture cannot follow: another posture
            task, report = _from_line_posture(task, report, world, check)
            if report.ok:
                attempts.append(RepairAttempt(plan, names, report, "feasible"))
                return RepairReport(True, tuple(attempts), task)
        failure = report.failure
        assert failure is not None
        if failure.at_start:  # not a CAT's fault: every plan starts there
            attempts.append(RepairAttempt(plan, names, report,
                                          f"{failure.reason}; every plan starts there"))
            return RepairReport(False, tuple(attempts))
        if _goal_holds_before(task, failure.index, state):
            attempts.append(RepairAttempt(
                plan, names, report, f"feasible: the goal holds before state {failure.index} "
                f"({failure.operation}), which fails ({failure.reason}); execution's recovery "
                "finds the goal reached"))
            return RepairReport(True, tuple(attempts), task)
        resumed = _as_recovered(world, library, goal, task, report, failure.index, state,
                                timeout_s, checker, check, max_recoveries)
        if resumed is not None and resumed.ok:
            attempts.append(RepairAttempt(
                plan, names, report, f"feasible after a recovery: state {failure.index} "
                f"({failure.operation}) fails ({failure.reason}); replanned from the facts "
                f"then, as execution's recovery does, {resumed.attempts[-1].reason}"))
            return RepairReport(True, tuple(attempts), task)  # execution runs this plan
        assert task.sct is not None
        bad = task.sct.plan[task.sct.states[failure.index].action_index]
        attempts.append(RepairAttempt(plan, names, report,
                                      f"state {failure.index} ({failure.operation}) of {bad}: "
                                      f"{failure.reason}"))
        excluded.append(bad)
    return RepairReport(False, tuple(attempts))
