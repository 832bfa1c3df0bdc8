"""SCT exports: JSON (schema in ``docs/sct-schema.md``, with a loader for round trips),
Graphviz DOT and Mermaid text, plus one-line summaries for the CLI."""

from __future__ import annotations

import json
from typing import Any

from costeer.errors import InputError, SourceLocation
from costeer.geometry import Pose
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
from costeer.world.facts import Atom, Literal, Not, parse_formula

__all__ = ["SCHEMA", "constraint_text", "from_dict", "to_dict", "to_dot", "to_json",
           "to_mermaid", "transition_text"]

SCHEMA = "costeer.sct/1"


def _pose(p: Pose | None) -> dict[str, list[float]] | None:
    return None if p is None else p.to_dict()


def _frame(f: FrameRef | None) -> dict[str, Any] | None:
    if f is None:
        return None
    d = {"name": f.name, "anchor": f.anchor, "link": f.link, "offset": _pose(f.offset),
         "pose_world": _pose(f.pose_world)}
    return d | ({"holder": f.holder} if f.holder is not None else {})


def _target(t: Target) -> dict[str, Any]:
    if t.kind == "frame":
        return {"kind": "frame", "frame": _frame(t.frame)}
    if t.kind == "fingers":
        return {"kind": "fingers", "fingers": list(t.fingers or ())}
    return {"kind": "value", "value": t.value}


def state_to_dict(s: SCTState) -> dict[str, Any]:
    tr = s.transition
    return {
        "index": s.index, "action_index": s.action_index, "action": s.action,
        "args": list(s.args), "block": s.block, "operation": s.operation, "robot": s.robot,
        "motion_ref": _frame(s.motion_ref), "target": _target(s.target),
        "mapping": {"kind": s.mapping.kind, "axis": s.mapping.axis,
                    "speed_mps": s.mapping.speed_mps,
                    "angular_speed_radps": s.mapping.angular_speed_radps},
        "constraint": {"kind": s.constraint.kind, "axis": s.constraint.axis,
                       "params": dict(s.constraint.params)},
        "transition": {"kind": tr.kind, "tolerance_m": tr.tolerance_m,
                       "angle_tolerance_rad": tr.angle_tolerance_rad,
                       "threshold": tr.threshold, "axis": tr.axis,
                       "force": None if tr.force is None else
                       {"axis": tr.force.axis, "value_n": tr.force.value_n},
                       "timeout_s": tr.timeout_s},
        "block_effect": [str(lit) for lit in s.block_effect],
        "keywords": dict(s.keywords),
        "source": str(s.location) if s.location else None,
    }


def to_dict(sct: SCT) -> dict[str, Any]:
    """The JSON-ready form of an SCT (``docs/sct-schema.md``)."""
    return {
        "schema": SCHEMA,
        "plan": [{"action": p.action, "args": list(p.args)} for p in sct.plan],
        "goal": None if sct.goal is None else str(sct.goal),
        "initial_facts": sorted(str(a) for a in sct.initial_facts),
        "blocks": [{"action_index": b.action_index, "name": b.name, "first": b.first,
                    "last": b.last, "effect": [str(lit) for lit in b.effect]}
                   for b in sct.blocks],
        "states": [state_to_dict(s) for s in sct.states],
    }


def to_json(sct: SCT, indent: int | None = 2) -> str:
    return json.dumps(to_dict(sct), indent=indent)


# -- loading ----------------------------------------------------------------------------------

def _pose_from(d: dict[str, Any] | None) -> Pose | None:
    return None if d is None else Pose.from_xyz_quat(d["xyz"], d["quat_wxyz"])


def _frame_from(d: dict[str, Any] | None) -> FrameRef | None:
    if d is None:
        return None
    offset = _pose_from(d["offset"])
    assert offset is not None
    return FrameRef(d["name"], d["anchor"], offset, d.get("link"), _pose_from(d.get("pose_world")),
                    d.get("holder"))


def _literal(text: str) -> Literal:
    f = parse_formula(text)
    if isinstance(f, Atom):
        return Literal(f)
    if isinstance(f, Not) and isinstance(f.operand, Atom):
        return Literal(f.operand, False)
    raise ValueError(f"not a literal: {text}")


def _location(text: str | None) -> SourceLocation | None:
    if not text:
        return None
    parts = text.rsplit(":", 2)
    if len(parts) == 3 and parts[1].isdigit() and parts[2].isdigit():
        return SourceLocation(parts[0], int(parts[1]), int(parts[2]))
    return SourceLocation(text)


