"""YAML values with the line and column of every key and value, for located errors.

The object-template parser walks :class:`Node` values; they are read by the world loader's
YAML reader (:func:`costeer.world.load.load_yaml`), so every costeer YAML file has the same
checks and positions."""

from __future__ import annotations

from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from costeer.errors import CosteerError, SourceLocation

if TYPE_CHECKING:
    from costeer.world.load import Marks

__all__ = ["Located", "Node", "parse_yaml"]


class Located(Exception):
    """A problem at a place in a YAML text (turned into the caller's error type)."""

    def __init__(self, message: str, where: SourceLocation):
        super().__init__(message)
        self.where = where


@dataclass(frozen=True)
class Node:
    """A YAML value with its position; mappings and lists hold :class:`Node` values."""

    value: Any
    where: SourceLocation
    key: str
    """The dotted path of the value (``links.door.joint``), for messages."""
    key_where: SourceLocation | None = None
    """Where the key that holds this value is written."""

    def fail(self, message: str, *, at_key: bool = False) -> Located:
        where = self.key_where if at_key and self.key_where else self.where
        return Located(f"{self.key}: {message}" if self.key else message, where)

    # -- mappings -----------------------------------------------------------------------
    def mapping(self, allowed: Collection[str] | None = None, required: Collection[str] = ()
                ) -> Mapping[str, Node]:
        if not isinstance(self.value, dict):
            raise self.fail(f"expected a mapping, got {_kind(self.value)}")
        if allowed is not None:
            for name, child in self.value.items():
                if name not in allowed:
                    raise child.fail(f"unknown key {name!r}; valid keys: "
                                     f"{', '.join(sorted(allowed))}", at_key=True)
        for name in sorted(required):
            if name not in self.value:
                raise self.fail(f"missing required key {name!r}")
        return self.value

    def items(self) -> Iterator[tuple[str, Node]]:
        yield from self.mapping().items()

    def get(self, name: str) -> Node | None:
        return self.mapping().get(name)

    def items_list(self, length: int | None = None) -> list[Node]:
        if not isinstance(self.value, list):
            raise self.fail(f"expected a list, got {_kind(self.value)}")
        if length is not None and len(self.value) != length:
            raise self.fail(f"expected {length} values, got {len(self.value)}")
        return self.value

    def text(self) -> str:
        if not isinstance(self.value, str):
            raise self.fail(f"expected a name, got {_kind(self.value)}")
        return self.value

    def plain(self) -> Any:
        """The value without positions (for carried, unchecked data)."""
        if isinstance(self.value, dict):
            return {k: v.plain() for k, v in self.value.items()}
        if isinstance(self.value, list):
            return [v.plain() for v in self.value]
        return self.value


def _kind(value: Any) -> str:
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return repr(value)


def parse_yaml(text: str, source: str) -> Node:
    """The YAML document of ``text`` as :class:`Node` values (duplicate keys refused).

    Read by :func:`costeer.world.load.load_yaml`, the one YAML-with-positions reader (its
    limits, alias and duplicate-key checks); this wraps its values and marks in nodes."""
    from costeer.world.load import load_yaml

    try:
        data, marks = load_yaml(text, source)
    except CosteerError as exc:
        raise Located(exc.message, exc.location or SourceLocation(source)) from None
    if data is None:
        return Node(None, SourceLocation(source, 1, 1), "")
    return _node(data, marks, (), source, "", None)


def _node(value: Any, marks: Marks, path: tuple[Any, ...], source: str, key: str,
          key_where: SourceLocation | None) -> Node:
    where = SourceLocation(source, *marks.get(path))
    if isinstance(value, dict):
        out: dict[str, Node] = {}
        for k, v in value.items():
            name = str(k)
            kw = SourceLocation(source, *marks.get((*path, k, "__key__")))
            if name in out:  # 1 and '1'
                raise Located(f"duplicate key {name!r}", kw)
            out[name] = _node(v, marks, (*path, k), source, f"{key}.{name}" if key else name,
                              kw)
        return Node(out, where, key, key_where)
    if isinstance(value, list):
        return Node([_node(v, marks, (*path, i), source, f"{key}[{i}]", None)
                     for i, v in enumerate(value)], where, key, key_where)
    return Node(value, where, key, key_where)
