"""Load a world file (YAML) into a :class:`World`, with file:line:col in every error.

The format is ``spec/world-format.md`` (copied to ``docs/world-format.md``); pydantic models
check the shape, then the loader checks names: classes, ``relative_to`` targets, set robots,
and every object named in ``init`` and ``goal``.
"""

from __future__ import annotations

import gc
import re
from pathlib import Path
from typing import Any, ClassVar

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from costeer.errors import (
    CosteerError,
    InputError,
    SourceLocation,
    WorldError,
    format_choices,
    read_source,
)
from costeer.geometry import Pose
from costeer.world.facts import Atom, Formula, ParseError, atoms_of, parse_formula
from costeer.world.model import WORLD, Fingers, FrameSpec, Instance, World

__all__ = ["load_world", "parse_world"]

# What YAML's reader refuses (the C reader reports it without a usable position).
_CONTROL = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x84\x86-\x9f\ud800-\udfff\ufffe\uffff]")

Vec3 = tuple[float, float, float]
Vec4 = tuple[float, float, float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True,
                              allow_inf_nan=False)


class _FrameModel(_Strict):
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 | None = None
    quat: Vec4 | None = None
    relative_to: str | None = None
    link: str | None = None

    @model_validator(mode="after")
    def _one_rotation(self) -> _FrameModel:
        if self.rpy is not None and self.quat is not None:
            raise ValueError("give either rpy or quat, not both")
        if self.link is not None and self.relative_to is not None:
            raise ValueError("a frame is fixed either to a link or relative_to an instance")
        if self.quat is not None and sum(q * q for q in self.quat) < 1e-12:
            raise ValueError("quat has zero norm")
        return self

    def pose(self) -> Pose:
        if self.quat is not None:
            return Pose.from_xyz_quat(self.xyz, self.quat)
        return Pose.from_xyz_rpy(self.xyz, self.rpy or (0.0, 0.0, 0.0))


class _PoseModel(_FrameModel):
    xyz: Vec3


class _InstanceModel(_Strict):
    class_: str = Field(alias="class")
    robot: str | None = None
    pose: _PoseModel | None = None
    properties: dict[str, Any] = Field(default_factory=dict)
    frames: dict[str, _FrameModel] = Field(default_factory=dict)
    sets: dict[str, dict[str, dict[str, Any]]] = Field(default_factory=dict)


class _WorldModel(_Strict):
    classes: dict[str, str | None]
    instances: dict[str, _InstanceModel]
    init: list[str] = Field(default_factory=list)
    goal: str | None = None
    description: str | None = None
    meta: dict[str, Any] = Field(default_factory=dict)


class _Fingers(_Strict):
    fingers: tuple[float, ...]


# -- YAML with positions --------------------------------------------------------------------

Path_ = tuple[Any, ...]


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """The safe loader on libyaml's C parser, about ten times faster than PyYAML's own.

    Implicit tags are resolved once per distinct plain scalar: the safe loader has no path
    resolvers, so a scalar's tag depends on its text alone, and a world repeats its numbers.
    """

    _resolved: ClassVar[dict[tuple[Any, ...], str]] = {}

    def resolve(self, kind: type, value: Any, implicit: Any) -> str:
        if kind is not yaml.ScalarNode:
            return super().resolve(kind, value, implicit)  # type: ignore[no-any-return]
        key = (value, *implicit) if isinstance(implicit, tuple) else (value, implicit)
        tag = self._resolved.get(key)
        if tag is None:
            if len(self._resolved) > 100_000:
                self._resolved.clear()
            tag = self._resolved[key] = super().resolve(kind, value, implicit)
        return tag


_TAG = "tag:yaml.org,2002:"
MAX_DEPTH = 100
"""Deepest nesting of mappings and lists a world file (or another costeer YAML file: object
templates, robot specs) may have; they need fewer than 10."""
_DECIMAL = re.compile(r"[-+]?(0|[1-9][0-9]*)")


