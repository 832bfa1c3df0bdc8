"""Cross-checks of a loaded template: the link tree and every name a value refers to."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping
from typing import Any

from costeer.errors import format_choices
from costeer.objects.expr import Expr
from costeer.objects.model import Latch, Template
from costeer.objects.yamlpos import Located, Node

__all__ = ["check_template", "expressions"]


def expressions(value: Any) -> Iterator[Expr]:
    """Every :class:`Expr` inside a template value (dataclasses, tuples, mappings)."""
    if isinstance(value, Expr):
        yield value
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            yield from expressions(getattr(value, f.name))
    elif isinstance(value, tuple | list):
        for v in value:
            yield from expressions(v)
    elif isinstance(value, Mapping):
        for v in value.values():
            yield from expressions(v)


def _names_known(expr: Expr, known: set[str], what: str) -> None:
    for name in sorted(expr.names()):
        if name not in known:
            raise Located(f"{expr.key}: unknown name {name!r} in {expr.text!r}; "
                          f"{format_choices(name, known, what)}", expr.where)  # type: ignore[arg-type]


def check_template(t: Template, top: Mapping[str, Node]) -> None:
    """Refuse a template whose tree or references are broken (errors at the bad value)."""
    links = top["links"].mapping()
    seen: set[str] = set()
    joints: dict[str, str] = {}
    shapes: set[str] = set()
    for i, link in enumerate(t.links):
        node = links[link.name]
        if i == 0 and link.parent is not None:
            raise node.fail("the first link is the root: it has no parent", at_key=True)
        if i == 0:
            for key in ("xyz", "rpy", "frame"):
                if key in node.value:
                    raise node.value[key].fail("the root link is the instance's frame: it has "
                                               "no placement (place its shapes instead)",
                                               at_key=True)
        if i > 0 and link.parent is None:
            raise node.fail(f"only the first link ({t.links[0].name!r}) has no parent; "
                            "give this one a parent", at_key=True)
        if link.parent is not None and link.parent not in seen:
            raise node.value["parent"].fail(
                f"unknown parent {link.parent!r} (a parent is declared before its children); "
                f"{format_choices(link.parent, seen, 'links')}")
        if link.joint is not None:
            jnode = node.value["joint"]
            if link.joint.kind == "free" and i > 0:
                raise jnode.fail("only the root link may have a free joint")
            if link.joint.name in joints:
                raise jnode.value["name"].fail(f"joint name {link.joint.name!r} is used twice")
            joints[link.joint.name] = link.joint.kind
        for shape in link.shapes:
            if shape.name in shapes:
                raise node.value["shapes"].value[shape.name].fail(
                    f"shape name {shape.name!r} is used twice (names are unique per template)",
                    at_key=True)
            shapes.add(shape.name)
        seen.add(link.name)

    known = set(t.parameters)
    for name, expr in t.derived.items():
        if name in known:
            raise top["derived"].value[name].fail(f"{name!r} is already a parameter", at_key=True)
        _names_known(expr, known, "parameters and earlier derived values")
        known.add(name)
    frames = set(t.frames)
    for link in t.links:
        placements = [link.placement, *(s.placement for s in link.shapes)]
        for p in placements:
            if p.frame is not None and p.frame not in frames:
                raise links[link.name].value["frame"].fail(
                    f"unknown frame {p.frame!r}; {format_choices(p.frame, frames, 'frames')}")
    for name, frame in t.frames.items():
        if frame.placement.frame is not None:
            raise top["frames"].value[name].fail("a frame is given by xyz/rpy, not by a frame")

    hinged = {n for n, k in joints.items() if k != "free"}
    latches = {m.name for m in t.mechanisms if isinstance(m, Latch)}
    mnodes = top["mechanisms"].mapping() if "mechanisms" in top else {}
    for mech in t.mechanisms:
        refs = [mech.joint, mech.release] if isinstance(mech, Latch) else [mech.joint]
        for key, ref in zip(("joint", "release"), refs, strict=False):
            if ref not in hinged:
                raise mnodes[mech.name].value[key].fail(
                    f"unknown joint {ref!r}; {format_choices(ref, hinged, 'hinge/slide joints')}")
        if mech.name in hinged or mech.name in known:
            raise mnodes[mech.name].fail(f"{mech.name!r} names a joint or a parameter too",
                                         at_key=True)
    fnodes = top["facts"].mapping() if "facts" in top else {}
    for fact in t.facts:
        _names_known(fact.holds, known | hinged | latches,
                     "parameters, joints and latches")
        for state_key, state in (("if_true", fact.if_true), ("if_false", fact.if_false)):
            for j in state.joints:
                if j not in hinged:
                    raise fnodes[fact.predicate].value[state_key].fail(
                        f"unknown joint {j!r}; {format_choices(j, hinged, 'joints')}")
            for la in state.mechanisms:
                if la not in latches:
                    raise fnodes[fact.predicate].value[state_key].fail(
                        f"unknown latch {la!r}; {format_choices(la, latches, 'latches')}")
    for group, items in (("supports", t.supports), ("regions", t.regions)):
        for item in items:
            if item.link not in seen:
                raise top[group].value[item.name].value["link"].fail(
                    f"unknown link {item.link!r}; {format_choices(item.link, seen, 'links')}")
    for expr in expressions((t.links, t.frames, t.mechanisms, t.supports, t.regions,
                             [(f.if_true, f.if_false) for f in t.facts])):
        _names_known(expr, known, "parameters and derived values")
