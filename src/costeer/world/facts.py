"""Symbolic facts and PDDL formulas: atoms, literals, and/or/not/imply, parsed from text.

The same small parser serves world files (``init``, ``goal``), CAT files (precondition,
effects) and the CLI's ``--goal``. Names keep their case; PDDL keywords are case-insensitive.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

__all__ = [
    "MAX_FORMULA_LENGTH",
    "MAX_NESTING",
    "And",
    "Atom",
    "Formula",
    "Imply",
    "Literal",
    "Not",
    "Or",
    "ParseError",
    "SExpr",
    "atoms_of",
    "evaluate",
    "literals_of_effect",
    "parse_formula",
    "parse_sexpr",
    "to_pddl",
]


MAX_NESTING = 100
"""Deepest nesting of parentheses a PDDL text may have (a real goal or precondition is a few
levels deep); deeper texts are bad input, reported at the parenthesis that goes too deep,
before any recursive code (ours, Fast Downward's translator) sees them."""

MAX_FORMULA_LENGTH = 20_000
"""Longest goal text [characters] the CLI and the operator station accept."""


class ParseError(ValueError):
    """A PDDL text that does not parse; ``offset`` is the 0-based character position."""

    def __init__(self, message: str, offset: int):
        super().__init__(message)
        self.offset = offset


@dataclass(frozen=True, order=True)
class Atom:
    """A ground or lifted atom ``(predicate arg ...)``; variables start with ``?``."""

    predicate: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *self.args)) + ")"

    def substitute(self, binding: dict[str, str]) -> Atom:
        return Atom(self.predicate, tuple(binding.get(a, a) for a in self.args))


@dataclass(frozen=True)
class Literal:
    """An atom or its negation."""

    atom: Atom
    positive: bool = True

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"


@dataclass(frozen=True)
class Not:
    operand: Formula

    def __str__(self) -> str:
        return f"(not {self.operand})"


@dataclass(frozen=True)
class And:
    operands: tuple[Formula, ...]

    def __str__(self) -> str:
        return "(and " + " ".join(map(str, self.operands)) + ")" if self.operands else "(and)"


@dataclass(frozen=True)
class Or:
    operands: tuple[Formula, ...]

    def __str__(self) -> str:
        return "(or " + " ".join(map(str, self.operands)) + ")"


@dataclass(frozen=True)
class Imply:
    condition: Formula
    consequence: Formula

    def __str__(self) -> str:
        return f"(imply {self.condition} {self.consequence})"


Formula = Atom | Not | And | Or | Imply


@dataclass(frozen=True)
class SExpr:
    """A parsed s-expression: a token (``items is None``) or a list, with its text offset."""

    offset: int
    token: str | None = None
    items: tuple[SExpr, ...] | None = None

    @property
    def is_list(self) -> bool:
        return self.items is not None


def _tokens(text: str) -> Iterator[tuple[str, int]]:
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif c.isspace():
            i += 1
        elif c in "()":
            yield c, i
            i += 1
        else:
            j = i
            while j < n and not text[j].isspace() and text[j] not in "();":
                j += 1
            yield text[i:j], i
            i = j


def parse_sexpr(text: str) -> SExpr:
    """Parse exactly one s-expression (or one token) from ``text``."""
    stack: list[tuple[int, list[SExpr]]] = []
    result: SExpr | None = None
    for tok, off in _tokens(text):
        if result is not None:
            raise ParseError(f"unexpected {tok!r} after the end of the expression", off)
        if tok == "(":
            if len(stack) >= MAX_NESTING:
                raise ParseError(f"nested deeper than {MAX_NESTING} levels of parentheses "
                                 "(the limit)", off)
            stack.append((off, []))
        elif tok == ")":
            if not stack:
                raise ParseError("unbalanced ')'", off)
            start, items = stack.pop()
            node = SExpr(start, items=tuple(items))
            if stack:
                stack[-1][1].append(node)
            else:
                result = node
        elif stack:
            stack[-1][1].append(SExpr(off, token=tok))
        else:
            result = SExpr(off, token=tok)
    if stack:
        raise ParseError("missing ')': the expression is not closed", stack[-1][0])
    if result is None:
        raise ParseError("expected a PDDL expression, found nothing", 0)
    return result


_CONNECTIVES = {"and", "or", "not", "imply"}


def _formula(node: SExpr) -> Formula:
    if not node.is_list:
        raise ParseError(f"expected '(' to start a formula, found {node.token!r}", node.offset)
    items = node.items or ()
    if not items:
        raise ParseError("empty formula '()'", node.offset)
    head = items[0]
    if head.is_list:
        raise ParseError("expected a predicate name or and/or/not/imply", head.offset)
    name = head.token or ""
    key = name.lower()
    rest = items[1:]
    if key == "and":
        return And(tuple(_formula(x) for x in rest))
    if key == "or":
        return Or(tuple(_formula(x) for x in rest))
    if key == "not":
        if len(rest) != 1:
            raise ParseError("'not' takes exactly one formula", node.offset)
        return Not(_formula(rest[0]))
    if key == "imply":
        if len(rest) != 2:
            raise ParseError("'imply' takes exactly two formulas", node.offset)
        return Imply(_formula(rest[0]), _formula(rest[1]))
    if key in {"exists", "forall", "when", "="}:
        raise ParseError(f"'{name}' is not supported here; use and/or/not/imply", head.offset)
    args = []
    for arg in rest:
        if arg.is_list:
            raise ParseError(f"argument of '{name}' must be a name, not a list", arg.offset)
        args.append(arg.token or "")
    return Atom(name, tuple(args))


def parse_formula(text: str) -> Formula:
    """Parse a PDDL goal description: atoms combined with and/or/not/imply."""
    return _formula(parse_sexpr(text))


def literals_of_effect(formula: Formula) -> list[Literal]:
    """Flatten an effect ``(and lit ...)`` into literals; anything else is rejected."""
    if isinstance(formula, Atom):
        return [Literal(formula, True)]
    if isinstance(formula, Not) and isinstance(formula.operand, Atom):
        return [Literal(formula.operand, False)]
    if isinstance(formula, And):
        out: list[Literal] = []
        for op in formula.operands:
            out.extend(literals_of_effect(op))
        return out
    raise ValueError(f"an effect is a conjunction of atoms and (not atom), not {formula}")


def atoms_of(formula: Formula) -> Iterator[Atom]:
    """Every atom that occurs in a formula, in order."""
    if isinstance(formula, Atom):
        yield formula
    elif isinstance(formula, Not):
        yield from atoms_of(formula.operand)
    elif isinstance(formula, And | Or):
        for op in formula.operands:
            yield from atoms_of(op)
    elif isinstance(formula, Imply):
        yield from atoms_of(formula.condition)
        yield from atoms_of(formula.consequence)


def evaluate(formula: Formula, facts: frozenset[Atom] | set[Atom]) -> bool:
    """Truth of a ground formula under the closed-world assumption."""
    if isinstance(formula, Atom):
        return formula in facts
    if isinstance(formula, Not):
        return not evaluate(formula.operand, facts)
    if isinstance(formula, And):
        return all(evaluate(op, facts) for op in formula.operands)
    if isinstance(formula, Or):
        return any(evaluate(op, facts) for op in formula.operands)
    if isinstance(formula, Imply):
        return (not evaluate(formula.condition, facts)) or evaluate(formula.consequence, facts)
    raise TypeError(f"not a formula: {formula!r}")


def to_pddl(formula: Formula | Literal) -> str:
    return str(formula)
