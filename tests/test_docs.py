"""User docs cannot drift from the code: every CAT keyword of the grammar, every operation
type and its keywords, every constraint kind, and every option of every CLI command (the
benchmarks' included) is named in ``docs/*.md`` or the README.

The names come from where the code defines them (the lark grammar, the primitive registry,
the SCT model, the click commands), so a new one fails here until it is documented.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import get_args, get_type_hints

import click
import pytest

from costeer.cli import cli
from costeer.sct import known_operations
from costeer.sct.model import ConstraintSpec
from costeer.sct.primitives.reach_position import CONSTRAINTS

ROOT = Path(__file__).resolve().parents[1]
GRAMMAR = ROOT / "src" / "costeer" / "cat" / "grammar.lark"


def _docs() -> str:
    return "\n".join(p.read_text() for p in [ROOT / "README.md", *sorted(ROOT.glob("docs/*.md"))])


def _cat_format() -> str:
    return (ROOT / "docs" / "cat-format.md").read_text()


def _code_spans(text: str) -> set[str]:
    """Every inline code span and every word inside one or inside a fenced code block
    (`use_constraint = "cone"` gives the span and `use_constraint`, `cone`)."""
    spans = set()
    blocks = re.findall(r"^```[^\n]*\n(.*?)^```", text, flags=re.M | re.S)
    inline = re.findall(r"`([^`\n]+)`", re.sub(r"^```.*?^```", "", text, flags=re.M | re.S))
    for span in [*inline, *blocks]:
        spans.add(span.strip())
        spans.update(re.findall(r"@?[A-Za-z_][\w\-]*", span))
    return spans


def grammar_keywords() -> set[str]:
    """The literal words of the CAT grammar (``"@precondition"``, ``"use"``, ...) and the
    ``@block.`` prefix of its block regex."""
    text = GRAMMAR.read_text()
    words = set(re.findall(r'^[A-Z_]+(?:\.\d+)?:\s*"([@A-Za-z_]+)"', text, flags=re.M))
    if "@block" in text:
        words.add("@block")
    return words


def cli_options() -> list[tuple[str, str]]:
    """(command path, option) for every option of every command, walking click groups."""
    out: list[tuple[str, str]] = []

    def walk(command: click.Command, path: str) -> None:
        ctx = click.Context(command, info_name=path)
        for param in command.params:
            if isinstance(param, click.Option):
                out.extend((path, o) for o in param.opts + param.secondary_opts
                           if o.startswith("--") and o != "--help")
        if isinstance(command, click.Group):
            for name in command.list_commands(ctx):
                sub = command.get_command(ctx, name)
                assert sub is not None, f"{path} {name}"
                walk(sub, f"{path} {name}")

    walk(cli, "costeer")
    return out


def test_the_walks_find_what_they_should() -> None:
    """The collectors themselves: they see the known names (so an empty walk cannot pass)."""
    assert {"@precondition", "@sets", "@block", "use", "as", "operation", "effect"} <= (
        grammar_keywords())
    options = cli_options()
    assert ("costeer plan", "--goal") in options and ("costeer run", "--autonomy") in options
    assert any(path.startswith("costeer bench ") for path, _ in options)
    assert {"reach_position", "move_fingers"} <= set(known_operations())


def test_every_cat_grammar_keyword_is_in_the_cat_format() -> None:
    spans = _code_spans(_cat_format())
    missing = sorted(k for k in grammar_keywords() if k not in spans)
    assert not missing, f"docs/cat-format.md does not mention {missing}"


@pytest.mark.parametrize("operation", sorted(known_operations()))
def test_every_operation_type_and_keyword_is_in_the_cat_format(operation: str) -> None:
    spans = _code_spans(_cat_format())
    assert operation in spans, f"docs/cat-format.md does not mention operation {operation!r}"
    missing = sorted(k for k in known_operations()[operation] if k not in spans)
    assert not missing, f"docs/cat-format.md does not mention {operation} keywords {missing}"


def test_every_constraint_kind_is_in_the_cat_format() -> None:
    spans = _code_spans(_cat_format())
    kinds = set(get_args(get_type_hints(ConstraintSpec)["kind"])) | set(CONSTRAINTS)
    assert {"cone", "box", "sphere"} <= kinds
    missing = sorted(k for k in kinds if k not in spans)
    assert not missing, f"docs/cat-format.md does not mention constraint kinds {missing}"


def test_every_cli_option_is_in_the_docs() -> None:
    docs = _docs()
    missing = sorted({f"{path} {opt}" for path, opt in cli_options()
                      if not re.search(re.escape(opt) + r"(?![\w-])", docs)})
    assert not missing, "not in docs/*.md or README.md: " + ", ".join(missing)
