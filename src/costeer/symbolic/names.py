"""Reversible name mangling: every world/CAT name becomes a token Fast Downward accepts.

Fast Downward lowercases its input and is picky about leading ``_`` and dots, so each name is
mapped to ``<prefix>-<sanitised>`` (lowercase letters, digits, ``-``); clashes get a numeric
suffix. The table keeps both directions, so a plan maps back to the original names exactly.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

__all__ = ["NameTable"]

_UNSAFE = re.compile(r"[^a-z0-9]+")


@dataclass
class NameTable:
    """Bidirectional map between original names and PDDL-safe tokens, per kind."""

    forward: dict[tuple[str, str], str] = field(default_factory=dict)
    backward: dict[str, tuple[str, str]] = field(default_factory=dict)

    def encode(self, kind: str, name: str) -> str:
        """The safe token for ``name`` of ``kind`` (t=type, o=object, p=predicate, a=action)."""
        key = (kind, name)
        token = self.forward.get(key)
        if token is not None:
            return token
        base = _UNSAFE.sub("-", name.lower()).strip("-") or "x"
        token = f"{kind}-{base}"
        n = 2
        while token in self.backward:
            token = f"{kind}-{base}-{n}"
            n += 1
        self.forward[key] = token
        self.backward[token] = key
        return token

    def variable(self, var: str) -> str:
        """A safe PDDL variable for ``?name`` (variables need no reverse mapping)."""
        return "?" + (_UNSAFE.sub("-", var.lstrip("?").lower()).strip("-") or "x")

    def decode(self, token: str) -> str:
        """The original name of a token (case-insensitive, as the planner lowercases)."""
        try:
            return self.backward[token.lower()][1]
        except KeyError:
            raise KeyError(f"unknown PDDL token {token!r}") from None