class _Builder:
    """Python values from a composed YAML node tree, faster than PyYAML's generic constructor.

    Plain strings and decimal numbers are built directly; every other scalar (octal, ``.inf``,
    timestamps, ...) goes to the safe constructor, so values are exactly what
    ``yaml.safe_load`` gives. Duplicate keys and recursive aliases are errors with a position.
    """

    def __init__(self) -> None:
        self._constructor = _Loader("")
        self._open: set[int] = set()

    def build(self, node: yaml.Node, depth: int = 0) -> Any:
        if isinstance(node, yaml.ScalarNode):
            return self._scalar(node)
        where = node.start_mark.line + 1, node.start_mark.column + 1
        if id(node) in self._open:
            raise _Located("a YAML alias refers to a value that contains it", *where)
        if depth >= MAX_DEPTH:
            raise _Located(f"nested deeper than {MAX_DEPTH} levels (the limit of a costeer "
                           "YAML file)", *where)
        self._open.add(id(node))
        try:
            if isinstance(node, yaml.SequenceNode):
                return [self.build(v, depth + 1) for v in node.value]
            out: dict[Any, Any] = {}
            for key_node, value_node in node.value:
                key = self.build(key_node, depth + 1)
                line, col = key_node.start_mark.line + 1, key_node.start_mark.column + 1
                try:
                    duplicate = key in out
                except TypeError:
                    raise _Located("a mapping key must be a plain value", line, col) from None
                if duplicate:
                    raise _Located(f"duplicate key {key!r}", line, col)
                out[key] = self.build(value_node, depth + 1)
            return out
        finally:
            self._open.discard(id(node))

    def _scalar(self, node: yaml.ScalarNode) -> Any:
        tag, value = node.tag, node.value
        if tag == _TAG + "str":
            return value
        if tag == _TAG + "float" and "_" not in value and ":" not in value:
            try:
                return float(value)
            except ValueError:
                pass  # .inf, .nan: the constructor's spelling
        elif tag == _TAG + "int" and _DECIMAL.fullmatch(value):
            return int(value)
        return self._constructor.construct_object(node, deep=True)


class Marks:
    """Line and column (1-based) of each value and key of a YAML document, by path.

    Looked up in the composed node tree along the path, each mapping indexed on first use:
    a valid file pays only for the positions it records (its facts'), not for all of them."""

    def __init__(self, root: yaml.Node | None = None):
        self._root = root
        self._builder = _Builder()
        self._index: dict[int, dict[Any, tuple[yaml.Node, yaml.Node]]] = {}

    def get(self, path: Path_) -> tuple[int, int]:
        """The position of ``path``, or of its closest ancestor that has one; (0, 0) if none.

        A path ending in ``"__key__"`` asks for the position of the last key itself."""
        node = self._root
        if node is None:
            return (0, 0)
        best = key_mark = _start(node)
        for step in path:
            if step == "__key__":
                return key_mark
            if isinstance(node, yaml.MappingNode):
                pair = self._pairs(node).get(step)
                if pair is None:
                    break
                key_mark, node = _start(pair[0]), pair[1]
            elif isinstance(node, yaml.SequenceNode) and isinstance(step, int) and \
                    0 <= step < len(node.value):
                node = node.value[step]
            else:
                break
            best = _start(node)
        return best

    def _pairs(self, node: yaml.MappingNode) -> dict[Any, tuple[yaml.Node, yaml.Node]]:
        pairs = self._index.get(id(node))
        if pairs is None:
            pairs = {}
            for key_node, value_node in node.value:
                if isinstance(key_node, yaml.ScalarNode):
                    pairs.setdefault(self._builder.build(key_node), (key_node, value_node))
            self._index[id(node)] = pairs
        return pairs


