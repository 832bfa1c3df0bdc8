"""Motions planned during execution, from where the robot really is, in the scene as it is.

A whole-SCT check (:mod:`costeer.motion.feasibility`) predicts every configuration before the
task starts; once a person has steered a few states, the arm is somewhere else (0.3 rad away
was measured) and a door has opened. The executor therefore asks, at the entry of a
point-to-point state, for a motion from the measured configuration: :class:`OnlinePlanner`
puts the moving parts (doors, buttons) and the loose objects where the simulation or
perception says they are now, attaches the held ones to the hand, allows the contacts that
exist at the start (fingers that just let go of a mug), and runs the motion check (IK, the
5-knot trajectory, RRT-Connect around the scene when that collides). The answer is a
:class:`JointPath`: dense joint-space samples with the commanded link's pose at each, timed at
the state's top speeds, which the executor follows at whatever rate the person or the
Automaton asks for.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import AbstractContextManager, contextmanager, nullcontext
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Protocol, TypedDict, Unpack, runtime_checkable

import numpy as np

from costeer.geometry import Box, Pose
from costeer.motion.attached import allow_start_contact, attach, detach, rest
from costeer.motion.cartesian import HELD_GRAZE_M, check_cartesian
from costeer.motion.constraints import JointLimits, PoseConstraint
from costeer.motion.frames import LinkFrame
from costeer.motion.model import KinematicModel
from costeer.motion.motion_check import (
    MotionVerdict,
    check_motion,
    samples_along,
    start_collision,
)
from costeer.motion.program import readonly
from costeer.motion.scene import MeasurementSource, SceneShapes
from costeer.motion.trajectory import TrajectoryOptions, TrajectoryResult

if TYPE_CHECKING:
    from costeer.world import World

__all__ = ["CLEARANCES_M", "LIMIT_MARGIN_RAD", "CartesianRequest", "JointPath", "MotionPlan",
           "MotionPlanner", "MotionRequest", "OnlinePlanner", "PlannerOptions",
           "StartRequest", "limit_margin", "plan_to_pose"]

_OPTIONS = TrajectoryOptions(knots=5)
CLEARANCES_M = (0.01, 0.004, 0.0)
"""Clearances a planned motion tries to keep from the scene, widest first [m]."""
LIMIT_MARGIN_RAD = 0.15
"""How far inside its joint limits a planned goal keeps the arm where it can [rad]."""
_NO_PATH = "no collision-free path within"
"""How :func:`~costeer.motion.motion_check.check_motion` says that RRT-Connect found no way."""


@dataclass(frozen=True, eq=False)
class MotionRequest:
    """Move ``link`` of ``robot`` from the measured configuration to a pose in the world."""

    robot: str
    """The robot instance (``edan_arm``)."""
    link: str
    """The commanded link in the robot model (``panda_hand``)."""
    joint_names: tuple[str, ...]
    q: np.ndarray
    """Measured arm joint positions [rad], in the order of ``joint_names``."""
    T_w_link_goal: Pose
    """Where the link must end [m, rad]."""
    position_tol_m: float
    angle_tol_rad: float
    finger_names: tuple[str, ...] = ()
    fingers: np.ndarray = field(default_factory=lambda: np.zeros(0))
    held: tuple[str, ...] = ()
    """Instances carried by the hand (they move with ``link``)."""
    allowed: tuple[str, ...] = ()
    """Instances the motion may touch."""
    workspace: Box | None = None
    """A box in the world the link's origin stays in (the executor's workspace limit)."""
    max_speed_m_s: float = 0.1
    """Top speed of the link [m/s] (the state's input mapping)."""
    max_rate_rad_s: float = 0.5
    """Top angular speed of the link [rad/s]."""
    seed: int = 0
    relax_position_m: float = 0.0
    """How much the position tolerance may widen when the goal is out of reach [m]
    (:func:`~costeer.motion.targets.planning_tolerances`: up to the state's own)."""
    relax_angle_rad: float = 0.0
    state_index: int = -1
    """The SCT state whose entry asks (-1: not said): a planner that executes approved
    motions (:mod:`costeer.remote.approval`) looks its approved motion up by it."""
    goal_posture: tuple[tuple[str, float], ...] = ()
    """(joint, position [rad]) of the arm posture the goal is first sought in (the state's
    :data:`~costeer.motion.shortfall.GOAL_POSTURE`; empty: none)."""


@dataclass(frozen=True, eq=False)
class CartesianRequest:
    """Can ``robot`` follow a Cartesian state's path from the measured configuration?

    The executor asks this at the entry of a state its Cartesian controller drives (a push
    along a line, an axis motion, a turn about a hinge), with the path the check follows
    (:func:`costeer.motion.cartesian.waypoints`); a path that cannot be followed fails the
    state at once instead of at its timeout.
    """

    robot: str
    link: str
    """The commanded link (``panda_hand``)."""
    T_link_actuated: Pose
    """The actuated frame on ``link`` (a fingertip, a held bottle's tip)."""
    joint_names: tuple[str, ...]
    q: np.ndarray
    path_w: tuple[Pose, ...]
    """Poses of the actuated frame along the path, the state's goal last."""
    position_tol_m: float
    angle_tol_rad: float
    relax_position_m: float = 0.0
    relax_angle_rad: float = 0.0
    finger_names: tuple[str, ...] = ()
    fingers: np.ndarray = field(default_factory=lambda: np.zeros(0))
    held: tuple[str, ...] = ()
    allowed: tuple[str, ...] = ()
    """Instances the motion may touch (:func:`costeer.motion.targets.may_touch`)."""
    workspace: Box | None = None
    contact_allowance_m: float = 0.0
    """A collision of the check's arm posture no deeper than this does not fail the path: the
    check picks one posture per waypoint, the controller resolves the arm's redundancy its
    own way, and the force and tracking monitors guard real contact."""


@dataclass(frozen=True, eq=False)
class StartRequest:
    """Is ``robot``'s measured configuration clear of the scene as measured, before it moves?

    The executor asks this once, before the first tick: a start inside an object (a home
    posture with the fingers in a shut microwave door) would meet the first set-point with
    the contact's full force. The rule is ``plan --check``'s first state
    (:func:`costeer.motion.motion_check.start_collision`).
    """

    robot: str
    link: str
    """The hand link (``panda_hand``), which carries the ``held`` objects."""
    joint_names: tuple[str, ...]
    q: np.ndarray
    finger_names: tuple[str, ...] = ()
    fingers: np.ndarray = field(default_factory=lambda: np.zeros(0))
    held: tuple[str, ...] = ()
    """Objects the world state says the hand holds: they ride on ``link``, not in the scene."""
    allowance_m: float = 0.0
    """A penetration no deeper than this is touching, not a start inside the object [m]."""


@dataclass(frozen=True, eq=False)
class JointPath:
    """Joint-space samples of a planned motion, timed at full speed.

    ``time_s[i]`` is when sample ``i`` is reached going at full speed; between samples the
    configuration is interpolated linearly (samples are at most ~0.02 rad apart).
    """

    joint_names: tuple[str, ...]
    q: np.ndarray
    """``N x len(joint_names)`` [rad] (read-only)."""
    T_w_link: tuple[Pose, ...]
    """The commanded link's pose at each sample."""
    time_s: np.ndarray
    """(N,) increasing from 0 [s]."""
    method: str = "trajectory"
    """``trajectory`` (the smooth optimum), ``path`` (RRT-Connect around the scene),
    ``checked`` (the whole-SCT check's motion), ``approved`` (an operator's) or
    ``cartesian`` (the configurations a Cartesian state's path was checked with: the
    controller's posture targets)."""
    min_distance_m: float | None = None
    """Closest approach to the scene along the path (None: nothing within 5 cm)."""
    clearance_m: float = 0.0
    """The distance the path was planned to keep from the scene."""

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    def at(self, t_s: float) -> tuple[np.ndarray, Pose]:
        """(configuration, link pose) at time ``t_s`` along the path (clamped to its ends)."""
        t = min(max(t_s, 0.0), self.duration_s)
        i = int(np.searchsorted(self.time_s, t, side="right")) - 1
        i = min(max(i, 0), len(self.time_s) - 2) if len(self.time_s) > 1 else 0
        if len(self.time_s) == 1:
            return self.q[0].copy(), self.T_w_link[0]
        span = float(self.time_s[i + 1] - self.time_s[i])
        s = 0.0 if span <= 0 else (t - float(self.time_s[i])) / span
        q = (1 - s) * self.q[i] + s * self.q[i + 1]
        return q, self.T_w_link[i].interpolate(self.T_w_link[i + 1], s)


@dataclass(frozen=True, eq=False)
class MotionPlan:
    """The answer to a :class:`MotionRequest`: a path, or why there is none."""

    ok: bool
    reason: str
    path: JointPath | None = None
    plan_time_s: float = 0.0
    blocked: bool = False
    """The target itself touches the scene (with no clearance): no motion can end there."""
    relaxed: str = ""
    """``relaxed by 0.4 mm, 0.6 deg`` when the goal was relaxed (within the state's own
    tolerance), else empty."""
    unsupported: bool = False
    """The planner has no model of this robot: the executor drives the state with its
    Cartesian controller instead (any other failure fails the state)."""


@runtime_checkable
class MotionPlanner(Protocol):
    """What the executor asks for a point-to-point motion (see the module docstring).

    A planner may also offer ``check_cartesian(CartesianRequest) -> MotionPlan`` and
    ``check_start(StartRequest) -> MotionPlan`` (:class:`OnlinePlanner` does): the executor
    then checks each Cartesian state at its entry as the whole-SCT check does, and refuses
    to start from a measured configuration inside the scene."""

    def plan(self, request: MotionRequest) -> MotionPlan:
        ...


class PlannerOptions(TypedDict, total=False):
    """The keywords of :class:`OnlinePlanner` beyond its models and scene."""

    clearances_m: Sequence[float]
    joint_speed_rad_s: float
    limit_margin_rad: float
    options: TrajectoryOptions


class OnlinePlanner:
    """Plans with one Drake model per robot (static obstacles built in) and a live scene.

    ``shapes`` returns the scene now (:func:`costeer.motion.scene.live_shapes` for the
    simulation). The motion keeps the first of ``clearances_m`` it can from the scene (the
    arm tracks a path within millimetres, not exactly; a target inside a microwave leaves
    less room), except by pairs that start closer than that; its goal keeps the arm's joints
    ``limit_margin_rad`` inside their limits where it can (a pre-grasp at a joint limit left
    the straight grasp motion after it no room);
    ``joint_speed_rad_s`` caps the fastest joint when the path is timed.
    """

    def __init__(self, models: Mapping[str, KinematicModel], shapes: Callable[[], SceneShapes],
                 *, clearances_m: Sequence[float] = CLEARANCES_M,
                 joint_speed_rad_s: float = 0.6, limit_margin_rad: float = LIMIT_MARGIN_RAD,
                 options: TrajectoryOptions = _OPTIONS):
        self.models = dict(models)
        self.shapes = shapes
        self.clearances_m = tuple(clearances_m)
        self.joint_speed_rad_s = joint_speed_rad_s
        self.limit_margin_rad = limit_margin_rad
        self.options = options

    @classmethod
    def for_simulation(cls, world: World, sim: MeasurementSource,
                       lock: AbstractContextManager[object] | None = None,
                       **options: Unpack[PlannerOptions]) -> OnlinePlanner:
        """A planner reading a running simulation (``costeer.sim.Simulation``, or anything
        that measures the objects) under ``lock``, if given; ``options`` as the constructor's."""
        from costeer.motion.feasibility import robot_models
        from costeer.motion.scene import live_shapes

        def shapes() -> SceneShapes:
            with lock if lock is not None else nullcontext():
                return live_shapes(sim)

        return cls(robot_models(world, obstacles=shapes().static), shapes, **options)

    def plan(self, request: MotionRequest) -> MotionPlan:
        t0 = time.perf_counter()
        model = self.models.get(request.robot)
        if model is None:
            return self._no_model(request.robot)
        q0 = _full_q(model, request)
        with self._scene(model, request, q0):
            c = PoseConstraint(LinkFrame(request.link), request.T_w_link_goal,
                               position_tol_m=request.position_tol_m,
                               angle_tol_rad=request.angle_tol_rad, name="target")
            with model.allow_contact(request.allowed):
                verdict, clearance = plan_to_pose(
                    model, q0, c, workspace=request.workspace,
                    clearances_m=self.clearances_m,
                    limit_margin=self._limit_margin(model, request), options=self.options,
                    seed=request.seed, relax=(request.relax_position_m, request.relax_angle_rad),
                    prefer_q=posture_q(model, dict(request.goal_posture)))
            path = None
            if verdict.ok and verdict.trajectory is not None:
                path = self._timed(model, verdict.trajectory, request, verdict.method,
                                   verdict.min_distance_m, clearance)
        elapsed = time.perf_counter() - t0
        if path is None:
            return MotionPlan(False, verdict.reason, None, elapsed, blocked=verdict.blocked)
        return MotionPlan(True, "ok", path, elapsed, relaxed=verdict.relaxation_text())

    def path_from_knots(self, request: MotionRequest, names: Sequence[str],
                        times_s: np.ndarray, knots_q: np.ndarray,
                        method: str = "approved") -> JointPath | None:
        """A motion planned elsewhere (the knots of a spline the motion check planned, over
        the model positions ``names``) as the path :meth:`plan` would give for it: sampled
        along the spline and timed at ``request``'s top speeds (None: no model of the robot)."""
        from costeer.motion.trajectory import TrajectoryResult

        model = self.models.get(request.robot)
        if model is None:
            return None
        full = _named_rows(model, names, knots_q)
        traj = TrajectoryResult(True, readonly(np.asarray(times_s, float)), readonly(full), {},
                                0, 0.0, method)
        return self._timed(model, traj, request, method, None, 0.0)

    def goal_distance(self, request: MotionRequest, names: Sequence[str],
                      q_end: np.ndarray) -> tuple[float, float] | None:
        """How far (m, rad) the end of a motion planned elsewhere (positions ``q_end`` of
        the model positions ``names``) puts ``request``'s link from its goal as measured now
        (None: no model of the robot)."""
        model = self.models.get(request.robot)
        if model is None:
            return None
        end = _named_rows(model, names, np.asarray(q_end, float)[None, :])[0]
        d_m, d_rad = model.fk(end, request.link).distance_to(request.T_w_link_goal)
        return float(d_m), float(d_rad)

    def check_cartesian(self, request: CartesianRequest) -> MotionPlan:
        """Follow a Cartesian state's path from the measured configuration, as the check
        does (:func:`costeer.motion.cartesian.check_cartesian`: IK waypoints, no jumps, the
        workspace box, collisions with the scene as measured). When it can be followed,
        ``path`` holds the configurations the check followed it with (method
        ``cartesian``, timed by the fastest joint alone): the executor gives them to the
        Cartesian controller as its posture targets, so that the arm moves through them."""
        t0 = time.perf_counter()
        model = self.models.get(request.robot)
        if model is None:
            return self._no_model(request.robot)
        q0 = _full_q(model, request)
        frame = LinkFrame(request.link, request.T_link_actuated)
        c = PoseConstraint(frame, request.path_w[-1], position_tol_m=request.position_tol_m,
                           angle_tol_rad=request.angle_tol_rad, name="target")
        with self._scene(model, request, q0, swept=False), \
                allow_start_contact(model, q0):
            verdict = check_cartesian(model, q0, c, request.path_w, collisions=True,
                                      min_distance_m=-request.contact_allowance_m,
                                      workspace=request.workspace,
                                      relax=(request.relax_position_m, request.relax_angle_rad),
                                      may_touch=request.allowed, held=request.held,
                                      held_graze_m=HELD_GRAZE_M)
        path = None
        if verdict.ok and verdict.path_q is not None:
            path = self._joint_path(model, verdict.path_q, request.joint_names, request.link,
                                    "cartesian", verdict.min_distance_m, 0.0)
        return MotionPlan(verdict.ok, verdict.reason, path, time.perf_counter() - t0,
                          relaxed=verdict.relaxation_text())

    def check_start(self, request: StartRequest) -> MotionPlan:
        """Whether the measured start is clear of the scene as measured (moving parts and
        loose objects where they are, the held ones on the hand); ``path`` stays None, the
        reason names the pair and the depth when it is not."""
        t0 = time.perf_counter()
        model = self.models.get(request.robot)
        if model is None:
            return self._no_model(request.robot)
        q0 = _full_q(model, request)
        with self._scene(model, request, q0, swept=False):
            reason = start_collision(model, q0, request.allowance_m, "the measured start")
        return MotionPlan(not reason, reason or "ok", None, time.perf_counter() - t0)

    def _no_model(self, robot: str) -> MotionPlan:
        return MotionPlan(False, f"no motion model for robot {robot!r} "
                          f"(have: {', '.join(sorted(self.models)) or 'none'})",
                          unsupported=True)

    @contextmanager
    def _scene(self, model: KinematicModel,
               request: MotionRequest | CartesianRequest | StartRequest,
               q0: np.ndarray, swept: bool = True) -> Iterator[None]:
        """The live scene in ``model`` for one request: moving parts and loose objects where
        they are measured, the held ones on the commanded link. ``swept``: with the copies
        of a still-moving part along the rest of its travel (a planned motion avoids where
        a released door will be); a Cartesian state's check, like the whole-SCT check, has
        the parts where they are (a door the hand has just let go of drifts a little, it
        does not swing to its stop: its copies stood in the back-off's path)."""
        scene = self.shapes()
        registered = []
        try:
            for instance, shapes in (*scene.moving.items(), *scene.free.items()):
                if not swept:
                    shapes = [o for o in shapes if "~" not in o.name]
                if instance not in request.held:
                    registered.append(rest(model, instance, shapes))
            for instance in request.held:
                if instance in scene.free:
                    registered.append(attach(model, instance, scene.free[instance],
                                             request.link, q0))
            yield
        finally:
            for a in registered:
                detach(model, a)

    def _limit_margin(self, model: KinematicModel, request: MotionRequest) -> list[JointLimits]:
        """The arm's joint limits narrowed by ``limit_margin_rad`` at the goal (not the start:
        the arm may be nearer its limits than that already)."""
        return limit_margin(model, request.joint_names, self.limit_margin_rad)

    def _timed(self, model: KinematicModel, trajectory: TrajectoryResult,
               request: MotionRequest, method: str, min_distance_m: float | None,
               clearance_m: float) -> JointPath:
        return self._joint_path(model, samples_along(trajectory), request.joint_names,
                                request.link, method, min_distance_m, clearance_m,
                                request.max_speed_m_s, request.max_rate_rad_s)

    def _joint_path(self, model: KinematicModel, qs: np.ndarray, joint_names: Sequence[str],
                    link: str, method: str, min_distance_m: float | None, clearance_m: float,
                    max_speed_m_s: float = math.inf, max_rate_rad_s: float = math.inf
                    ) -> JointPath:
        """Configurations ``qs`` (model positions) as a :class:`JointPath` over
        ``joint_names``, each step timed by the slowest of its fastest joint at
        ``joint_speed_rad_s``, the link at ``max_speed_m_s`` and ``max_rate_rad_s``."""
        poses = [model.fk(q, link) for q in qs]
        columns = [model.index(n) for n in joint_names]
        arm = np.asarray(qs)[:, columns]
        times = [0.0]
        for i in range(1, len(arm)):
            dq = float(np.max(np.abs(arm[i] - arm[i - 1]), initial=0.0))
            d_m, d_rad = poses[i - 1].distance_to(poses[i])
            times.append(times[-1] + max(dq / self.joint_speed_rad_s,
                                         d_m / max_speed_m_s, d_rad / max_rate_rad_s, 1e-6))
        return JointPath(tuple(joint_names), readonly(arm), tuple(poses),
                         readonly(np.asarray(times)), method, min_distance_m, clearance_m)


def plan_to_pose(model: KinematicModel, q0: np.ndarray, c: PoseConstraint, *,
                 workspace: Box | None, clearances_m: Sequence[float],
                 limit_margin: Sequence[JointLimits], options: TrajectoryOptions = _OPTIONS,
                 seed: int = 0, relax: tuple[float, float] = (0.0, 0.0),
                 prefer_q: np.ndarray | None = None) -> tuple[MotionVerdict, float]:
    """The point-to-point motion execution plans, as the check plans it: (verdict, clearance).

    The link of ``c`` stays inside ``workspace``; pairs closer than the clearance at ``q0``
    are ignored for this motion; the motion keeps the first of ``clearances_m`` it can; its
    goal keeps ``limit_margin`` where it can (last resort: a goal at a joint limit). Loose
    and held objects must already be in the model. ``prefer_q``: the goal's first seed.
    When no try finds a way around the scene, the tries that failed for want of one are
    made again with the hand's retreat along its approach axis first
    (:mod:`costeer.motion.retreat`: out of a cavity); every motion found without it is
    found as before.
    """
    tries = [(clearance, list(limit_margin)) for clearance in clearances_m]
    if limit_margin:
        tries.append((clearances_m[-1], []))
    verdict: MotionVerdict | None = None
    first: MotionVerdict | None = None
    unreachable: set[bool] = set()  # with / without the margin (IK has no collision terms)
    no_path: list[tuple[float, list[JointLimits]]] = []
    for retreat, attempts in ((False, tries), (True, no_path)):
        for clearance, goal_constraints in attempts:  # widest first: targets sit closer
            if bool(goal_constraints) in unreachable:
                continue
            keep = (model.keep_inside(c.frame.link, workspace) if workspace is not None
                    else nullcontext())
            with keep, allow_start_contact(model, q0, clearance + 0.002):
                verdict = check_motion(model, q0, c, options=options, collisions=True,
                                       min_distance_m=clearance, seed=seed,
                                       goal_constraints=goal_constraints, relax=relax,
                                       prefer_q=prefer_q, retreat=retreat)
            if verdict.ok and verdict.trajectory is not None:
                return verdict, clearance
            if verdict.reason.startswith("target out of reach"):
                unreachable.add(bool(goal_constraints))
            if not retreat and _NO_PATH in verdict.reason:
                no_path.append((clearance, goal_constraints))
        first = first or verdict
    assert first is not None
    if no_path:  # the first pass's verdict, as without the retreat, which did not help
        first = replace(first, reason=f"{first.reason} (also with the hand's retreat along "
                        "its approach axis first)")
    return first, clearances_m[-1]


def limit_margin(model: KinematicModel, joint_names: Sequence[str], margin_rad: float
                 ) -> list[JointLimits]:
    """The joints' limits narrowed by ``margin_rad`` (joints with room for it)."""
    if margin_rad <= 0:
        return []
    lower, upper = {}, {}
    for name in joint_names:
        i = model.index(name)
        lo, hi = float(model.lower[i]), float(model.upper[i])
        if np.isfinite(lo) and np.isfinite(hi) and hi - lo > 4 * margin_rad:
            lower[name], upper[name] = lo + margin_rad, hi - margin_rad
    return [JointLimits(lower, upper, name="limit_margin")] if lower else []


def posture_q(model: KinematicModel, posture: Mapping[str, float]) -> np.ndarray | None:
    """The model's configuration for a named arm posture (its nominal posture elsewhere);
    None when ``posture`` is empty."""
    if not posture:
        return None
    names = list(posture)
    return model.clip(_named_rows(model, names, np.array([[posture[n] for n in names]]))[0])


def _named_rows(model: KinematicModel, names: Sequence[str], rows_q: np.ndarray) -> np.ndarray:
    """Model configurations (one per row of ``rows_q``, whose columns are the positions
    ``names``): the named positions the model has, its nominal posture elsewhere."""
    rows_q = np.asarray(rows_q, float)
    full = np.tile(np.asarray(model.nominal_q, float), (len(rows_q), 1))
    for j, name in enumerate(names):
        if name in model.position_names:
            full[:, model.index(name)] = rows_q[:, j]
    return full


def _full_q(model: KinematicModel, request: MotionRequest | CartesianRequest | StartRequest
            ) -> np.ndarray:
    """The model's configuration for the measured arm joints and fingers."""
    q = np.array(model.nominal_q, dtype=float)
    names: Sequence[str] = (*request.joint_names, *request.finger_names)
    values = np.concatenate([np.asarray(request.q, float), np.asarray(request.fingers, float)])
    known = set(model.position_names)
    for name, value in zip(names, values, strict=True):
        if name in known:
            q[model.index(name)] = value
    return model.clip(q)

