"""Generate one linear SCT from a plan: one state per CAT operation, in order.

For each grounded CAT of the plan, every operation of every block is grounded against the
world (state) and built by its registered primitive. The last state of each block carries
the block's grounded effect.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from costeer.cat.ast import CatAction, Operation
from costeer.cat.library import CatLibrary
from costeer.errors import CatError, GroundingError
from costeer.sct.ground import Grounder, InstanceNode
from costeer.sct.model import SCT, FrameRef, SCTBlock, SCTState, Target
from costeer.sct.primitives import GroundedOperation, primitive
from costeer.world.facts import Formula, Literal
from costeer.world.model import Fingers, World
from costeer.world.state import WorldState

__all__ = ["generate"]


def generate(plan: Iterable[Any], library: CatLibrary, world: World,
             state: WorldState | None = None, goal: Formula | None = None) -> SCT:
    """Build the SCT of a plan (``GroundedAction``s with ``action`` and ``args``)."""
    state = state or WorldState.initial(world)
    steps = tuple(plan)
    states: list[SCTState] = []
    blocks: list[SCTBlock] = []
    for action_index, step in enumerate(steps):
        action = library.action(step.action)
        args = tuple(step.args)
        if len(args) != len(action.parameters):
            raise GroundingError(f"{step}: {action.name} takes {len(action.parameters)} "
                                 f"arguments, got {len(args)}")
        label = f"{action.name}({', '.join(args)})"
        using = {(inst, name): alt for inst, name, alt in getattr(step, "sets", ())}
        grounder = Grounder(world, state, action, args, label, using)
        var_binding = {p.variable: a for p, a in zip(action.parameters, args, strict=True)}
        for block in action.blocks:
            first = len(states)
            for n, op in enumerate(block.operations, start=1):
                where = f"{label}, block {block.name!r}, operation {n} ({op.type!r})"
                states.append(_state(len(states), action_index, action, args, block.name,
                                     op, grounder, dict(block.bindings), where))
            effect = tuple(Literal(lit.atom.substitute(var_binding), lit.positive)
                           for lit in block.effect)
            last = len(states) - 1
            states[last] = _with_effect(states[last], effect)
            blocks.append(SCTBlock(action_index, block.name, first, last, effect))
    return SCT(tuple(states), tuple(blocks), steps, frozenset(state.facts), goal)


def _with_effect(state: SCTState, effect: tuple[Literal, ...]) -> SCTState:
    from dataclasses import replace

    return replace(state, block_effect=effect)


def _state(index: int, action_index: int, action: CatAction, args: tuple[str, ...],
           block: str, op: Operation, grounder: Grounder, bindings: dict[str, Any],
           where: str) -> SCTState:
    prim = primitive_or_fail(op, where)
    motion = grounder.resolve(op.motion_ref, bindings, where)
    target_value = grounder.resolve(op.target, bindings, where)
    keywords = {k: grounder.resolve(v, bindings, where) for k, v in op.keywords.items()}

    robot: str | None = None
    motion_ref: FrameRef | None = None
    if isinstance(motion, FrameRef):
        motion_ref = motion
        if motion.link is not None:
            robot = motion.anchor
    elif isinstance(motion, InstanceNode):
        if not motion.instance.is_robot:
            raise CatError(f"{where}: the motion reference {motion.instance.name!r} is not a "
                           "robot; use a robot parameter or one of its frames", op.location)
        robot = motion.instance.name
    else:
        raise CatError(f"{where}: the motion reference must be a frame or a robot, got "
                       f"{motion!r}", op.location)
    if robot is None:
        robots = [grounder.binding[p.name].name for p in action.parameters
                  if grounder.binding[p.name].is_robot]
        if not robots:
            raise CatError(f"{where}: no robot among the action's arguments to execute it",
                           op.location)
        robot = robots[0]

    if isinstance(target_value, FrameRef):
        target = Target("frame", frame=target_value)
    elif isinstance(target_value, Fingers):
        target = Target("fingers", fingers=target_value.values)
    elif isinstance(target_value, InstanceNode):
        raise CatError(f"{where}: the target {target_value.instance.name!r} is an instance; "
                       "name one of its frames (e.g. .frames.NAME) or a set entry",
                       op.location)
    else:
        target = Target("value", value=target_value)

    grounded = GroundedOperation(op.type, robot, motion_ref, target, keywords, where,
                                 op.location, op.keyword_locations)
    mapping, constraint, transition = prim.build(grounded)
    return SCTState(index, action_index, action.name, args, block, op.type, robot, motion_ref,
                    target, mapping, constraint, transition, (), _plain(keywords), op.location)


def primitive_or_fail(op: Operation, where: str):  # type: ignore[no-untyped-def]
    try:
        return primitive(op.type)
    except CatError as exc:
        raise CatError(f"{where}: {exc.message}", op.location) from None


def _plain(value: Any) -> Any:
    """Keyword values for the record: frames by name, fingers as lists."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if isinstance(value, FrameRef):
        return value.name
    if isinstance(value, Fingers):
        return list(value.values)
    if isinstance(value, InstanceNode):
        return value.instance.name
    return value
