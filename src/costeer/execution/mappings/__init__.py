"""Input mappings: from a normalised command to a displacement of the actuated frame.

One mapping per file; :func:`make_mapping` builds one from an SCT state's mapping kind.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from costeer.errors import ExecutionError, format_choices
from costeer.execution.command import Shaping
from costeer.execution.mappings.axis import Axis1D
from costeer.execution.mappings.base import Displacement, InputMapping, MappingContext, NoMotion
from costeer.execution.mappings.coupled import CoupledRotation
from costeer.execution.mappings.path import PathStartStop
from costeer.execution.mappings.translation import Translation3D

__all__ = [
    "MAPPING_KINDS",
    "Axis1D",
    "CoupledRotation",
    "Displacement",
    "InputMapping",
    "MappingContext",
    "NoMotion",
    "PathStartStop",
    "Translation3D",
    "make_mapping",
]

MAPPING_KINDS = ("axis_1d", "coupled_rotation", "none", "path_start_stop", "translation_3d")


def make_mapping(kind: str, axis: str | None = None, params: Mapping[str, Any] | None = None,
                 shaping: Shaping | None = None) -> InputMapping:
    """The mapping for an SCT state's ``MappingSpec`` (kind, axis, params).

    ``params`` may hold ``max_speed_m_s``, ``max_rate_rad_s``, ``deadband`` (overriding
    ``shaping``) and, for ``coupled_rotation``, ``rotation_axis`` (default: ``axis``, the
    target-frame axis to turn about) and ``input_axis`` (the target-frame direction the
    stick is pushed along to turn: ``-z``, i.e. down for an upright target, or ``x`` when
    turning about ``z``).
    """
    params = dict(params or {})
    base = shaping or Shaping()
    shaping = Shaping(
        deadband=float(params.get("deadband", base.deadband)),
        max_speed_m_s=float(params.get("max_speed_m_s", base.max_speed_m_s)),
        max_rate_rad_s=float(params.get("max_rate_rad_s", base.max_rate_rad_s)),
    )
    if kind == "translation_3d":
        return Translation3D(shaping)
    if kind == "axis_1d":
        return Axis1D(axis or "z", shaping)
    if kind == "path_start_stop":
        return PathStartStop(shaping)
    if kind == "none":
        return NoMotion(shaping)
    if kind == "coupled_rotation":
        rotation_axis = str(params.get("rotation_axis", axis or "x"))
        default_input = "x" if rotation_axis.lstrip("+-") == "z" else "-z"
        return CoupledRotation(str(params.get("input_axis", default_input)), rotation_axis,
                               shaping)
    if kind == "walk_goal":
        raise ExecutionError("a walk_to state needs a humanoid (a robot spec with "
                             "floating_base); this robot is an arm")
    raise ExecutionError(f"unknown input mapping {kind!r}; "
                         f"{format_choices(kind, MAPPING_KINDS, 'mappings')}")
