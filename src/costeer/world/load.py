"""Load a world file (YAML) into a :class:`World`, with file:line:col in every error.

The format is ``spec/world-format.md`` (copied to ``docs/world-format.md``); pydantic models
check the shape, then the loader checks names: classes, ``relative_to`` targets, set robots,
and every object named in ``init`` and ``goal``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from costeer.errors import SourceLocation, WorldError, format_choices
from costeer.geometry import Pose
from costeer.world.facts import Atom, Formula, ParseError, atoms_of, parse_formula
from costeer.world.model import WORLD, Fingers, FrameSpec, Instance, World

__all__ = ["load_world", "parse_world"]

Vec3 = tuple[float, float, float]
Vec4 = tuple[float, float, float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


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

Marks = dict[tuple[Any, ...], tuple[int, int]]


def _to_python(node: yaml.Node, path: tuple[Any, ...], marks: Marks) -> Any:
    marks[path] = (node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, yaml.MappingNode):
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = yaml.safe_load(yaml.serialize(key_node)) if not isinstance(
                key_node, yaml.ScalarNode) else _scalar(key_node)
            marks[(*path, key, "__key__")] = (
                key_node.start_mark.line + 1, key_node.start_mark.column + 1)
            if key in out:
                line, col = key_node.start_mark.line + 1, key_node.start_mark.column + 1
                raise _Located(f"duplicate key {key!r}", line, col)
            out[key] = _to_python(value_node, (*path, key), marks)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_to_python(v, (*path, i), marks) for i, v in enumerate(node.value)]
    return _scalar(node)


def _scalar(node: yaml.Node) -> Any:
    constructor = yaml.SafeLoader.__new__(yaml.SafeLoader)
    yaml.SafeLoader.__init__(constructor, "")
    return constructor.construct_object(node)


class _Located(Exception):
    def __init__(self, message: str, line: int, column: int):
        super().__init__(message)
        self.line, self.column = line, column


def _mark(marks: Marks, path: tuple[Any, ...]) -> tuple[int, int]:
    while path and path not in marks:
        path = path[:-1]
    return marks.get(path, (0, 0))


# -- loading -----------------------------------------------------------------------------------

def load_world(path: str | Path) -> World:
    """Read and validate a world file; every error names the file, line and column."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise WorldError(f"cannot read world file: {exc.strerror or exc}",
                         SourceLocation.of(path)) from None
    return parse_world(text, str(path))


def parse_world(text: str, source: str = "<string>") -> World:
    """Validate world-file text; ``source`` is the name used in error messages."""

    def fail(message: str, line: int = 0, column: int = 0) -> WorldError:
        return WorldError(message, SourceLocation.of(source, line, column))

    marks: Marks = {}
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = _to_python(node, (), marks) if node is not None else None
    except yaml.MarkedYAMLError as exc:
        m = exc.problem_mark or exc.context_mark
        line, col = (m.line + 1, m.column + 1) if m else (0, 0)
        raise fail(f"invalid YAML: {exc.problem or exc.context}", line, col) from None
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
        raise fail(f"{key}: {msg}", line, col) from None

    classes = dict(model.classes)
    for name, parent in classes.items():
        line, col = _mark(marks, ("classes", name, "__key__"))
        if not name.startswith("_"):
            raise fail(f"class name {name!r} must start with '_'", line, col)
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
        pose = im.pose.pose() if im.pose is not None else None
        if im.pose is not None and im.pose.relative_to not in (None, WORLD):
            line, col = _mark(marks, (*base, "pose"))
            raise fail(f"instance {iname!r}: a pose is given in the world frame", line, col)
        instances[iname] = Instance(
            name=iname, class_name=im.class_, pose=pose, robot=im.robot,
            properties=im.properties, frames=frames, sets=sets,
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


def _check_relative(fm: _FrameModel, names: set[str], marks: Marks, path: tuple[Any, ...],
                    fail: Any) -> None:
    if fm.relative_to is not None and fm.relative_to != WORLD and fm.relative_to not in names:
        line, col = _mark(marks, (*path, "relative_to"))
        raise fail(f"{'.'.join(map(str, path))}: relative_to names unknown instance "
                   f"{fm.relative_to!r}; {format_choices(fm.relative_to, names | {WORLD})}",
                   line, col)


def _set_entry(name: str, value: Any, names: set[str], marks: Marks, path: tuple[Any, ...],
               fail: Any) -> Any:
    """A set entry is a frame (has xyz or link), fingers, or any other value."""
    if isinstance(value, dict) and ("xyz" in value or "link" in value):
        try:
            fm = _FrameModel.model_validate(value)
        except ValidationError as exc:
            line, col = _mark(marks, path)
            raise fail(f"{'.'.join(map(str, path))}: not a valid frame: "
                       f"{exc.errors()[0]['msg']}", line, col) from None
        _check_relative(fm, names, marks, path, fail)
        return FrameSpec(name, fm.pose(), fm.relative_to, fm.link)
    if isinstance(value, dict) and "fingers" in value:
        try:
            return Fingers(_Fingers.model_validate(value).fingers)
        except ValidationError:
            line, col = _mark(marks, path)
            raise fail(f"{'.'.join(map(str, path))}: fingers must be a list of numbers, "
                       "e.g. {fingers: [0.04, 0.04]}", line, col) from None
    return value


def _parse_pddl(text: str, marks: Marks, path: tuple[Any, ...], fail: Any) -> Formula:
    line, col = _mark(marks, path)
    try:
        return parse_formula(text)
    except ParseError as exc:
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
