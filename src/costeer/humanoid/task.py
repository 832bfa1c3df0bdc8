"""Execute an SCT with a humanoid: ``walk_to`` states walk, reach states reach standing.

The arms' executor (:mod:`costeer.execution`) steers an end effector at 100 Hz; a humanoid's
states are whole motions of a walking controller, so :func:`execute_humanoid_sct` runs them
one after another on a :class:`~costeer.humanoid.robot.HumanoidRobot`:

- ``walk_to``: the target is a stance frame (feet midpoint on the floor, +X the heading).
  Supervised (the Automaton's state): footsteps are planned from the measured feet to the
  stance, logged (``footsteps_planned``, every step), approved (``footsteps_approved``, by
  ``approve``: headless runs approve automatically, ``costeer run --approve`` asks) and
  walked. Steered (the person's state): the joystick moves the walking goal; every two steps
  the footsteps are replanned from the measured feet to the goal as it is then
  (``goal_steered`` and ``footsteps_planned`` each time), until the feet stand on the stance.
- ``reach_position`` / ``reach_full_pose``: the actuated frame is a robot frame on a hand's
  link; a standing whole-body reach (:mod:`costeer.humanoid.reach`) puts that point on the
  target's position (orientation is not constrained: the G1's hands have no fingers to
  orient) and the walking controller moves there in double support.

A state is left when its transition holds as measured in the simulation (feet within the
tolerance of the stance, the point within the tolerance of the target); otherwise the run
fails there with the reason. Block effects update the symbolic state as in the arms'
executor; :func:`physics_facts` re-measures them at the end.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from costeer.errors import ExecutionError
from costeer.humanoid.footsteps import FootstepPlan
from costeer.humanoid.robot import HumanoidRobot
from costeer.humanoid.steer import SimulatedJoystick
from costeer.sct.model import SCT, SCTState
from costeer.world.facts import Atom, evaluate

__all__ = ["HUMANOID_OPERATIONS", "Approver", "HumanoidRunResult", "auto_approve",
           "execute_humanoid_sct", "physics_facts", "stance_of"]

HUMANOID_OPERATIONS = ("walk_to", "reach_position", "reach_full_pose")
STEPS_PER_STEERED_PLAN = 2

Approver = Callable[[FootstepPlan, SCTState], bool]
"""Asked before a supervised walk: True walks the plan, False fails the state."""


def auto_approve(plan: FootstepPlan, state: SCTState) -> bool:
    """Headless supervision: every plan that reaches its stance is approved."""
    return plan.reached


@dataclass
class HumanoidRunResult:
    """How a humanoid run went (the fields the arms' ``costeer run --json`` has too)."""

    success: bool
    goal_satisfied: bool
    final_facts: list[str]
    sim_time_s: float
    states: int
    steered_states: int
    """``walk_to`` states whose walking goal the person steered."""
    fault: str | None = None
    failures: list[dict[str, Any]] = field(default_factory=list)
    steps_walked: int = 0
    plans: int = 0

    def to_dict(self) -> dict[str, Any]:
        return {"success": self.success, "goal_satisfied": self.goal_satisfied,
                "final_facts": self.final_facts, "sim_time_s": round(self.sim_time_s, 3),
                "states": self.states, "steered_states": self.steered_states,
                "steps_walked": self.steps_walked, "plans": self.plans,
                "fault": self.fault, "failures": self.failures}


def stance_of(robot: HumanoidRobot, state: SCTState) -> Any:
    """The stance a ``walk_to`` state's target frame asks for (world)."""
    frame = state.target.frame
    if frame is None or frame.pose_world is None:
        raise ExecutionError(f"state {state.index} ({state.operation}): the target must be an "
                             "object's stance frame (not a robot frame)")
    T = frame.pose_world
    x_axis = T.rotation[:, 0]
    p = T.translation_m
    return robot.stance_goal(float(p[0]), float(p[1]), float(np.arctan2(x_axis[1], x_axis[0])))


def _hand_and_point(robot: HumanoidRobot, state: SCTState) -> tuple[str, tuple[float, ...]]:
    ref = state.motion_ref
    hand = robot.spec.hand_of_link(ref.link) if ref is not None and ref.link else None
    if ref is None or hand is None:
        links = [h.link for _, h in robot.spec.hands]
        raise ExecutionError(f"state {state.index} ({state.operation}): the actuated frame must "
                             f"be a robot frame on a hand link ({', '.join(links)})")
    return hand, tuple(float(v) for v in ref.offset.translation_m)


def _target(state: SCTState) -> np.ndarray:
    frame = state.target.frame
    if frame is None or frame.pose_world is None:
        raise ExecutionError(f"state {state.index}: the target must be an object's frame")
    return np.asarray(frame.pose_world.translation_m, float)


def measured(robot: HumanoidRobot, state: SCTState) -> tuple[bool, float]:
    """Whether a state's transition holds in the simulation now, and its error [m]."""
    tol = state.transition.tolerance_m
    if state.operation == "walk_to":
        err = robot.stance_error(stance_of(robot, state))
        return (err.position_m <= tol and err.yaw_rad <= state.transition.angle_tolerance_rad,
                err.position_m)
    hand, point = _hand_and_point(robot, state)
    e = float(np.linalg.norm(robot.hand_position(hand, point) - _target(state)))  # type: ignore[arg-type]
    return e <= tol, e


def execute_humanoid_sct(sct: SCT, robot: HumanoidRobot, log: Any, *,
                         steered: frozenset[int] = frozenset(),
                         approve: Approver = auto_approve,
                         joystick: SimulatedJoystick | None = None,
                         max_time_s: float = 600.0) -> HumanoidRunResult:
    """Run every state of ``sct`` in order (see the module); ``steered``: the states the
    person steers (their walking goal); the others are supervised (plan, approve, walk)."""
    for s in sct.states:
        if s.operation not in HUMANOID_OPERATIONS:
            raise ExecutionError(f"state {s.index} ({s.grounded_action}): a humanoid executes "
                                 f"{', '.join(HUMANOID_OPERATIONS)}, not {s.operation!r}")
    facts = set(sct.initial_facts)
    res = HumanoidRunResult(False, False, [], 0.0, 0, 0)
    joystick = joystick or SimulatedJoystick()
    for state in sct.states:
        if robot.time_s > max_time_s:
            res.fault = f"max time {max_time_s:g} s reached"
            break
        log.write("state_entered", robot.time_s, index=state.index, block=state.block,
                  operation=state.operation, steered=state.index in steered)
        if state.operation == "walk_to":
            reason = (_walk_steered(robot, state, log, joystick, res)
                      if state.index in steered else _walk_supervised(robot, state, log,
                                                                       approve, res))
        else:
            reason = _reach(robot, state, log)
        ok, error = measured(robot, state) if not reason else (False, float("nan"))
        if ok:
            res.states += 1
            res.steered_states += int(state.index in steered and state.operation == "walk_to")
            for lit in state.block_effect:
                (facts.add if lit.positive else facts.discard)(lit.atom)
            log.write("state_done", robot.time_s, index=state.index, error_m=error)
            continue
        reason = reason or f"not reached: {1e3 * error:.0f} mm off (tolerance " \
                           f"{1e3 * state.transition.tolerance_m:.0f} mm)"
        res.failures.append({"state": state.index, "action": state.grounded_action,
                             "operation": state.operation, "reason": reason})
        res.fault = f"state {state.index} ({state.operation}) failed: {reason}"
        log.write("state_failed", robot.time_s, index=state.index, reason=reason)
        break
    res.final_facts = sorted(str(a) for a in facts)
    res.goal_satisfied = sct.goal is None or evaluate(sct.goal, frozenset(facts))
    res.success = res.fault is None and res.goal_satisfied
    res.sim_time_s = robot.time_s
    return res


def _plan_event(log: Any, robot: HumanoidRobot, plan: FootstepPlan, state: SCTState) -> None:
    log.write("footsteps_planned", robot.time_s, index=state.index, n_steps=plan.n_steps,
              reached=plan.reached, steps=[[s.foot, round(s.x_m, 4), round(s.y_m, 4),
                                            round(s.yaw_rad, 4)] for s in plan.steps])


def _walk_supervised(robot: HumanoidRobot, state: SCTState, log: Any, approve: Approver,
                     res: HumanoidRunResult) -> str:
    plan = robot.plan_steps(stance_of(robot, state), int(state.transition.threshold or 10))
    res.plans += 1
    _plan_event(log, robot, plan, state)
    if not plan.reached:
        return (f"no plan of at most {int(state.transition.threshold or 10)} steps reaches the "
                f"stance (the closest ends {plan.position_error_m:.2f} m off)")
    approved = approve(plan, state)
    log.write("footsteps_approved", robot.time_s, index=state.index, approved=approved,
              by="auto" if approve is auto_approve else "operator")
    if not approved:
        return "the operator rejected the footsteps"
    walked = robot.walk(plan)
    res.steps_walked += plan.n_steps
    log.write("walked", robot.time_s, index=state.index, fell=walked.fell,
              reason=walked.reason, final_error_m=walked.final_error_m)
    return f"the robot fell: {walked.reason}" if walked.fell else ""


def _walk_steered(robot: HumanoidRobot, state: SCTState, log: Any,
                  joystick: SimulatedJoystick, res: HumanoidRunResult) -> str:
    from costeer.humanoid.walking.replan import first_steps

    target = stance_of(robot, state)
    now = robot.stance()
    mid = 0.5 * (now.left.xy + now.right.xy)
    goal = np.array([mid[0], mid[1], 0.5 * (now.left.yaw_rad + now.right.yaw_rad)])
    want = np.array([*(0.5 * (target.left.xy + target.right.xy)),
                     0.5 * (target.left.yaw_rad + target.right.yaw_rad)])
    start = last = robot.time_s
    joystick.speed_mps = state.mapping.speed_mps
    while robot.time_s - start < state.transition.timeout_s:
        # the person has pushed the goal for as long as the last steps took to walk
        goal = joystick.steer(goal, want, max(robot.time_s - last, 1.0))
        last = robot.time_s
        log.write("goal_steered", robot.time_s, index=state.index, x_m=float(goal[0]),
                  y_m=float(goal[1]), yaw_rad=float(goal[2]))
        plan = robot.plan_steps(robot.stance_goal(*map(float, goal)),
                                int(state.transition.threshold or 10))
        res.plans += 1
        _plan_event(log, robot, plan, state)
        if plan.n_steps == 0:
            if np.allclose(goal, want):
                return ""
            continue
        last = plan.reached and plan.n_steps <= STEPS_PER_STEERED_PLAN
        chunk = plan if last else first_steps(plan, STEPS_PER_STEERED_PLAN)
        walked = robot.walk(chunk)
        res.steps_walked += chunk.n_steps
        log.write("walked", robot.time_s, index=state.index, fell=walked.fell,
                  reason=walked.reason, final_error_m=walked.final_error_m)
        if walked.fell:
            return f"the robot fell: {walked.reason}"
        if last and np.allclose(goal, want):
            return ""
    return f"timeout: not on the stance after {state.transition.timeout_s:g} s"


def _reach(robot: HumanoidRobot, state: SCTState, log: Any) -> str:
    hand, point = _hand_and_point(robot, state)
    target = _target(state)
    plan = robot.plan_reach(hand, target, point)  # type: ignore[arg-type]
    log.write("reach_planned", robot.time_s, index=state.index, hand=hand, ok=plan.ok,
              status=plan.status, solve_ms=plan.solve_ms, target_m=target.tolist())
    if not plan.ok:
        return f"no standing reach of the {hand} hand to the target ({plan.status})"
    done = robot.execute_reach(plan)
    log.write("reached", robot.time_s, index=state.index, fell=done.fell, reason=done.reason)
    return f"the robot fell: {done.reason}" if done.fell else ""


def physics_facts(sct: SCT, robot: HumanoidRobot) -> tuple[list[str], bool]:
    """The positive effects of every block whose last state still holds in the simulation
    now, and whether they agree with the effects the run applied."""
    held: set[Atom] = set()
    claimed: set[Atom] = set()
    for state in sct.states:
        positive = {lit.atom for lit in state.block_effect if lit.positive}
        if not positive:
            continue
        claimed |= positive
        if measured(robot, state)[0]:
            held |= positive
    return sorted(str(a) for a in held), held == claimed
