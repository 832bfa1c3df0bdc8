"""Relax pose constraints step by step until a solution exists (DRC paper, Figure 9).

Each step widens every relaxable constraint (pose, position, orientation, gaze) by one more
position and angle step and solves again; the first step that succeeds is refined by
bisection between it and the previous one. The result says, per relaxed constraint, how much
tolerance was added and how far the solution actually is from the original request (the
paper's "2 cm and 3 degrees"). When even the last step fails, the conflicting constraints
are explained (:mod:`.explain`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Generic, TypeVar

from costeer.motion.constraints.base import Constraint
from costeer.motion.explain import Conflict, Solution, explain_infeasible, named

if TYPE_CHECKING:
    from costeer.motion.model import KinematicModel

__all__ = ["Relaxation", "RelaxationSchedule", "RelaxedResult", "solve_relaxed"]

S = TypeVar("S", bound=Solution)


@dataclass(frozen=True)
class RelaxationSchedule:
    """How fast and how far to relax."""

    position_step_m: float = 0.01
    angle_step_rad: float = math.radians(2.0)
    max_steps: int = 10
    refine: int = 3
    """Bisection rounds between the last failing and the first succeeding step."""


@dataclass(frozen=True)
class Relaxation:
    """How much one constraint was relaxed."""

    constraint: str
    added_position_m: float
    """Tolerance added to its position bounds [m]."""
    added_angle_rad: float
    """Tolerance added to its angle bound [rad]."""
    position_m: float
    """How far the solution is outside the original position bounds [m]."""
    angle_rad: float
    """How far the solution is outside the original angle bound [rad]."""


@dataclass(frozen=True, eq=False)
class RelaxedResult(Generic[S]):
    """The outcome of :func:`solve_relaxed` (``S``: what the solve returns)."""

    ok: bool
    result: S
    """The solver's result for the constraints actually solved (relaxed when ``steps > 0``)."""
    steps: float
    """Relaxation used, in schedule steps (0: the request held as stated; may be fractional)."""
    relaxations: tuple[Relaxation, ...]
    """Per relaxable constraint; empty when nothing was relaxed."""
    constraints: tuple[Constraint, ...]
    """The constraints solved, after relaxation."""
    conflict: Conflict | None = None
    """When not ok: which constraints are in conflict."""


def _relax(cs: Sequence[Constraint], steps: float, s: RelaxationSchedule) -> list[Constraint]:
    return [c.relaxed(steps * s.position_step_m, steps * s.angle_step_rad) if c.relaxable else c
            for c in cs]


def _amounts(model: KinematicModel, result: Solution, original: Sequence[Constraint], steps: float,
             s: RelaxationSchedule) -> tuple[Relaxation, ...]:
    out = []
    for c in original:
        if not c.relaxable:
            continue
        worst: dict[str, float] = {}
        for q in result.configurations(c.window_):
            for k, v in c.violations(model, q).items():
                worst[k] = max(worst.get(k, 0.0), v)
        out.append(Relaxation(c.label, steps * s.position_step_m, steps * s.angle_step_rad,
                              worst.get("position_m", 0.0), worst.get("angle_rad", 0.0)))
    return tuple(out)


def solve_relaxed(model: KinematicModel, solve: Callable[[Sequence[Constraint]], S],
                  constraints: Sequence[Constraint],
                  schedule: RelaxationSchedule = RelaxationSchedule(),
                  explain: bool = True) -> RelaxedResult[S]:
    """Solve ``constraints`` with ``solve``, relaxing the relaxable ones until it succeeds."""
    cs = named(constraints)
    result = solve(cs)
    if result.ok:
        return RelaxedResult(True, result, 0.0, (), tuple(cs))
    if not any(c.relaxable for c in cs):
        conflict = explain_infeasible(solve, cs) if explain else None
        return RelaxedResult(False, result, 0.0, (), tuple(cs), conflict)
    lo, found = 0.0, None
    for step in range(1, schedule.max_steps + 1):
        relaxed = _relax(cs, step, schedule)
        r = solve(relaxed)
        if r.ok:
            found = (float(step), r, relaxed)
            break
        lo = float(step)
    if found is None:
        conflict = explain_infeasible(solve, cs) if explain else None
        return RelaxedResult(False, result, 0.0, (), tuple(cs), conflict)
    hi, best, best_cs = found
    for _ in range(schedule.refine):
        mid = 0.5 * (lo + hi)
        relaxed = _relax(cs, mid, schedule)
        r = solve(relaxed)
        if r.ok:
            hi, best, best_cs = mid, r, relaxed
        else:
            lo = mid
    return RelaxedResult(True, best, hi, _amounts(model, best, cs, hi, schedule), tuple(best_cs))
