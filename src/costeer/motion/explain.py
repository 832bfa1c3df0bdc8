"""Say which constraints are in conflict when a request has no solution.

A deletion filter over the request's constraints: drop one constraint at a time and keep it
dropped when the rest is still infeasible. What remains is a minimal conflicting set (minimal
for the local solver with its restarts: a local method cannot prove infeasibility, so the
explanation is what the solver could not satisfy together). The robot's joint limits always
take part. The violations reported are those of the least-violating configuration found for
the conflicting set: how far the request is from being met.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from costeer.motion.constraints.base import Constraint
from costeer.motion.program import Violations, labels

__all__ = ["Conflict", "Solution", "Solve", "explain_infeasible", "named"]


class Solution(Protocol):
    """What a solve returns (an :class:`~costeer.motion.IkResult` or a
    :class:`~costeer.motion.TrajectoryResult`): whether every constraint holds, the
    violations per constraint, and the configurations a time window covers."""

    @property
    def ok(self) -> bool:
        ...

    @property
    def violations(self) -> Violations:
        ...

    def configurations(self, window: tuple[float, float] | None = None) -> list[np.ndarray]:
        ...


Solve = Callable[[Sequence[Constraint]], Solution]
"""A solver bound to a model: constraints -> a :class:`Solution`."""


@dataclass(frozen=True)
class Conflict:
    """A minimal set of constraints that cannot hold together (with the joint limits)."""

    constraints: tuple[str, ...]
    """Labels of the conflicting constraints; empty when the request is in fact feasible."""
    violations: Violations
    """Their violations at the least-violating configuration found."""
    message: str

    def __str__(self) -> str:
        return self.message


def named(constraints: Sequence[Constraint]) -> list[Constraint]:
    """Copies with unique names (their labels), so results can be matched across subsets."""
    out = []
    for label, c in zip(labels(constraints), constraints, strict=True):
        out.append(c if getattr(c, "name", None) == label else c.with_name(label))
    return out


def _summary(violations: Violations, names: Sequence[str]) -> str:
    parts = []
    for n in names:
        bad = {k: v for k, v in violations.get(n, {}).items() if v > 0}
        if bad:
            parts.append(f"{n}: " + ", ".join(f"{k}={v:.3g}" for k, v in sorted(bad.items())))
    return "; ".join(parts)


def explain_infeasible(solve: Solve, constraints: Sequence[Constraint]) -> Conflict:
    """A minimal conflicting subset of ``constraints`` (deletion filter), with a message."""
    cs = named(constraints)
    result = solve(cs)
    if result.ok:
        return Conflict((), result.violations, "no conflict: the constraints hold together")
    keep = list(cs)
    for c in list(cs):
        trial = [k for k in keep if k is not c]
        r = solve(trial)
        if not r.ok:
            keep, result = trial, r
    names = tuple(c.label for c in keep)
    kinds = ", ".join(f"{c.label!r} ({c.kind})" for c in keep)
    if not keep:
        message = "the joint limits alone cannot be met (check the start configuration)"
    elif len(keep) == 1:
        message = f"{kinds} cannot be met within the robot's joint limits"
    else:
        message = f"constraints in conflict: {kinds}, with the robot's joint limits"
    detail = _summary(result.violations, names)
    if detail:
        message += f"; closest found: {detail}"
    return Conflict(names, result.violations, message)
