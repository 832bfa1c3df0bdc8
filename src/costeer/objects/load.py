"""Read an object template (YAML) into a :class:`Template`, with file:line:col in every error.

The format is ``docs/object-templates.md``. Loading checks the shape of the file, the link
tree, the names that joints, mechanisms, facts and supports refer to, and that every
expression reads only parameters, derived values, and (in a fact's condition) joints and
latches. The values themselves are computed per instance by :func:`costeer.objects.resolve`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from costeer.errors import WorldError, format_choices, read_source
from costeer.objects.check import check_template
from costeer.objects.expr import Expr
from costeer.objects.model import (
    JOINT_KINDS,
    SHAPE_KINDS,
    SHAPE_ROLES,
    Detent,
    FactRule,
    Frame,
    Joint,
    Latch,
    Link,
    Parameter,
    Placement,
    Region,
    Shape,
    StartState,
    Support,
    Template,
)
from costeer.objects.yamlpos import Located, Node, parse_yaml

__all__ = ["load_template", "parse_template"]

_TOP = {"class", "description", "parameters", "derived", "colors", "links", "frames",
        "mechanisms", "facts", "supports", "regions", "symmetry", "features"}
_PLACEMENT = {"xyz", "rpy", "frame", "align"}


def load_template(path: str | Path) -> Template:
    """Read and check one template file."""
    path = Path(path)
    text = read_source(path, "object template", WorldError, form="YAML text")
    return parse_template(text, str(path), base_dir=path.parent)


def parse_template(text: str, source: str = "<string>", base_dir: Path | None = None
                   ) -> Template:
    """Check template text; ``source`` names it in errors, ``base_dir`` anchors mesh files."""
    try:
        root = parse_yaml(text, source)
        top = root.mapping(_TOP, {"class", "links"})
        template = _template(top, source, base_dir or Path("."))
        check_template(template, top)
    except Located as exc:
        raise WorldError(str(exc), exc.where) from None
    return template


def _num(node: Node, condition: bool = False) -> Expr:
    try:
        return Expr.of(node.value, node.where, node.key, condition)
    except WorldError as exc:
        raise Located(exc.message, node.where) from None


def _vec(node: Node, n: int) -> tuple[Expr, ...]:
    return tuple(_num(v) for v in node.items_list(n))


def _opt_num(m: dict[str, Node], key: str) -> Expr | None:
    return _num(m[key]) if key in m else None


def _placement(m: dict[str, Node]) -> Placement:
    if "frame" in m:
        for key in ("xyz", "rpy"):
            if key in m:
                raise m[key].fail("a placement is either a frame or xyz/rpy, not both",
                                  at_key=True)
        align = m["align"].text() if "align" in m else "full"
        if align not in ("full", "z"):
            raise m["align"].fail(f"align must be 'full' or 'z', got {align!r}")
        return Placement(frame=m["frame"].text(), align=align)  # type: ignore[arg-type]
    if "align" in m:
        raise m["align"].fail("align goes with frame", at_key=True)
    xyz = _vec(m["xyz"], 3) if "xyz" in m else (0.0, 0.0, 0.0)
    rpy = _vec(m["rpy"], 3) if "rpy" in m else (0.0, 0.0, 0.0)
    return Placement(xyz, rpy)  # type: ignore[arg-type]


def _template(top: Mapping[str, Node], source: str, base_dir: Path) -> Template:
    class_name = top["class"].text()
    if not class_name.startswith("_"):
        raise top["class"].fail(f"a class name starts with '_', got {class_name!r}")
    parameters = {}
    for name, node in (top["parameters"].items() if "parameters" in top else []):
        if isinstance(node.value, int | float) and not isinstance(node.value, bool):
            parameters[name] = Parameter(name, float(node.value),
                                         where=str(node.key_where or node.where))
            continue
        p = node.mapping({"default", "min", "max", "unit", "doc"}, {"default"})
        values = {}
        for key in ("default", "min", "max"):
            if key in p:
                v = p[key].value
                if isinstance(v, bool) or not isinstance(v, int | float):
                    raise p[key].fail(f"expected a number, got {v!r}")
                values[key] = float(v)
        if "min" in values and "max" in values and values["min"] > values["max"]:
            raise p["min"].fail(f"min {values['min']} is above max {values['max']}")
        if not values.get("min", -1e300) <= values["default"] <= values.get("max", 1e300):
            raise p["default"].fail(f"default {values['default']} is outside "
                                    f"[{values.get('min')}, {values.get('max')}]")
        parameters[name] = Parameter(name, values["default"], values.get("min"),
                                     values.get("max"), str(p["unit"].value) if "unit" in p
                                     else "", str(p["doc"].value) if "doc" in p else "",
                                     str(node.key_where or node.where))
    derived = {name: _num(node) for name, node in
               (top["derived"].items() if "derived" in top else [])}
    colors = {name: _rgba(node) for name, node in (top["colors"].items() if "colors" in top
                                                   else [])}
    links = tuple(_link(name, node, colors, base_dir) for name, node in top["links"].items())
    frames = {name: Frame(name, _placement(dict(node.mapping(_PLACEMENT))))
              for name, node in (top["frames"].items() if "frames" in top else [])}
    mechanisms = tuple(_mechanism(name, node) for name, node in
                       (top["mechanisms"].items() if "mechanisms" in top else []))
    facts = tuple(_fact(name, node) for name, node in
                  (top["facts"].items() if "facts" in top else []))
    supports = tuple(_support(name, node) for name, node in
                     (top["supports"].items() if "supports" in top else []))
    regions = tuple(_region(name, node) for name, node in
                    (top["regions"].items() if "regions" in top else []))
    return Template(
        class_name, source, str(top["description"].value) if "description" in top else "",
        parameters, derived, links, frames, mechanisms, facts, supports, regions,
        top["symmetry"].plain() if "symmetry" in top else {},
        top["features"].plain() if "features" in top else {})


def _rgba(node: Node) -> tuple[float, float, float, float]:
    values = node.items_list()
    if len(values) not in (3, 4) or not all(isinstance(v.value, int | float) for v in values):
        raise node.fail("a colour is [r, g, b] or [r, g, b, a] with values in 0..1")
    rgba = [float(v.value) for v in values] + [1.0] * (4 - len(values))
    return tuple(rgba)  # type: ignore[return-value]


def _link(name: str, node: Node, colors: dict[str, Any], base_dir: Path) -> Link:
    m = dict(node.mapping({"parent", "joint", "shapes", *_PLACEMENT}))
    parent = m["parent"].text() if "parent" in m else None
    joint = _joint(m["joint"]) if "joint" in m else None
    shapes = tuple(_shape(sname, snode, colors, base_dir) for sname, snode in
                   (m["shapes"].items() if "shapes" in m else []))
    return Link(name, parent, _placement(m), joint, shapes)


def _joint(node: Node) -> Joint:
    m = dict(node.mapping({"name", "type", "axis", "range", "stiffness", "preload",
                           "spring_ref", "damping", "armature", "stop_time_constant_s"},
                          {"name", "type"}))
    kind = m["type"].text()
    if kind not in JOINT_KINDS:
        raise m["type"].fail(f"unknown joint type {kind!r}; "
                             f"{format_choices(kind, JOINT_KINDS, 'types')}")
    if kind == "free" and set(m) - {"name", "type"}:
        extra = sorted(set(m) - {"name", "type"})[0]
        raise m[extra].fail("a free joint has no axis, range or spring", at_key=True)
    if "preload" in m and "spring_ref" in m:
        raise m["preload"].fail("give a spring's preload or its spring_ref, not both",
                                at_key=True)
    stiffness = _opt_num(m, "stiffness") or 0.0
    ref: Any = _opt_num(m, "spring_ref") or 0.0
    if "preload" in m:
        if "stiffness" not in m:
            raise m["preload"].fail("a preload needs a stiffness", at_key=True)
        pre = m["preload"]
        ref = Expr(f"({pre.value}) / ({m['stiffness'].value})", pre.where, pre.key)
    return Joint(m["name"].text(), kind,
                 _vec(m["axis"], 3) if "axis" in m else (0.0, 0.0, 1.0),  # type: ignore[arg-type]
                 _vec(m["range"], 2) if "range" in m else None,  # type: ignore[arg-type]
                 stiffness, ref, _opt_num(m, "damping") or 0.0, _opt_num(m, "armature") or 0.0,
                 _opt_num(m, "stop_time_constant_s"))


def _shape(name: str, node: Node, colors: dict[str, Any], base_dir: Path) -> Shape:
    m = dict(node.mapping({*SHAPE_KINDS, "scale", "role", "color", "mass_kg", "density_kg_m3",
                           "friction", "condim", *_PLACEMENT - {"frame", "align"}}))
    kinds = [k for k in SHAPE_KINDS if k in m]
    if len(kinds) != 1:
        raise node.fail(f"a shape has exactly one of {', '.join(SHAPE_KINDS)}")
    kind = kinds[0]
    size: tuple[Expr, ...] = ()
    mesh = None
    if kind == "mesh":
        mesh_path = (base_dir / m["mesh"].text()).resolve()
        if not mesh_path.is_file():
            raise m["mesh"].fail(f"no mesh file {m['mesh'].text()!r} beside the template")
        mesh = str(mesh_path)
    elif SHAPE_KINDS[kind] == 1 and not isinstance(m[kind].value, list):
        size = (_num(m[kind]),)
    else:
        size = _vec(m[kind], SHAPE_KINDS[kind])
    role = m["role"].text() if "role" in m else "solid"
    if role not in SHAPE_ROLES:
        raise m["role"].fail(f"unknown role {role!r}; {format_choices(role, SHAPE_ROLES, 'roles')}")
    rgba: Any = (0.7, 0.7, 0.7, 1.0)
    if "color" in m:
        c = m["color"]
        if isinstance(c.value, str):
            if c.value not in colors:
                raise c.fail(f"unknown colour {c.value!r}; "
                             f"{format_choices(c.value, colors, 'colours')}")
            rgba = colors[c.value]
        else:
            rgba = _rgba(c)
    friction = None
    if "friction" in m:
        f = m["friction"]
        friction = _vec(f, 3) if isinstance(f.value, list) else (_num(f), 0.005, 0.0001)
    condim = None
    if "condim" in m:
        condim = m["condim"].value
        if condim not in (1, 3, 4, 6):
            raise m["condim"].fail(f"condim is 1, 3, 4 or 6, got {condim!r}")
    return Shape(name, kind, size, _placement({k: v for k, v in m.items() if k in _PLACEMENT}),
                 role, rgba, _opt_num(m, "mass_kg"), _opt_num(m, "density_kg_m3"),
                 friction, condim, mesh,  # type: ignore[arg-type]
                 _vec(m["scale"], 3) if "scale" in m else (1.0, 1.0, 1.0))  # type: ignore[arg-type]


def _mechanism(name: str, node: Node) -> Latch | Detent:
    m = dict(node.mapping())
    if "type" not in m:
        raise node.fail("missing required key 'type' (latch or detent)")
    kind = m["type"].text()
    if kind == "latch":
        m = dict(node.mapping({"type", "joint", "release", "release_at", "rearm_below",
                               "arm_above", "catch_below"},
                              {"joint", "release", "release_at", "arm_above", "catch_below"}))
        return Latch(name, m["joint"].text(), m["release"].text(), _num(m["release_at"]),
                     _num(m["rearm_below"]) if "rearm_below" in m else _num(m["release_at"]),
                     _num(m["arm_above"]), _num(m["catch_below"]))
    if kind == "detent":
        m = dict(node.mapping({"type", "joint", "at", "width", "force"},
                              {"joint", "at", "width", "force"}))
        return Detent(name, m["joint"].text(), _num(m["at"]), _num(m["width"]), _num(m["force"]))
    raise m["type"].fail(f"unknown mechanism type {kind!r}; valid types: detent, latch")


def _start(node: Node | None) -> StartState:
    if node is None:
        return StartState()
    m = dict(node.mapping({"joints", "latched"}))
    joints = {k: _num(v) for k, v in (m["joints"].items() if "joints" in m else [])}
    latched = {}
    for k, v in (m["latched"].items() if "latched" in m else []):
        if not isinstance(v.value, bool):
            raise v.fail(f"expected true or false, got {v.value!r}")
        latched[k] = v.value
    return StartState(joints, latched)


def _fact(predicate: str, node: Node) -> FactRule:
    m = dict(node.mapping({"holds", "if_true", "if_false"}, {"holds"}))
    return FactRule(predicate, _num(m["holds"], condition=True), _start(m.get("if_true")),
                    _start(m.get("if_false")))


def _support(name: str, node: Node) -> Support:
    m = dict(node.mapping({"link", "x_m", "y_m", "z_m", "tolerance_m", "max_tilt_rad"},
                          {"link", "x_m", "y_m", "z_m"}))
    return Support(name, m["link"].text(), _vec(m["x_m"], 2), _vec(m["y_m"], 2),  # type: ignore[arg-type]
                   _num(m["z_m"]), _opt_num(m, "tolerance_m") or 0.01,
                   _opt_num(m, "max_tilt_rad"))


def _region(name: str, node: Node) -> Region:
    m = dict(node.mapping({"link", "min_m", "max_m"}, {"link", "min_m", "max_m"}))
    return Region(name, m["link"].text(), _vec(m["min_m"], 3), _vec(m["max_m"], 3))  # type: ignore[arg-type]
