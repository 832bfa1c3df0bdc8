"""The world model (ODB): classes, instances, frames, sets, facts; and the world state."""

from costeer.world.facts import (
    And,
    Atom,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    atoms_of,
    evaluate,
    literals_of_effect,
    parse_formula,
)
from costeer.world.load import load_world, parse_world
from costeer.world.model import WORLD, Fingers, FrameSpec, Instance, World
from costeer.world.state import WorldState, frame_in_world

__all__ = [
    "WORLD",
    "And",
    "Atom",
    "Fingers",
    "Formula",
    "FrameSpec",
    "Imply",
    "Instance",
    "Literal",
    "Not",
    "Or",
    "World",
    "WorldState",
    "atoms_of",
    "evaluate",
    "frame_in_world",
    "literals_of_effect",
    "load_world",
    "parse_formula",
    "parse_world",
]
