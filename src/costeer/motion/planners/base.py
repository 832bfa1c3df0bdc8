"""What a planner class is (DRC paper, section 4.2): a canonical request -> constraints.

A planner turns a request stated in a few words ("reach this hand pose") into the start
configuration, the nominal posture and a list of library constraints; the base class does
the rest: trajectory optimization, optional relaxation (Figure 9) and, on failure, the
explanation of the conflict. A later whole-body planner (footsteps, hands held, quasi-static
balance) is one more subclass whose ``constraints`` returns foot poses with time windows and a
:class:`~costeer.motion.constraints.QuasiStaticBalance`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Generic, Protocol, TypeVar

import numpy as np

from costeer.motion.constraints.base import Constraint
from costeer.motion.explain import Conflict
from costeer.motion.relaxation import Relaxation, RelaxationSchedule, solve_relaxed
from costeer.motion.trajectory import TrajectoryOptions, TrajectoryResult, solve_trajectory

if TYPE_CHECKING:
    from costeer.motion.model import KinematicModel

__all__ = ["MotionPlan", "PlanRequest", "Planner"]


class PlanRequest(Protocol):
    """What every planner's request has: the start configuration and, optionally, how long
    the motion takes (``duration_s``: None keeps the planner's options)."""

    @property
    def q_start(self) -> np.ndarray:
        ...

    @property
    def duration_s(self) -> float | None:
        ...


R = TypeVar("R", bound=PlanRequest)


@dataclass(frozen=True, eq=False)
class MotionPlan:
    """A planner's answer."""

    ok: bool
    planner: str
    trajectory: TrajectoryResult
    """The smooth trajectory (when not ok: the least-violating one found)."""
    constraints: tuple[Constraint, ...]
    """The constraints solved (after relaxation, when any)."""
    relaxations: tuple[Relaxation, ...] = ()
    conflict: Conflict | None = None

    @property
    def q_final(self) -> np.ndarray:
        return self.trajectory.q_final

    def summary(self) -> str:
        if not self.ok:
            return f"{self.planner}: no plan; {self.conflict or self.trajectory.status}"
        text = (f"{self.planner}: ok, {len(self.trajectory.times_s)} knots over "
                f"{self.trajectory.times_s[-1]:.2f} s")
        for r in self.relaxations:
            text += (f"; relaxed {r.constraint!r} by {100 * r.position_m:.1f} cm, "
                     f"{np.degrees(r.angle_rad):.1f} deg")
        return text


class Planner(ABC, Generic[R]):
    """Base of the planner classes, for requests of type ``R``; subclasses implement
    :meth:`constraints`."""

    name = "planner"

    def __init__(self, model: KinematicModel, options: TrajectoryOptions | None = None,
                 relax: RelaxationSchedule | None = None):
        self.model = model
        self.options = options or TrajectoryOptions()
        self.relax = relax
        """When set, relax pose constraints until a plan exists (None: never relax)."""

    @abstractmethod
    def constraints(self, request: R) -> Sequence[Constraint]:
        """The library constraints that state the request."""

    def start(self, request: R) -> np.ndarray:
        return self.model.clip(request.q_start)

    def nominal(self, request: R) -> np.ndarray:
        """The posture every knot stays close to; the start by default."""
        return self.start(request)

    def trajectory_options(self, request: R) -> TrajectoryOptions:
        duration = request.duration_s
        return self.options if duration is None else replace(self.options, duration_s=duration)

    def plan(self, request: R) -> MotionPlan:
        """Solve the request; relax and explain as configured."""
        start, nominal = self.start(request), self.nominal(request)
        options = self.trajectory_options(request)

        def solve(cs: Sequence[Constraint]) -> TrajectoryResult:
            return solve_trajectory(self.model, cs, start, options=options, nominal_q=nominal)

        cs = list(self.constraints(request))
        if self.relax is None:
            result = solve(cs)
            conflict = None
            if not result.ok:
                from costeer.motion.explain import explain_infeasible

                conflict = explain_infeasible(solve, cs)
            return MotionPlan(result.ok, self.name, result, tuple(cs), (), conflict)
        r = solve_relaxed(self.model, solve, cs, self.relax)
        return MotionPlan(r.ok, self.name, r.result, r.constraints, r.relaxations, r.conflict)
