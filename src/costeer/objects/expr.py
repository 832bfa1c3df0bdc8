"""Small arithmetic over named parameters, for geometry that is data (never ``eval``).

A template writes ``stiffness: 0.7 * open_button_force / button_stroke``; :class:`Expr` parses
that text with Python's ``ast`` and accepts only numbers, names, ``+ - * /``, unary minus,
parentheses and the functions of :data:`FUNCTIONS`. Conditions (a fact's ``holds``) may also
use comparisons (``< <= > >=``) and ``and``/``or``/``not``. Anything else is refused when the
template is loaded, with the file, line and column of the value.
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from costeer.errors import SourceLocation, WorldError, format_choices

__all__ = ["CONSTANTS", "FUNCTIONS", "Expr", "ExprError"]

FUNCTIONS: Mapping[str, Callable[..., float]] = {
    "radians": math.radians, "degrees": math.degrees, "sqrt": math.sqrt, "abs": abs,
    "min": min, "max": max, "sin": math.sin, "cos": math.cos, "tan": math.tan,
    "atan2": math.atan2,
}
"""The functions an expression may call."""
CONSTANTS: Mapping[str, float] = {"pi": math.pi}
"""Names every expression knows."""

_ARITH: Mapping[type[ast.operator], Callable[[float, float], float]] = {
    ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
    ast.Div: operator.truediv}
_COMPARE: Mapping[type[ast.cmpop], Callable[[float, float], bool]] = {
    ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge}


class ExprError(WorldError):
    """A template expression that is malformed or names something unknown."""


@dataclass(frozen=True)
class Expr:
    """A number or an expression text, with where it was written (for errors)."""

    text: str
    where: SourceLocation | None = None
    key: str = ""
    """The dotted key of the value in its file (``links.door.joint.stiffness``)."""
    condition: bool = False
    """True for a fact's condition (comparisons and ``and``/``or``/``not`` allowed)."""
    _tree: ast.expr = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        try:
            tree = ast.parse(self.text.strip(), mode="eval").body
        except SyntaxError as exc:
            raise self.error(f"not an expression ({exc.msg})") from None
        self._check(tree)
        object.__setattr__(self, "_tree", tree)

    @classmethod
    def of(cls, value: float | int | str | Expr, where: SourceLocation | None = None,
           key: str = "", condition: bool = False) -> Expr:
        if isinstance(value, Expr):
            return value
        if isinstance(value, bool) or not isinstance(value, int | float | str):
            raise ExprError(f"{key}: expected a number or an expression, got {value!r}", where)
        return cls(repr(float(value)) if not isinstance(value, str) else value, where, key,
                   condition)

    def error(self, message: str) -> ExprError:
        prefix = f"{self.key}: " if self.key else ""
        return ExprError(f"{prefix}{message} in {self.text!r}", self.where)

    def names(self) -> set[str]:
        """The parameter (or joint) names the expression reads."""
        return {n.id for n in ast.walk(self._tree) if isinstance(n, ast.Name)} - set(
            FUNCTIONS) - set(CONSTANTS)

    def value(self, env: Mapping[str, float]) -> float:
        """The number the expression has with the names of ``env``."""
        result = self._eval(self._tree, env)
        if isinstance(result, bool):
            raise self.error("a condition is not a number")
        if not math.isfinite(result):
            raise self.error(f"the value is {result}")
        return float(result)

    def __float__(self) -> float:
        """The value of a constant expression (one that names nothing)."""
        return self.value({})

    def holds(self, env: Mapping[str, float]) -> bool:
        """The truth of a condition (a nonzero number counts as true)."""
        return bool(self._eval(self._tree, env))

    # -- checking and evaluation ----------------------------------------------------------
    def _check(self, node: ast.expr) -> None:
        cond = self.condition
        if isinstance(node, ast.Constant) and isinstance(node.value, int | float) \
                and not isinstance(node.value, bool):
            return
        if isinstance(node, ast.Name):
            return
        if isinstance(node, ast.BinOp) and type(node.op) in _ARITH:
            self._check(node.left)
            self._check(node.right)
            return
        if isinstance(node, ast.UnaryOp) and (isinstance(node.op, ast.USub | ast.UAdd) or (
                cond and isinstance(node.op, ast.Not))):
            self._check(node.operand)
            return
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
            if node.func.id not in FUNCTIONS:
                raise self.error(f"unknown function {node.func.id!r}; "
                                 f"{format_choices(node.func.id, FUNCTIONS, 'functions')}")
            for arg in node.args:
                self._check(arg)
            return
        if cond and isinstance(node, ast.BoolOp):
            for v in node.values:
                self._check(v)
            return
        if cond and isinstance(node, ast.Compare) and all(type(o) in _COMPARE for o in node.ops):
            self._check(node.left)
            for c in node.comparators:
                self._check(c)
            return
        allowed = "numbers, names, + - * /, ( ) and " + ", ".join(sorted(FUNCTIONS))
        if cond:
            allowed += ", < <= > >=, and, or, not"
        raise self.error(f"{ast.unparse(node)!r} is not allowed (allowed: {allowed})")

    def _eval(self, node: ast.expr, env: Mapping[str, float]) -> float | bool:
        if isinstance(node, ast.Constant):
            assert isinstance(node.value, int | float)  # _check refused anything else
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id in env:
                return env[node.id]
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            raise self.error(f"unknown name {node.id!r}; "
                             f"{format_choices(node.id, [*env, *CONSTANTS], 'names')}")
        if isinstance(node, ast.BinOp):
            a, b = self._eval(node.left, env), self._eval(node.right, env)
            if isinstance(node.op, ast.Div) and b == 0:
                raise self.error("division by zero")
            return _ARITH[type(node.op)](a, b)
        if isinstance(node, ast.UnaryOp):
            v = self._eval(node.operand, env)
            if isinstance(node.op, ast.Not):
                return not v
            return -v if isinstance(node.op, ast.USub) else +v
        if isinstance(node, ast.Call):
            assert isinstance(node.func, ast.Name)
            args = [self._eval(a, env) for a in node.args]
            try:
                return float(FUNCTIONS[node.func.id](*args))
            except (TypeError, ValueError) as exc:
                raise self.error(f"{node.func.id}(): {exc}") from None
        if isinstance(node, ast.BoolOp):
            values = (self._eval(v, env) for v in node.values)
            return all(values) if isinstance(node.op, ast.And) else any(values)
        if isinstance(node, ast.Compare):
            left = self._eval(node.left, env)
            for op, comp in zip(node.ops, node.comparators, strict=True):
                right = self._eval(comp, env)
                if not _COMPARE[type(op)](left, right):
                    return False
                left = right
            return True
        raise self.error("cannot evaluate")  # unreachable: _check refused it
