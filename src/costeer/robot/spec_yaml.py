"""YAML with positions for robot spec files: every value's line and column, for errors.

Spec files are small, so the node tree is walked in Python (the world loader has its own,
faster path for worlds of thousands of instances).
"""

from __future__ import annotations

from typing import Any

import yaml

from costeer.errors import CosteerError, SourceLocation

__all__ = ["Marks", "located_yaml", "mark_of"]

Marks = dict[tuple[Any, ...], tuple[int, int]]
"""Path of keys/indices -> (line, column), 1-based; ``(*path, key, "__key__")`` for keys."""


def located_yaml(text: str, source: str, error: type[CosteerError]) -> tuple[Any, Marks]:
    """Parse ``text``; return the Python value and the position of every node."""
    marks: Marks = {}
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        m = exc.problem_mark or exc.context_mark
        line, col = (m.line + 1, m.column + 1) if m else (0, 0)
        raise error(f"invalid YAML: {exc.problem or exc.context}",
                    SourceLocation.of(source, line, col)) from None
    if node is None:
        return None, marks
    return _walk(node, (), marks, source, error), marks


def _walk(node: yaml.Node, path: tuple[Any, ...], marks: Marks, source: str,
          error: type[CosteerError]) -> Any:
    marks[path] = (node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, yaml.MappingNode):
        out: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = yaml.safe_load(yaml.serialize(key_node))
            where = (key_node.start_mark.line + 1, key_node.start_mark.column + 1)
            marks[(*path, key, "__key__")] = where
            if key in out:
                raise error(f"duplicate key {key!r}", SourceLocation.of(source, *where))
            out[key] = _walk(value_node, (*path, key), marks, source, error)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_walk(v, (*path, i), marks, source, error) for i, v in enumerate(node.value)]
    return yaml.safe_load(yaml.serialize(node))


def mark_of(marks: Marks, path: tuple[Any, ...]) -> tuple[int, int]:
    """The position of ``path``, or of its nearest parent that has one."""
    while path and path not in marks:
        path = path[:-1]
    return marks.get(path, (0, 0))