def from_dict(data: dict[str, Any]) -> SCT:
    """Rebuild an SCT from :func:`to_dict` output (a saved ``--sct`` file)."""
    from costeer.symbolic.plan import GroundedAction

    if data.get("schema") != SCHEMA:
        raise InputError(f"not a costeer SCT file: schema is {data.get('schema')!r}, "
                         f"expected {SCHEMA!r}")
    try:
        states = []
        for s in data["states"]:
            t, tr, c, m = s["target"], s["transition"], s["constraint"], s["mapping"]
            target = Target(t["kind"], frame=_frame_from(t.get("frame")),
                            fingers=tuple(t["fingers"]) if t.get("fingers") is not None
                            else None, value=t.get("value"))
            force = tr.get("force")
            states.append(SCTState(
                s["index"], s["action_index"], s["action"], tuple(s["args"]), s["block"],
                s["operation"], s["robot"], _frame_from(s["motion_ref"]), target,
                MappingSpec(m["kind"], m["axis"], m["speed_mps"], m["angular_speed_radps"]),
                ConstraintSpec(c["kind"], c["axis"], c["params"]),
                TransitionSpec(tr["kind"], tr["tolerance_m"], tr["angle_tolerance_rad"],
                               tr["threshold"], tr["axis"],
                               None if force is None else ForceCondition(force["axis"],
                                                                         force["value_n"]),
                               tr["timeout_s"]),
                tuple(_literal(x) for x in s["block_effect"]), s["keywords"],
                _location(s.get("source"))))
        blocks = tuple(SCTBlock(b["action_index"], b["name"], b["first"], b["last"],
                                tuple(_literal(x) for x in b["effect"]))
                       for b in data["blocks"])
        plan = tuple(GroundedAction(p["action"], tuple(p["args"]),
                                    tuple(tuple(x) for x in p.get("sets", ())))
                     for p in data["plan"])
        facts = frozenset(f for f in (parse_formula(x) for x in data["initial_facts"])
                          if isinstance(f, Atom))
        goal = parse_formula(data["goal"]) if data.get("goal") else None
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"malformed SCT file: {exc!r}") from None
    return SCT(tuple(states), blocks, plan, facts, goal)


# -- text and diagrams ------------------------------------------------------------------------

def constraint_text(c: ConstraintSpec) -> str:
    if c.kind == "none":
        return "-"
    params = ", ".join(f"{k}={v:g}" for k, v in c.params.items())
    return f"{c.kind}({c.axis}{', ' + params if params else ''})"


def transition_text(t: TransitionSpec) -> str:
    if t.force is not None:
        return f"force {t.force.axis} >= {t.force.value_n:g} N"
    if t.kind == "pose_reached":
        return f"pose within {t.tolerance_m * 1000:g} mm, {t.angle_tolerance_rad:g} rad"
    if t.kind == "position_reached":
        return f"position within {t.tolerance_m * 1000:g} mm"
    if t.kind == "displacement":
        return f"moved {t.threshold:g} m along {t.axis}"
    if t.kind == "angle_reached":
        return f"rotated {t.threshold:g} rad about {t.axis}"
    if t.kind == "stance_reached":
        return f"stance within {t.tolerance_m * 1000:g} mm, {t.angle_tolerance_rad:g} rad"
    return "fingers done"


def _label(s: SCTState) -> str:
    target = (s.target.frame.name if s.target.frame else
              str(list(s.target.fingers or ())) if s.target.kind == "fingers" else
              str(s.target.value))
    return f"{s.index}: {s.operation}\\n{target}\\n{constraint_text(s.constraint)}"


def to_dot(sct: SCT) -> str:
    """Graphviz DOT: one cluster per grounded CAT and block, forward edges with transitions."""
    lines = ["digraph sct {", "  rankdir=LR;", '  node [shape=box, fontsize=10];']
    for b in sct.blocks:
        step = sct.plan[b.action_index]
        lines.append(f'  subgraph cluster_{b.action_index}_{b.first} {{')
        eff = " ".join(str(x) for x in b.effect)
        lines.append(f'    label="{step}\\n@block.{b.name}{chr(92) + "n" + eff if eff else ""}";')
        for s in sct.states[b.first:b.last + 1]:
            lines.append(f'    s{s.index} [label="{_label(s)}"];')
        lines.append("  }")
    for s_from, s_to in zip(sct.states, sct.states[1:], strict=False):
        lines.append(f'  s{s_from.index} -> s{s_to.index} '
                     f'[label="{transition_text(s_from.transition)}"];')
    if sct.states:
        last = sct.states[-1]
        lines.append('  done [shape=doublecircle, label="goal"];')
        lines.append(f'  s{last.index} -> done [label="{transition_text(last.transition)}"];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def to_mermaid(sct: SCT) -> str:
    """Mermaid state diagram text (renders on GitHub and in most Markdown viewers)."""
    lines = ["stateDiagram-v2"]
    for s in sct.states:
        label = _label(s).replace("\\n", " / ").replace(":", " -")
        lines.append(f"    s{s.index} : {label}")
    if sct.states:
        lines.append("    [*] --> s0")
    for a, b in zip(sct.states, sct.states[1:], strict=False):
        lines.append(f"    s{a.index} --> s{b.index} : {transition_text(a.transition)}")
    if sct.states:
        lines.append(f"    s{sct.states[-1].index} --> [*]")
    return "\n".join(lines) + "\n"