def _start(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


class _Located(Exception):
    def __init__(self, message: str, line: int, column: int):
        super().__init__(message)
        self.line, self.column = line, column


def _mark(marks: Marks, path: Path_) -> tuple[int, int]:
    return marks.get(path)


def load_yaml(text: str, source: str = "<string>",
              error: type[CosteerError] = InputError) -> tuple[Any, Marks]:
    """The Python values of a YAML text and the positions of its keys and values, by path.

    For costeer's other configuration files (robot specs, shaper channels, link schedules),
    so that their errors name a line and column as a world file's do; bad YAML raises
    ``error`` (bad input by default) at its place in ``source``.
    """
    try:
        node = yaml.compose(text, Loader=_Loader)
        return (_Builder().build(node) if node is not None else None), Marks(node)
    except yaml.MarkedYAMLError as exc:
        m = exc.problem_mark or exc.context_mark
        raise error(f"invalid YAML: {exc.problem or exc.context}",
                    SourceLocation.of(source, m.line + 1 if m else 0,
                                      m.column + 1 if m else 0)) from None
    except _Located as exc:
        raise error(str(exc), SourceLocation.of(source, exc.line, exc.column)) from None


def _position(text: str, offset: int) -> tuple[int, int]:
    """1-based line and column of a character offset."""
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


# -- loading -----------------------------------------------------------------------------------

def load_world(path: str | Path) -> World:
    """Read and validate a world file; every error names the file, line and column."""
    text = read_source(path, "world file", WorldError, form="YAML text")
    return parse_world(text, str(path))


def parse_world(text: str, source: str = "<string>") -> World:
    """Validate world-file text; ``source`` is the name used in error messages.

    The cyclic garbage collector is paused meanwhile: a large world allocates hundreds of
    thousands of small objects, none of them garbage, and the collector's passes over them
    took two thirds of the time.
    """
    paused = gc.isenabled()
    gc.disable()
    try:
        return _parse_world(text, source)
    finally:
        if paused:
            gc.enable()


def _parse_world(text: str, source: str) -> World:

    def fail(message: str, line: int = 0, column: int = 0) -> WorldError:
        return WorldError(message, SourceLocation.of(source, line, column))

    bad = _CONTROL.search(text)
    if bad is not None:
        raise fail(f"control character {bad.group()!r} (U+{ord(bad.group()):04X}) is not "
                   "allowed in a world file (YAML text: printable characters, tabs and "
                   "newlines)", *_position(text, bad.start()))
    try:
        node = yaml.compose(text, Loader=_Loader)
        marks = Marks(node)
        data = _Builder().build(node) if node is not None else None
    except yaml.MarkedYAMLError as exc:
        m = exc.problem_mark or exc.context_mark
        line, col = (m.line + 1, m.column + 1) if m else (0, 0)
        raise fail(f"invalid YAML: {exc.problem or exc.context}", line, col) from None
    except yaml.YAMLError as exc:  # the reader's errors carry an offset, not a mark
        offset = getattr(exc, "position", None)
        line, col = _position(text, offset) if isinstance(offset, int) else (0, 0)
        raise fail(f"invalid YAML: {getattr(exc, 'reason', None) or exc}", line, col) from None
    except _Located as exc:
        raise fail(str(exc), exc.line, exc.column) from None
    if not isinstance(data, dict):
        raise fail("a world file is a YAML mapping with keys classes, instances, init, goal", 1, 1)

    try:
        model = _WorldModel.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = tuple(x for x in err["loc"] if not (isinstance(x, str) and x.startswith("function")))
        loc = tuple("class" if x == "class_" else x for x in loc)
        line, col = _mark(marks, loc)
        key = ".".join(str(x) for x in loc) or "(top level)"
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            parent_model = _WorldModel if len(loc) == 1 else None
            valid = (
                sorted(k.alias or n for n, k in parent_model.model_fields.items())
                if parent_model else None
            )
            line, col = _mark(marks, (*loc, "__key__"))
            msg = f"unknown key {loc[-1]!r}" + (f"; valid keys: {', '.join(valid)}"
                                                if valid else "")
        elif err["type"] == "missing":
            msg = "missing required key"
        elif err["type"] == "finite_number":
            msg = _not_finite(err["input"])
        raise fail(f"{key}: {msg}", line, col) from None

    classes = dict(model.classes)
    for name, parent in classes.items():
        if not name.startswith("_"):
            raise fail(f"class name {name!r} must start with '_'",
                       *_mark(marks, ("classes", name, "__key__")))
        if parent is not None and parent not in classes:
            line, col = _mark(marks, ("classes", name))
            raise fail(f"class {name!r} has unknown parent {parent!r}; "
                       f"{format_choices(parent, classes, 'classes')}", line, col)
    for name in classes:
        seen: set[str] = set()
        cur: str | None = name
        while cur is not None:
            if cur in seen:
                line, col = _mark(marks, ("classes", name))
                raise fail(f"class hierarchy has a cycle through {name!r}", line, col)
            seen.add(cur)
            cur = classes[cur]

    names = set(model.instances)
    instances: dict[str, Instance] = {}
    for iname, im in model.instances.items():
        base = ("instances", iname)
        if im.class_ not in classes:
            line, col = _mark(marks, (*base, "class"))
            raise fail(f"instance {iname!r}: unknown class {im.class_!r}; "
                       f"{format_choices(im.class_, classes, 'classes')}", line, col)
        if iname == WORLD:
            line, col = _mark(marks, (*base, "__key__"))
            raise fail(f"{WORLD!r} is reserved for the world frame", line, col)
        frames: dict[str, FrameSpec] = {}
        for fname, fm in im.frames.items():
            _check_relative(fm, names, marks, (*base, "frames", fname), fail)
            frames[fname] = FrameSpec(fname, fm.pose(), fm.relative_to, fm.link)
        sets: dict[str, dict[str, dict[str, Any]]] = {}
        for sname, per_robot in im.sets.items():
            sets[sname] = {}
            for rname, entries in per_robot.items():
                spath = (*base, "sets", sname, rname)
                if rname not in names:
                    line, col = _mark(marks, (*spath, "__key__"))
                    raise fail(f"set {sname!r} of {iname!r} is for unknown instance {rname!r}; "
                               f"{format_choices(rname, names, 'instances')}", line, col)
                sets[sname][rname] = {
                    ename: _set_entry(ename, value, names, marks, (*spath, ename), fail)
                    for ename, value in entries.items()
                }
        _check_alternatives(iname, sets, marks, base, fail)
        pose = im.pose.pose() if im.pose is not None else None
        if im.pose is not None and im.pose.relative_to not in (None, WORLD):
            line, col = _mark(marks, (*base, "pose"))
            raise fail(f"instance {iname!r}: a pose is given in the world frame", line, col)
        robot_at = SourceLocation.of(source, *_mark(marks, (*base, "robot"))) \
            if im.robot is not None else None
        instances[iname] = Instance(
            name=iname, class_name=im.class_, pose=pose, robot=_robot_ref(im.robot, source),
            properties=im.properties, frames=frames, sets=sets, robot_at=robot_at,
        )

    init: set[Atom] = set()
    locations: dict[Atom, SourceLocation] = {}
    for i, text_fact in enumerate(model.init):
        formula = _parse_pddl(text_fact, marks, ("init", i), fail)
        if not isinstance(formula, Atom):
            line, col = _mark(marks, ("init", i))
            raise fail(f"init fact must be a single atom such as (free edan_arm), "
                       f"got {text_fact!r} (closed world: list only true facts)", line, col)
        _check_objects(formula, text_fact, names, marks, ("init", i), fail)
        init.add(formula)
        locations.setdefault(formula, SourceLocation.of(source, *_mark(marks, ("init", i))))

    goal = None
    if model.goal is not None:
        goal = _parse_pddl(model.goal, marks, ("goal",), fail)
        _check_objects(goal, model.goal, names, marks, ("goal",), fail)
        for atom in atoms_of(goal):
            locations.setdefault(atom, SourceLocation.of(source, *_mark(marks, ("goal",))))

    meta = dict(model.meta)
    if model.description:
        meta["description"] = model.description
    return World(classes=classes, instances=instances, init=frozenset(init), goal=goal,
                 source=source, meta=meta, fact_locations=locations)


def _robot_ref(ref: str | None, source: str) -> str | None:
    """A library robot name as given; a spec file's path made absolute (relative to the world
    file's folder). The robot layer checks that either exists."""
    if ref is None or not (ref.endswith((".yaml", ".yml")) or "/" in ref or "\\" in ref):
        return ref
    path = Path(ref)
    if not path.is_absolute() and not source.startswith("<"):
        path = Path(source).resolve().parent / path
    return str(path)


def _check_relative(fm: _FrameModel, names: set[str], marks: Marks, path: tuple[Any, ...],
                    fail: Any) -> None:
    if fm.relative_to is not None and fm.relative_to != WORLD and fm.relative_to not in names:
        line, col = _mark(marks, (*path, "relative_to"))
        raise fail(f"{'.'.join(map(str, path))}: relative_to names unknown instance "
                   f"{fm.relative_to!r}; {format_choices(fm.relative_to, names | {WORLD})}",
                   line, col)


def _not_finite(value: Any) -> str:
    return f"expected a finite number, got {value!r} (NaN and infinity are not positions)"


def _check_alternatives(iname: str, sets: dict[str, dict[str, dict[str, Any]]], marks: Marks,
                        base: tuple[Any, ...], fail: Any) -> None:
    """A set's ``alternatives`` entry names other sets of the same instance, each with an
    entry for the same robot that has every entry of the set (``costeer.sct.alternatives``)."""
    for sname, per_robot in sets.items():
        for rname, entries in per_robot.items():
            if "alternatives" not in entries:
                continue
            where = (*base, "sets", sname, rname, "alternatives")
            value = entries["alternatives"]
            key = ".".join(map(str, where))
            if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
                raise fail(f"{key}: expected a list of set names of {iname!r}, e.g. "
                           "[grasp_by_handle]", *_mark(marks, where))
            for alt in value:
                if alt == sname or alt not in sets:
                    raise fail(f"{key}: {alt!r} is not another set of {iname!r}; "
                               f"{format_choices(alt, set(sets) - {sname}, 'sets')}",
                               *_mark(marks, where))
                if rname not in sets[alt]:
                    raise fail(f"{key}: set {alt!r} of {iname!r} has no entry for {rname!r}",
                               *_mark(marks, where))
                missing = sorted(set(entries) - set(sets[alt][rname]) - {"alternatives"})
                if missing:
                    raise fail(f"{key}: set {alt!r} lacks entries of {sname!r} for {rname!r}: "
                               f"{', '.join(missing)}", *_mark(marks, where))


def _set_entry(name: str, value: Any, names: set[str], marks: Marks, path: tuple[Any, ...],
               fail: Any) -> Any:
    """A set entry is a frame (has xyz or link), fingers, or any other value."""
    if isinstance(value, dict) and ("xyz" in value or "link" in value):
        try:
            fm = _FrameModel.model_validate(value)
        except ValidationError as exc:
            err = exc.errors()[0]
            if err["type"] == "finite_number":
                where = (*path, *err["loc"])
                raise fail(f"{'.'.join(map(str, where))}: {_not_finite(err['input'])}",
                           *_mark(marks, where)) from None
            line, col = _mark(marks, path)
            raise fail(f"{'.'.join(map(str, path))}: not a valid frame: "
                       f"{err['msg']}", line, col) from None
        _check_relative(fm, names, marks, path, fail)
        return FrameSpec(name, fm.pose(), fm.relative_to, fm.link)
    if isinstance(value, dict) and "fingers" in value:
        try:
            return Fingers(_Fingers.model_validate(value).fingers)
        except ValidationError:
            line, col = _mark(marks, path)
            raise fail(f"{'.'.join(map(str, path))}: fingers must be a list of finite numbers, "
                       "e.g. {fingers: [0.04, 0.04]}", line, col) from None
    return value


_ATOM = re.compile(r"\(\s*([^\s();]+)((?:\s+[^\s();]+)*)\s*\)")
_NOT_A_PREDICATE = {"and", "or", "not", "imply", "exists", "forall", "when", "="}


def _parse_pddl(text: str, marks: Marks, path: tuple[Any, ...], fail: Any) -> Formula:
    simple = _ATOM.fullmatch(text.strip()) if isinstance(text, str) else None
    if simple is not None and simple.group(1).lower() not in _NOT_A_PREDICATE:
        return Atom(simple.group(1), tuple(simple.group(2).split()))  # what parse_formula gives
    try:
        return parse_formula(text)
    except ParseError as exc:
        line, col = _mark(marks, path)
        raise fail(f"{'.'.join(map(str, path))}: {exc}", line, col + _scalar_shift(text, exc.offset)
                   if col else col) from None


def _scalar_shift(text: str, offset: int) -> int:
    """Column shift of a character inside a one-line plain YAML scalar."""
    return offset if "\n" not in text[:offset] else 0


def _check_objects(formula: Formula, text: str, names: set[str], marks: Marks,
                   path: tuple[Any, ...], fail: Any) -> None:
    for atom in atoms_of(formula):
        for arg in atom.args:
            if arg.startswith("?"):
                raise fail(f"{'.'.join(map(str, path))}: variables such as {arg!r} are not "
                           "allowed in a world file", *_mark(marks, path))
            if arg not in names:
                line, col = _mark(marks, path)
                idx = text.find(arg)
                raise fail(f"{'.'.join(map(str, path))}: unknown object {arg!r} in "
                           f"{atom}; {format_choices(arg, names, 'instances')}",
                           line, col + _scalar_shift(text, idx) if col and idx >= 0 else col)
