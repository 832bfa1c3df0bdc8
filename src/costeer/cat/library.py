"""A CAT library (a folder of ``*.cat`` files) and its checks against a world.

``validate`` needs the world's classes and the registered operation types (name -> accepted
keywords); the registry belongs to :mod:`costeer.sct`, so it is passed in, keeping this
layer below the SCT layer.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from costeer.cat.ast import CatAction, Ref
from costeer.cat.load import load_cat
from costeer.errors import CatError, SourceLocation, format_choices
from costeer.world.facts import atoms_of
from costeer.world.model import World

__all__ = ["CatLibrary", "for_world", "load_library", "validate"]


@dataclass(frozen=True)
class CatLibrary:
    """The actions of a library by name, in a stable (sorted) order."""

    actions: Mapping[str, CatAction]
    source: str = "<memory>"

    def __post_init__(self) -> None:
        object.__setattr__(self, "actions", MappingProxyType(dict(sorted(self.actions.items()))))

    @classmethod
    def of(cls, actions: Iterable[CatAction], source: str = "<memory>") -> CatLibrary:
        out: dict[str, CatAction] = {}
        for a in actions:
            if a.name in out:
                raise CatError(f"action {a.name!r} is defined twice (also in "
                               f"{out[a.name].source})", SourceLocation.of(a.source))
            out[a.name] = a
        return cls(out, source)

    def action(self, name: str) -> CatAction:
        try:
            return self.actions[name]
        except KeyError:
            raise CatError(f"unknown action {name!r}; "
                           f"{format_choices(name, self.actions, 'actions')}") from None

    def predicates(self) -> dict[str, int]:
        """Every predicate the library mentions, with its arity."""
        out: dict[str, int] = {}
        for action in self.actions.values():
            for atom in atoms_of(action.precondition):
                out.setdefault(atom.predicate, len(atom.args))
            for block in action.blocks:
                for lit in block.effect:
                    out.setdefault(lit.atom.predicate, len(lit.atom.args))
        return out


def load_library(folder: str | Path) -> CatLibrary:
    """Load every ``*.cat`` under a folder (recursively); names must be unique."""
    folder = Path(folder)
    try:
        if not folder.is_dir():
            raise CatError("CAT library folder does not exist or is not a folder",
                           SourceLocation.of(folder))
        files = sorted(folder.rglob("*.cat"))
    except (OSError, ValueError) as exc:  # an unreadable subfolder, a NUL in the name
        raise CatError(f"cannot read the CAT library folder: {exc}",
                       SourceLocation.of(folder)) from None
    if not files:
        raise CatError("no *.cat files in the CAT library folder", SourceLocation.of(folder))
    return CatLibrary.of((load_cat(f) for f in files), str(folder))


def for_world(library: CatLibrary, world: World) -> tuple[CatLibrary, list[str]]:
    """The actions that apply to a world, and a note for each one left out.

    An action belongs to the object class that starts its name (``_bottle.pour`` to
    ``_bottle``, as in the CAT format). A shared library serves worlds without bottles: an
    action whose own class the world does not declare is left out (a warning, since it may be a
    typo). So is an action whose robot (the parameter its operations move: the root of their
    motion references) has a class the world does not declare: the library serves worlds with
    an arm (``_manipulator``) and with a humanoid (``_humanoid``). An unknown type of any other
    parameter stays an error of :func:`validate`.
    """
    kept: dict[str, CatAction] = {}
    notes: list[str] = []
    for name, action in library.actions.items():
        owner = name.split(".", 1)[0] if "." in name else None
        missing = [owner] if owner and owner.startswith("_") and owner not in world.classes \
            else [t for t in _robot_types(action) if t not in world.classes]
        if missing:
            notes.append(f"{action.source}: action {name!r} is not used: the world "
                         f"{world.source} has no class {missing[0]!r}")
            continue
        kept[name] = action
    return CatLibrary(kept, library.source), notes


def _robot_types(action: CatAction) -> list[str]:
    """The classes of the parameters an action's operations move (their motion refs' roots)."""
    roots = {op.motion_ref.root for block in action.blocks for op in block.operations
             if isinstance(op.motion_ref, Ref)}
    return sorted({p.type for p in action.parameters if p.name in roots})


def validate(library: CatLibrary, world: World,
             operations: Mapping[str, frozenset[str]] | None = None) -> list[str]:
    """Check a library against a world; return warnings (likely typos), raise on errors.

    Errors: a parameter type that is not a class of the world; an unknown operation type or
    keyword (when ``operations`` is given); a predicate used with two different arities.
    Warnings: a predicate of the world's ``init``/``goal`` that no CAT mentions.
    """
    arity: dict[str, tuple[int, str]] = {}

    def note(pred: str, n: int, where: str, loc: SourceLocation | None) -> None:
        if pred in arity and arity[pred][0] != n:
            raise CatError(f"predicate {pred!r} is used with {n} arguments here and "
                           f"{arity[pred][0]} in {arity[pred][1]}", loc)
        arity.setdefault(pred, (n, where))

    for action in library.actions.values():
        for p in action.parameters:
            if p.type not in world.classes:
                raise CatError(f"{action.name}: unknown type {p.type!r} for {p.variable}; "
                               f"{format_choices(p.type, world.classes, 'classes')}",
                               p.location)
        for atom in atoms_of(action.precondition):
            note(atom.predicate, len(atom.args), action.source, SourceLocation.of(action.source))
        for block in action.blocks:
            for lit in block.effect:
                note(lit.atom.predicate, len(lit.atom.args), action.source, block.location)
            if operations is None:
                continue
            for op in block.operations:
                if op.type not in operations:
                    raise CatError(f"{action.name}: block {block.name!r}: unknown operation "
                                   f"type {op.type!r}; "
                                   f"{format_choices(op.type, operations, 'operation types')}",
                                   op.location)
                allowed = operations[op.type]
                for key in op.keywords:
                    if key not in allowed:
                        raise CatError(f"{action.name}: block {block.name!r}: operation "
                                       f"{op.type!r} has no keyword {key!r}; "
                                       f"{format_choices(key, allowed, 'keywords')}",
                                       op.keyword_locations.get(key, op.location))
    warnings = []
    facts = list(world.init) + (list(atoms_of(world.goal)) if world.goal is not None else [])
    for atom in facts:
        if atom.predicate not in arity:
            where = world.fact_locations.get(atom) or world.source
            warnings.append(f"{where}: predicate {atom.predicate!r} in {atom} is not "
                            "mentioned by any CAT of the library (a typo?)")
        elif arity[atom.predicate][0] != len(atom.args):
            raise CatError(f"{atom} has {len(atom.args)} arguments but the CATs use "
                           f"{atom.predicate!r} with {arity[atom.predicate][0]}",
                           world.fact_locations.get(atom) or SourceLocation.of(world.source))
    return sorted(set(warnings))
