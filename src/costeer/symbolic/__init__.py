"""Symbolic planning: render PDDL from CATs and a world, plan with Fast Downward."""

from costeer.symbolic.fast_downward import DEFAULT_SEARCH
from costeer.symbolic.names import NameTable
from costeer.symbolic.pddl import PddlTask, render
from costeer.symbolic.plan import (
    GroundedAction,
    PlanResult,
    PlanTimings,
    explain_unreachable,
    plan,
)

__all__ = [
    "DEFAULT_SEARCH",
    "GroundedAction",
    "NameTable",
    "PddlTask",
    "PlanResult",
    "PlanTimings",
    "explain_unreachable",
    "plan",
    "render",
]
