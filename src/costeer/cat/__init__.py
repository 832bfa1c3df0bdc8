"""The CAT language: parse CAT files into typed ASTs, tally effects, load libraries."""

from costeer.cat.ast import Block, CatAction, Operation, Parameter, Ref, Use, Value
from costeer.cat.library import CatLibrary, for_world, load_library, validate
from costeer.cat.load import load_cat, parse_cat
from costeer.cat.tally import tally

__all__ = [
    "Block",
    "CatAction",
    "CatLibrary",
    "Operation",
    "Parameter",
    "Ref",
    "Use",
    "Value",
    "for_world",
    "load_cat",
    "load_library",
    "parse_cat",
    "tally",
    "validate",
]
