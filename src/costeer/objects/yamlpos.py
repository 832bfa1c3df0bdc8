"""YAML read with the line and column of every key and value, for located errors."""

from __future__ import annotations

from collections.abc import Collection, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import yaml

from costeer.errors import SourceLocation

__all__ = ["Located", "Node", "parse_yaml"]

_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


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
    """The YAML document of ``text`` as :class:`Node` values (duplicate keys refused)."""
    try:
        root = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        m = exc.problem_mark or exc.context_mark
        where = SourceLocation(source, m.line + 1, m.column + 1) if m else SourceLocation(source)
        raise Located(f"invalid YAML: {exc.problem or exc.context}", where) from None
    if root is None:
        return Node(None, SourceLocation(source, 1, 1), "")
    return _convert(root, source, "", None)


def _at(node: yaml.Node, source: str) -> SourceLocation:
    return SourceLocation(source, node.start_mark.line + 1, node.start_mark.column + 1)


def _convert(node: yaml.Node, source: str, key: str, key_where: SourceLocation | None) -> Node:
    where = _at(node, source)
    if isinstance(node, yaml.MappingNode):
        out: dict[str, Node] = {}
        for k, v in node.value:
            name = str(_scalar(k))
            kw = _at(k, source)
            if name in out:
                raise Located(f"duplicate key {name!r}", kw)
            out[name] = _convert(v, source, f"{key}.{name}" if key else name, kw)
        return Node(out, where, key, key_where)
    if isinstance(node, yaml.SequenceNode):
        return Node([_convert(v, source, f"{key}[{i}]", None) for i, v in enumerate(node.value)],
                    where, key, key_where)
    return Node(_scalar(node), where, key, key_where)


def _scalar(node: yaml.Node) -> Any:
    if not isinstance(node, yaml.ScalarNode):
        raise Located("a key is a plain name", SourceLocation("", node.start_mark.line + 1))
    return yaml.constructor.SafeConstructor().construct_object(node)
