"""Parse CAT files with the lark grammar into :mod:`costeer.cat.ast` values.

Every error is a :class:`CatError` with the file, line and column and a sentence saying what
was expected. Checks that need nothing but the file happen here; checks against a world's
classes and the registered operation types are in :mod:`costeer.cat.validate`.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import lark
from lark import Token, Tree

from costeer.cat.ast import Block, CatAction, Operation, Parameter, Ref, Use
from costeer.errors import CatError, SourceLocation, format_choices, read_source
from costeer.world.facts import (
    MAX_NESTING,
    Atom,
    Formula,
    Literal,
    ParseError,
    atoms_of,
    literals_of_effect,
    parse_formula,
)

__all__ = ["load_cat", "parse_cat"]

_OPEN = {"LPAR", "LSQB", "LBRACE"}
_CLOSE = {"RPAR", "RSQB", "RBRACE"}

_READABLE = {
    "LPAR": "'('", "RPAR": "')'", "LSQB": "'['", "RSQB": "']'", "LBRACE": "'{'",
    "RBRACE": "'}'", "COMMA": "','", "COLON": "':'", "DOT": "'.'", "EQUAL": "'='",
    "_NL": "end of line", "NAME": "a name", "STRING": "a string", "NUMBER": "a number",
    "ATOM": "a PDDL name", "BLOCK": "'@block.NAME'", "PRECONDITION": "'@precondition'",
    "SETS": "'@sets'", "PARAMETERS": "'@parameters'", "USE": "'use'", "AS": "'as'",
    "OPERATION": "'operation(...)'", "EFFECT": "'effect = ...'", "TRUE": "true",
    "FALSE": "false", "$END": "end of file",
}


class _TooDeep(Exception):
    """Brackets nested deeper than :data:`MAX_NESTING` (raised by the postlexer)."""

    def __init__(self, token: Token):
        super().__init__(str(token))
        self.token = token


class _DropNewlinesInBrackets:
    """Postlexer: a statement continues on the next line while a bracket is open.

    It keeps the brackets still open (per thread: the parser is shared), so that a syntax
    error after an unclosed bracket can point at the bracket instead of the next statement.
    """

    always_accept = ("_NL",)

    def __init__(self) -> None:
        self._local = threading.local()

    def open_brackets(self) -> list[Token]:
        """The brackets open when the last parse in this thread stopped, outermost first."""
        return list(getattr(self._local, "stack", ()))

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        stack: list[Token] = []
        self._local.stack = stack
        for tok in stream:
            if tok.type in _OPEN:
                stack.append(tok)
                if len(stack) > MAX_NESTING:
                    raise _TooDeep(tok)
            elif tok.type in _CLOSE and stack:
                stack.pop()
            if tok.type == "_NL" and stack:
                continue
            yield tok


_POSTLEXER = _DropNewlinesInBrackets()


@functools.cache
def _parser() -> lark.Lark:
    grammar = (Path(__file__).with_name("grammar.lark")).read_text()
    return lark.Lark(grammar, parser="lalr", lexer="contextual",
                     postlex=_POSTLEXER, propagate_positions=True,
                     maybe_placeholders=False)


def load_cat(path: str | Path) -> CatAction:
    """Read one CAT file; the action name is the file name without ``.cat``."""
    path = Path(path)
    if path.suffix != ".cat":
        raise CatError("a CAT file name is the action name plus '.cat'",
                       SourceLocation.of(path))
    text = read_source(path, "CAT file", CatError)
    return parse_cat(text, path.name[: -len(".cat")], str(path))


def parse_cat(text: str, name: str, source: str = "<string>") -> CatAction:
    """Parse CAT text defining action ``name``; ``source`` names it in errors."""
    if not text.endswith("\n"):
        text += "\n"
    try:
        tree = _parser().parse(text)
    except lark.exceptions.UnexpectedInput as exc:
        raise _syntax_error(exc, text, source) from None
    except _TooDeep as exc:
        raise CatError(f"{name}: brackets nested deeper than {MAX_NESTING} levels (the limit)",
                       SourceLocation.of(source, exc.token.line or 0,
                                         exc.token.column or 0)) from None
    return _Builder(text, name, source).action(tree)


def _syntax_error(exc: lark.exceptions.UnexpectedInput, text: str, source: str) -> CatError:
    loc = SourceLocation.of(source, getattr(exc, "line", 0) or 0, getattr(exc, "column", 0) or 0)
    expected: set[str] = set()
    if isinstance(exc, lark.exceptions.UnexpectedToken):
        expected = set(exc.accepts or exc.expected or ())
        tok = exc.token
        found = "end of file" if tok.type == "$END" else (
            "end of line" if tok.type == "_NL" else repr(str(tok)))
    elif isinstance(exc, lark.exceptions.UnexpectedCharacters):
        expected = set(exc.allowed or ())
        pos = exc.pos_in_stream
        found = repr(text[pos]) if pos is not None and pos < len(text) else "end"
    else:  # UnexpectedEOF
        expected = set(getattr(exc, "expected", ()) or ())
        found = "end of file"
    names = sorted({_READABLE.get(e, e) for e in expected if e not in {"COMMENT", "WS"}})
    hint = f"; expected {', '.join(names)}" if names else ""
    unclosed = _unclosed_before(loc, found, text)
    if unclosed is not None:
        opened = SourceLocation.of(source, unclosed.line or 0, unclosed.column or 0)
        where = ("the file ends inside it" if found == "end of file" else
                 f"{found} at {loc.line}:{loc.column} is still inside it")
        return CatError(f"syntax error: unclosed {_READABLE[unclosed.type]}: {where}"
                        f"{hint}", opened)
    return CatError(f"syntax error: unexpected {found}{hint}", loc)


def _unclosed_before(loc: SourceLocation, found: str, text: str) -> Token | None:
    """The innermost bracket still open at a syntax error that ends the file or starts a
    later line: newlines inside brackets do not end a statement, so the parser notices a
    missing ``)`` only at the next statement (or the end of the file)."""
    stack = [t for t in _POSTLEXER.open_brackets()
             if (t.line, t.column) != (loc.line, loc.column)]  # not the offending token
    if not stack:
        return None
    innermost = stack[-1]
    if found == "end of file":
        return innermost
    lines = text.splitlines()
    starts_line = 0 < loc.line <= len(lines) and not lines[loc.line - 1][:loc.column - 1].strip()
    return innermost if starts_line and (innermost.line or 0) < loc.line else None


class _Builder:
    """Tree -> AST, with the checks that need only the file itself."""

    def __init__(self, text: str, name: str, source: str):
        self.text, self.name, self.source = text, name, source

    def loc(self, item: Tree[Token] | Token) -> SourceLocation:
        meta = item if isinstance(item, Token) else item.meta
        line = getattr(meta, "line", 0) or 0
        column = getattr(meta, "column", 0) or 0
        return SourceLocation.of(self.source, line, column)

    def fail(self, message: str, item: Tree[Token] | Token | SourceLocation | None) -> CatError:
        loc = item if isinstance(item, SourceLocation) or item is None else self.loc(item)
        return CatError(f"{self.name}: {message}", loc)

    # -- structure ------------------------------------------------------------------------
    def action(self, tree: Tree[Token]) -> CatAction:
        parts = {c.data: c for c in tree.children if isinstance(c, Tree) and c.data != "block"}
        params = self.parameters(parts["header"])
        variables = {p.variable for p in params}
        pre_tree = parts["precondition"]
        precondition = self.formula(_child(pre_tree, "sexpr"))
        self.check_variables(precondition, variables, _child(pre_tree, "sexpr"), "precondition")
        uses = self.uses(parts.get("sets"), {p.name for p in params})
        blocks: list[Block] = []
        seen: dict[str, SourceLocation] = {}
        for bt in (c for c in tree.children if isinstance(c, Tree) and c.data == "block"):
            block = self.block(bt, variables)
            if block.name in seen:
                raise self.fail(f"block name {block.name!r} is used twice (first at line "
                                f"{seen[block.name].line}); block names are unique", bt)
            seen[block.name] = block.location  # type: ignore[assignment]
            blocks.append(block)
        roots = {p.name for p in params} | {u.alias for u in uses}
        for block in blocks:
            for op in block.operations:
                for value in (op.motion_ref, op.target, *op.keywords.values()):
                    self.check_roots(value, roots, set(block.bindings), block)
            for value in block.bindings.values():
                self.check_roots(value, roots, set(block.bindings), block)
        return CatAction(self.name, params, precondition, tuple(uses), tuple(blocks),
                         self.source)

    def parameters(self, header: Tree[Token]) -> tuple[Parameter, ...]:
        sexpr = _child(header, "sexpr")
        items = [c for c in sexpr.children if isinstance(c, Tree | Token)
                 and not (isinstance(c, Token) and c.type in {"LPAR", "RPAR"})]
        params: list[Parameter] = []
        pending: list[Token] = []
        i = 0
        while i < len(items):
            item = items[i]
            if isinstance(item, Tree):
                raise self.fail("parameters are a flat typed list such as "
                                "(?micro - _microwave ?rob - _manipulator)", item)
            if item == "-":
                if not pending or i + 1 >= len(items) or isinstance(items[i + 1], Tree):
                    raise self.fail("expected a type name after '-' following variables",
                                    item)
                type_tok = items[i + 1]
                for var in pending:
                    params.append(Parameter(str(var), str(type_tok), self.loc(var)))
                pending = []
                i += 2
                continue
            if not str(item).startswith("?"):
                raise self.fail(f"expected a variable such as ?micro, found {str(item)!r}", item)
            pending.append(item)
            i += 1
        if pending:
            raise self.fail(f"variable {str(pending[0])!r} has no type; write "
                            f"{pending[0]} - _class", pending[0])
        names = [p.variable for p in params]
        for p in params:
            if names.count(p.variable) > 1:
                raise self.fail(f"parameter {p.variable} is declared twice", p.location)
        if not params:
            raise self.fail("an action needs at least one parameter", sexpr)
        return tuple(params)

    def uses(self, sets: Tree[Token] | None, params: set[str]) -> list[Use]:
        out: list[Use] = []
        if sets is None:
            return out
        for ut in (c for c in sets.children if isinstance(c, Tree) and c.data == "use"):
            ref = self.ref(_child(ut, "ref"))
            alias_tok = [t for t in ut.children if isinstance(t, Token) and t.type == "NAME"][-1]
            if ref.root not in params:
                raise self.fail(f"'use' must start at a parameter; {ref.root!r} is not one; "
                                f"{format_choices(ref.root, params, 'parameters')}",
                                ref.location)
            if str(alias_tok) in params or str(alias_tok) in {u.alias for u in out}:
                raise self.fail(f"alias {str(alias_tok)!r} is already a parameter or alias",
                                alias_tok)
            out.append(Use(ref, str(alias_tok), self.loc(ut)))
        return out

    def block(self, bt: Tree[Token], variables: set[str]) -> Block:
        header = bt.children[0]
        name = str(header)[len("@block."):]
        operations: list[Operation] = []
        bindings: dict[str, Any] = {}
        effect: tuple[Literal, ...] | None = None
        for st in (c for c in bt.children if isinstance(c, Tree)):
            if st.data == "operation":
                operations.append(self.operation(st))
            elif st.data == "binding":
                key = st.children[0]
                if str(key) in bindings:
                    raise self.fail(f"{key!s} is bound twice in block {name!r}", key)
                bindings[str(key)] = self.value(st.children[2])
            elif st.data == "effect":
                if effect is not None:
                    raise self.fail(f"block {name!r} has more than one effect", st)
                sexpr = _child(st, "sexpr")
                formula = self.formula(sexpr)
                try:
                    lits = literals_of_effect(formula)
                except ValueError as exc:
                    raise self.fail(str(exc), sexpr) from None
                self.check_variables(formula, variables, sexpr, f"effect of block {name!r}")
                atoms: dict[Atom, bool] = {}
                for lit in lits:
                    if lit.atom in atoms and atoms[lit.atom] != lit.positive:
                        raise self.fail(f"effect of block {name!r} both adds and deletes "
                                        f"{lit.atom}", sexpr)
                    atoms[lit.atom] = lit.positive
                effect = tuple(dict.fromkeys(lits))
        if not operations:
            raise self.fail(f"block {name!r} has no operation; each block holds at least one "
                            "operation(...)", header)
        return Block(name, tuple(operations), bindings, effect or (), self.loc(header))

    def operation(self, st: Tree[Token]) -> Operation:
        positional: list[Any] = []
        keywords: dict[str, Any] = {}
        kw_locs: dict[str, SourceLocation] = {}
        for arg in st.children:
            if isinstance(arg, Token):
                continue
            if arg.data == "kwarg":
                key = arg.children[0]
                if str(key) in keywords:
                    raise self.fail(f"keyword {key!s} is given twice", key)
                keywords[str(key)] = self.value(arg.children[2])
                kw_locs[str(key)] = self.loc(key)
            else:
                if keywords:
                    raise self.fail("positional argument after a keyword argument", arg)
                positional.append(self.value(arg))
        if len(positional) != 3:
            raise self.fail(f"operation(...) takes 3 positional arguments (motion reference, "
                            f"\"type\", target), got {len(positional)}", st)
        motion, op_type, target = positional
        if not isinstance(op_type, str):
            raise self.fail("the second argument of operation(...) is the operation type as "
                            "a string, e.g. \"reach_position\"", st)
        return Operation(motion, op_type, target, keywords, self.loc(st), kw_locs)

    # -- values ---------------------------------------------------------------------------
    def value(self, node: Tree[Token] | Token) -> Any:
        if isinstance(node, Token):  # pragma: no cover - the grammar wraps every value
            return str(node)
        kind = node.data
        if kind == "string":
            return _unquote(str(node.children[0]))
        if kind == "number":
            raw = str(node.children[0])
            return float(raw) if any(c in raw for c in ".eE") else int(raw)
        if kind == "true":
            return True
        if kind == "false":
            return False
        if kind == "ref":
            return self.ref(node)
        if kind == "list":
            return tuple(self.value(c) for c in node.children if isinstance(c, Tree))
        if kind == "dict":
            out: dict[str, Any] = {}
            for pair in (c for c in node.children if isinstance(c, Tree)):
                key_tok = pair.children[0]
                assert isinstance(key_tok, Token)  # the grammar: (NAME | STRING) COLON value
                key = _unquote(str(key_tok)) if key_tok.type == "STRING" else str(key_tok)
                if key in out:
                    raise self.fail(f"key {key!r} appears twice in a dict", key_tok)
                out[key] = self.value(pair.children[2])
            return out
        raise self.fail(f"unexpected value {kind}", node)  # pragma: no cover

    def ref(self, node: Tree[Token]) -> Ref:
        toks = [t for t in node.children if isinstance(t, Token)]
        root = str(toks[0])
        path: list[tuple[str, str]] = []
        i = 1
        while i < len(toks):
            if toks[i].type == "DOT":
                path.append(("attr", str(toks[i + 1])))
                i += 2
            else:  # [ NAME ]
                path.append(("index", str(toks[i + 1])))
                i += 3
        return Ref(root, tuple(path), self.loc(node))

    def formula(self, sexpr: Tree[Token]) -> Formula:
        start = sexpr.meta.start_pos
        end = sexpr.meta.end_pos
        try:
            return parse_formula(self.text[start:end])
        except ParseError as exc:
            line, col = _line_col(self.text, start + exc.offset)
            raise self.fail(str(exc), SourceLocation.of(self.source, line, col)) from None

    def check_variables(self, formula: Formula, variables: set[str], where: Tree[Token],
                        what: str) -> None:
        for atom in atoms_of(formula):
            for arg in atom.args:
                if not arg.startswith("?"):
                    raise self.fail(f"{what}: {arg!r} in {atom} is not a variable; CATs "
                                    "are written over their parameters (?name)", where)
                if arg not in variables:
                    raise self.fail(f"{what}: {arg} in {atom} is not a parameter; "
                                    f"{format_choices(arg, variables, 'parameters')}", where)

    def check_roots(self, value: Any, roots: set[str], bindings: set[str], block: Block) -> None:
        if isinstance(value, Ref):
            if value.root in roots:
                return
            if not value.path and value.root in bindings:
                return
            raise self.fail(f"block {block.name!r}: reference {str(value)!r} must start at a "
                            f"parameter or a 'use' alias (or name a binding of the block); "
                            f"{format_choices(value.root, roots | bindings)}", value.location)
        if isinstance(value, tuple):
            for v in value:
                self.check_roots(v, roots, bindings, block)
        elif isinstance(value, dict):
            for v in value.values():
                self.check_roots(v, roots, bindings, block)


def _child(tree: Tree[Token], data: str) -> Tree[Token]:
    for c in tree.children:
        if isinstance(c, Tree) and c.data == data:
            return c
    raise KeyError(data)  # pragma: no cover - guaranteed by the grammar


def _unquote(raw: str) -> str:
    return raw[1:-1].encode("utf-8").decode("unicode_escape") if "\\" in raw else raw[1:-1]


def _line_col(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    col = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, col
