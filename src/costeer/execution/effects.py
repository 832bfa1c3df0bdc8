"""Verify what a press did: a mechanism's effect, measured, before the task goes on.

A block that ends on a force condition against an object (a button pressed until the wrist
feels the template's force) asserts facts about that object's own state (``(not (enclosed
lab_microwave))``). The force is the world file's; the real button may be stiffer (model
error), and then the latch holds and the door stays shut while the belief says it opened.
After such a block the executor asks the estimator (the :class:`~costeer.execution.recovery.
Recovery`'s ``estimate``: on the simulator the template's ``facts`` evaluated on the measured
joint state, e.g. ``enclosed: latch or door_hinge < 0.1``; on a robot, perception) whether
the effect holds, waiting up to :data:`EFFECT_WAIT_S` for the door to swing. If it does not,
it presses again, each time :data:`PRESS_STEP` of the nominal force harder (up to
:data:`PRESS_RETRIES` times), and if the effect still does not show, fails the state with
``effect_not_observed`` (recoverable), so recovery replans from the measured facts instead of
the run going on blind.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import replace

from costeer.sct.model import SCTBlock, SCTState
from costeer.world.facts import Atom, Literal

__all__ = ["EFFECT_POLL_S", "EFFECT_WAIT_S", "PRESS_RETRIES", "PRESS_STEP", "harder",
           "missing", "pressed_effect"]

EFFECT_WAIT_S = 0.6
"""How long a press's effect may take to show (a released door swings past 0.1 rad) [s]."""
EFFECT_POLL_S = 0.05
"""How often the estimate is read while waiting [s]."""
PRESS_RETRIES = 2
"""Presses after the first, when the effect did not show."""
PRESS_STEP = 0.25
"""Each press again asks for this fraction of the nominal force more (+25%, +50%): the
model error the wide benchmark gives a button's force is +-25%."""


def pressed_effect(state: SCTState, block: SCTBlock) -> tuple[Literal, ...]:
    """The literals to verify after ``block`` whose last state is ``state``: the facts about
    the pressed object alone (unary on the object that holds the force state's target,
    :attr:`~costeer.sct.model.FrameRef.owner`); empty when the block does not end on a force
    condition against an object."""
    frame = state.target.frame if state.target.kind == "frame" else None
    if state.transition.force is None or frame is None or frame.link is not None:
        return ()
    return tuple(lit for lit in block.effect if lit.atom.args == (frame.owner,))


def missing(literals: Iterable[Literal], facts: frozenset[Atom]) -> list[Literal]:
    """The literals that do not hold in ``facts``."""
    return [lit for lit in literals if (lit.atom in facts) != lit.positive]


def harder(state: SCTState, press: int) -> SCTState:
    """The force state again, asking ``press * PRESS_STEP`` of its force more."""
    force = state.transition.force
    assert force is not None
    scaled = replace(force, value_n=force.value_n * (1.0 + PRESS_STEP * press))
    return replace(state, transition=replace(state.transition, force=scaled))
