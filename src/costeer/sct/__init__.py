"""Shared Control Templates: the model, the primitives, the generator and exports."""

from costeer.sct.export import to_dict, to_dot, to_json, to_mermaid
from costeer.sct.generate import generate
from costeer.sct.model import (
    SCT,
    ConstraintSpec,
    ForceCondition,
    FrameRef,
    MappingSpec,
    SCTBlock,
    SCTState,
    Target,
    TransitionSpec,
)
from costeer.sct.primitives import GroundedOperation, Primitive, known_operations, register

__all__ = [
    "SCT",
    "ConstraintSpec",
    "ForceCondition",
    "FrameRef",
    "GroundedOperation",
    "MappingSpec",
    "Primitive",
    "SCTBlock",
    "SCTState",
    "Target",
    "TransitionSpec",
    "generate",
    "known_operations",
    "register",
    "to_dict",
    "to_dot",
    "to_json",
    "to_mermaid",
]
