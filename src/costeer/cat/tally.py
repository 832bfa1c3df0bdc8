"""The effect tally: the whole action's PDDL effect from its blocks' partial effects.

Walk the blocks from last to first and collect their literals; a literal is skipped when its
atom (negated or not) was already collected, so later blocks win (``docs/cat-format.md``).
"""

from __future__ import annotations

from collections.abc import Iterable

from costeer.cat.ast import Block
from costeer.world.facts import Atom, Literal

__all__ = ["tally"]


def tally(blocks: Iterable[Block]) -> tuple[Literal, ...]:
    """Total effect, in the order the literals were collected (last block first)."""
    seen: set[Atom] = set()
    out: list[Literal] = []
    for block in reversed(tuple(blocks)):
        for literal in block.effect:
            if literal.atom in seen:
                continue
            seen.add(literal.atom)
            out.append(literal)
    return tuple(out)
