"""Parameter resolution: a template plus one instance's properties -> an :class:`ObjectModel`.

Properties named like a parameter set it (a number within the parameter's ``min``/``max``);
other properties are the CATs' business and are left alone. Derived values are computed in
file order, then every expression of the template. The world file's frames of the instance
(in the instance's own coordinates) override the template's frames of the same name.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from costeer.errors import WorldError
from costeer.geometry import Pose
from costeer.objects.expr import Expr
from costeer.objects.model import FactRule, ObjectModel, Template
from costeer.world import Instance

__all__ = ["parameters_of", "resolve"]


_ENV: dict[tuple[Any, ...], tuple[Template, dict[str, float]]] = {}


def parameters_of(template: Template, instance: Instance, source: str = "") -> dict[str, float]:
    """The instance's parameter values (properties over defaults) and the derived values."""
    given = tuple(repr(instance.properties.get(n)) for n in template.parameters)
    hit = _ENV.get((id(template), given))
    if hit is not None and hit[0] is template:
        return dict(hit[1])
    values = _parameters(template, instance, source)
    if len(_ENV) > 512:
        _ENV.clear()
    _ENV[(id(template), given)] = (template, values)
    return dict(values)


def _parameters(template: Template, instance: Instance, source: str) -> dict[str, float]:
    where = f" in {source}" if source else ""
    values: dict[str, float] = {}
    for name, p in template.parameters.items():
        value: Any = instance.properties.get(name, p.default)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise WorldError(f"instance {instance.name!r}{where}: property {name!r} must be a "
                             f"number [{p.unit or 'no unit'}] (template {p.where}), got {value!r}")
        lo = -float("inf") if p.min is None else p.min
        hi = float("inf") if p.max is None else p.max
        if not lo <= float(value) <= hi:
            raise WorldError(
                f"instance {instance.name!r}{where}: property {name!r} = {value} is outside "
                f"[{p.min}, {p.max}] {p.unit} (template {p.where})".rstrip())
        values[name] = float(value)
    for name, expr in template.derived.items():
        values[name] = expr.value(values)
    return values


def _numbers(value: Any, env: Mapping[str, float]) -> Any:
    """``value`` with every (non-condition) expression replaced by its number."""
    if isinstance(value, Expr):
        return value if value.condition else value.value(env)
    if isinstance(value, FactRule):
        return dataclasses.replace(value, if_true=_numbers(value.if_true, env),
                                   if_false=_numbers(value.if_false, env))
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        changes = {f.name: _numbers(getattr(value, f.name), env)
                   for f in dataclasses.fields(value) if f.init}
        return dataclasses.replace(value, **changes)
    if isinstance(value, tuple):
        return tuple(_numbers(v, env) for v in value)
    if isinstance(value, Mapping):
        return {k: _numbers(v, env) for k, v in value.items()}
    return value


def _own_frames(instance: Instance) -> dict[str, Pose]:
    """The world file's frames of an instance given in its own coordinates."""
    return {name: spec.offset for name, spec in instance.frames.items()
            if spec.link is None and spec.relative_to in (None, instance.name)}


_CACHE: dict[tuple[Any, ...], tuple[Template, tuple[Any, ...]]] = {}
"""Resolved parts by (template, parameter values, own frames): identical mugs share them."""


def resolve(template: Template, instance: Instance, source: str = "") -> ObjectModel:
    """The object model of ``instance`` (its class uses ``template``); errors name the key."""
    env = parameters_of(template, instance, source)
    own = _own_frames(instance)
    key = (id(template), tuple(env.items()),
           tuple((n, p.as_matrix().tobytes()) for n, p in own.items()))
    hit = _CACHE.get(key)
    if hit is None or hit[0] is not template:
        if len(_CACHE) > 512:
            _CACHE.clear()
        hit = (template, _parts(template, instance, env, own))
        _CACHE[key] = hit
    elif instance.frames and any(f in instance.frames and f not in own
                                 for f in _placing_frames(hit[1][0])):
        _parts(template, instance, env, own)  # raises the error for this instance
    links, frames, mechanisms, facts, supports, regions = hit[1]
    return ObjectModel(instance.name, template, env, links, frames, mechanisms, facts,
                       supports, regions)


def _placing_frames(links: Any) -> set[str]:
    return {p.frame for link in links for p in (link.placement, *(s.placement for s in
                                                                   link.shapes))
            if p.frame is not None}


def _parts(template: Template, instance: Instance, env: dict[str, float],
           own: dict[str, Pose]) -> tuple[Any, ...]:
    links = _numbers(template.links, env)
    frames = {name: _numbers(f.placement, env).pose() for name, f in template.frames.items()}
    frames.update(own)
    for link in links:
        for shape in link.shapes:
            if any(v <= 0 for v in shape.size_m):
                raise WorldError(f"instance {instance.name!r}: shape {shape.name!r} of template "
                                 f"{template.source} has size {shape.size_m} (must be > 0) at "
                                 f"these parameters")
        for p in (link.placement, *(s.placement for s in link.shapes)):
            if p.frame is not None and p.frame in instance.frames and p.frame not in own:
                raise WorldError(
                    f"instance {instance.name!r}: frame {p.frame!r} places link {link.name!r}, "
                    "so the world file must give it in the instance's own coordinates "
                    "(no relative_to or link)")
        if link.joint is not None and link.joint.range is not None:
            lo, hi = link.joint.range
            if lo > hi:
                raise WorldError(f"instance {instance.name!r}: joint {link.joint.name!r} of "
                                 f"{template.source} has range [{lo}, {hi}] (lower > upper)")
    return (links, frames, _numbers(template.mechanisms, env), _numbers(template.facts, env),
            _numbers(template.supports, env), _numbers(template.regions, env))
