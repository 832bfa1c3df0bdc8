"""Resolve CAT references against the world for one grounded action.

``micro.frames.button_contact`` becomes a :class:`FrameRef` that moves with the microwave,
``rmset.open_hand`` a finger configuration, ``micro.open_button_force`` a number. A missing
name is a :class:`GroundingError` naming the action, block and operation, the missing name
and the names that do exist there.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from costeer.cat.ast import CatAction, Ref
from costeer.errors import GroundingError, SourceLocation, format_choices
from costeer.sct.model import FrameRef
from costeer.world.model import WORLD, FrameSpec, Instance, World
from costeer.world.state import WorldState, frame_in_world

__all__ = ["Grounder", "InstanceNode"]


@dataclass(frozen=True)
class InstanceNode:
    """A reference that stopped at an instance (``rob``, ``micro``)."""

    instance: Instance


@dataclass(frozen=True)
class _Frames:
    instance: Instance


@dataclass(frozen=True)
class _Sets:
    instance: Instance


@dataclass(frozen=True)
class _SetName:
    instance: Instance
    set_name: str


@dataclass(frozen=True)
class _SetScope:
    owner: Instance
    set_name: str
    robot: Instance
    entries: Mapping[str, Any]


class Grounder:
    """Resolves references of one action under a binding of its parameters to instances."""

    def __init__(self, world: World, state: WorldState, action: CatAction,
                 args: tuple[str, ...], where: str,
                 sets: Mapping[tuple[str, str], str] | None = None):
        self.world, self.state, self.action, self.where = world, state, action, where
        self.sets = dict(sets or {})
        """(instance, set) -> the alternative set used in its place (a grounding's ``sets``)."""
        self.binding: dict[str, Instance] = {}
        for param, arg in zip(action.parameters, args, strict=True):
            self.binding[param.name] = world.instance(arg)
        self.aliases: dict[str, _SetScope] = {}
        for use in action.uses:
            node = self._walk(use.ref, {}, f"{where}, 'use {use.ref} as {use.alias}'")
            if not isinstance(node, _SetScope):
                raise GroundingError(f"{where}: 'use {use.ref}' must name an object-robot set "
                                     "such as micro.sets.open[rob]", use.location)
            self.aliases[use.alias] = node

    # -- public ---------------------------------------------------------------------------
    def resolve(self, value: Any, bindings: Mapping[str, Any], where: str) -> Any:
        """Resolve a CAT value: refs become FrameRef / Fingers / InstanceNode / plain values."""
        if isinstance(value, Ref):
            return self._finish(self._walk(value, bindings, where), value, where)
        if isinstance(value, tuple):
            return tuple(self.resolve(v, bindings, where) for v in value)
        if isinstance(value, Mapping):
            return {k: self.resolve(v, bindings, where) for k, v in value.items()}
        return value

    # -- walking --------------------------------------------------------------------------
    def _missing(self, where: str, ref: Ref, name: str, valid: Any, what: str,
                 plural: str) -> GroundingError:
        """``no WHAT 'name'; valid PLURAL: ...`` (``what`` reads before the name)."""
        return GroundingError(f"{where}: cannot ground {str(ref)!r}: no {what} {name!r}; "
                              f"{format_choices(name, valid, plural)}", ref.location)

    def _walk(self, ref: Ref, bindings: Mapping[str, Any], where: str) -> Any:
        if ref.root in self.binding:
            node: Any = InstanceNode(self.binding[ref.root])
        elif ref.root in self.aliases:
            node = self.aliases[ref.root]
        elif ref.root in bindings and not ref.path:
            return self.resolve(bindings[ref.root], bindings, where)
        else:
            valid = set(self.binding) | set(self.aliases) | set(bindings)
            raise self._missing(where, ref, ref.root, valid, "name", "names")
        for kind, name in ref.path:
            node = self._step(node, kind, name, ref, where)
        return node

    def _step(self, node: Any, kind: str, name: str, ref: Ref, where: str) -> Any:
        if isinstance(node, InstanceNode) and kind == "attr":
            inst = node.instance
            if name == "frames":
                return _Frames(inst)
            if name == "sets":
                return _Sets(inst)
            if name in inst.properties:
                return inst.properties[name]
            if name == "name":
                return inst.name
            valid = {"frames", "sets", "name", *inst.properties}
            raise self._missing(where, ref, name, valid, f"property of {inst.name!r} named",
                                "attributes")
        if isinstance(node, _Frames) and kind == "attr":
            if name not in node.instance.frames:
                raise self._missing(where, ref, name, node.instance.frames,
                                    f"frame of {node.instance.name!r} named", "frames")
            return (node.instance, node.instance.frames[name], None, None)
        if isinstance(node, _Sets) and kind == "attr":
            if name not in node.instance.sets:
                raise self._missing(where, ref, name, node.instance.sets,
                                    f"set of {node.instance.name!r} named", "sets")
            return _SetName(node.instance, name)
        if isinstance(node, _SetName) and kind == "index":
            if name not in self.binding:
                raise self._missing(where, ref, name, self.binding, "parameter named",
                                    "parameters")
            robot = self.binding[name]
            set_name = self.sets.get((node.instance.name, node.set_name), node.set_name)
            per_robot = node.instance.sets.get(set_name, {})
            if robot.name not in per_robot:
                raise GroundingError(
                    f"{where}: cannot ground {str(ref)!r}: set {set_name!r} of "
                    f"{node.instance.name!r} has no entry for {robot.name!r}; it has entries "
                    f"for: {', '.join(sorted(per_robot)) or 'nobody'}", ref.location)
            return _SetScope(node.instance, set_name, robot, per_robot[robot.name])
        if isinstance(node, _SetScope) and kind == "attr":
            if name not in node.entries:
                raise self._missing(where, ref, name, node.entries,
                                    f"entry of set {node.set_name!r} of {node.owner.name!r} "
                                    f"for {node.robot.name!r} named", "entries")
            entry = node.entries[name]
            if isinstance(entry, FrameSpec):
                return (node.owner, entry, node.robot, f"{node.set_name}/{node.robot.name}")
            return entry
        if isinstance(node, Mapping) and kind == "attr":
            if name not in node:
                raise self._missing(where, ref, name, node, "key", "keys")
            return node[name]
        raise GroundingError(f"{where}: cannot ground {str(ref)!r}: "
                             f"'{'.' if kind == 'attr' else '['}{name}' does not apply here",
                             ref.location)

    def _finish(self, node: Any, ref: Ref, where: str) -> Any:
        if isinstance(node, tuple) and len(node) == 4 and isinstance(node[1], FrameSpec):
            return self.frame_ref(*node, ref.location)
        if isinstance(node, _Frames | _Sets | _SetName | _SetScope):
            raise GroundingError(f"{where}: {str(ref)!r} names a group, not a frame or value; "
                                 "continue the reference (e.g. .frames.NAME or .ENTRY)",
                                 ref.location)
        return node

    def frame_ref(self, holder: Instance, spec: FrameSpec, set_robot: Instance | None,
                  scope: str | None, location: SourceLocation | None = None) -> FrameRef:
        name = f"{holder.name}/{scope + '/' if scope else ''}{spec.name}"
        if spec.link is not None:
            robot = set_robot or holder
            if not robot.is_robot:
                raise GroundingError(f"{self.where}: frame {name!r} is fixed to link "
                                     f"{spec.link!r} but {robot.name!r} is not a robot",
                                     location)
            return FrameRef(name, robot.name, spec.offset, link=spec.link)
        anchor = spec.relative_to or holder.name
        pose = frame_in_world(self.world, holder, spec, self.state.poses)
        return FrameRef(name, WORLD if anchor == WORLD else anchor, spec.offset,
                        pose_world=pose,
                        holder=holder.name if anchor != holder.name else None)
