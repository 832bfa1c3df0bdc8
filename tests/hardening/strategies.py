"""Hypothesis strategies for adversarial input: JSON from browsers, PDDL texts, file mutations."""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

FUZZ_EXAMPLES = int(os.environ.get("COSTEER_FUZZ_EXAMPLES", "40"))
"""New examples per fuzz test and run (CI: the default; longer hunts: set it higher)."""
FUZZ = settings(max_examples=FUZZ_EXAMPLES, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.function_scoped_fixture])
"""Bounded examples, no per-example deadline (a loaded machine is slow, not wrong)."""

NAMES = ["red_mug", "lab_microwave", "lab_table", "edan_arm", "?x", "on", "open", "enclosed",
         "free", "grasped", "and", "or", "not", "imply", "exists", "=", "AND", "Not"]

json_scalars = st.one_of(
    st.none(), st.booleans(), st.integers(), st.integers(min_value=10**300),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=40),
    st.sampled_from(["KeyW", "KeyX", "standard", "nan", "1e999", "\x00", "é" * 3]))
json_values = st.recursive(
    json_scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=6),
                            st.dictionaries(st.text(max_size=8), inner, max_size=5)),
    max_leaves=25)


def _sexpr(depth: int) -> st.SearchStrategy[str]:
    atom = st.one_of(st.sampled_from(NAMES), st.text(alphabet="abc?-_()é \t\n;", max_size=6))
    if depth == 0:
        return atom
    inner = _sexpr(depth - 1)
    return st.one_of(atom, st.lists(inner, max_size=4).map(lambda xs: "(" + " ".join(xs) + ")"))


pddl_texts = st.one_of(
    _sexpr(4),
    st.text(max_size=60),
    st.integers(0, 400).map(lambda d: "(not " * d + "(open lab_microwave)" + ")" * d),
    st.integers(1, 30_000).map(lambda n: "(" * n),
    st.integers(1, 30_000).map(lambda n: "(on red_mug " + "x" * n + ")"),
)


@st.composite
def mutated(draw: st.DrawFn, text: str) -> str:
    """``text`` with a few random edits: deletions, insertions, duplicated spans, bytes."""
    for _ in range(draw(st.integers(1, 4))):
        n = len(text)
        i = draw(st.integers(0, n))
        j = draw(st.integers(i, min(n, i + 40)))
        kind = draw(st.sampled_from(["delete", "insert", "duplicate", "replace"]))
        if kind == "delete":
            text = text[:i] + text[j:]
        elif kind == "insert":
            text = text[:i] + draw(st.one_of(
                st.text(max_size=12), st.sampled_from(
                    ["(", ")", "[", "]", "{", "}", "\n", ":", ",", "=", "\"", "@block.x\n",
                     "nan", "-inf", "1e999", "?", "\x00", "\x07", "\t", "'", "&a", "*a",
                     "!!python/object:os.system", "- ", "... ", "\ufeff"]))) + text[i:]
        elif kind == "duplicate":
            text = text[:j] + text[i:j] * draw(st.integers(1, 3)) + text[j:]
        else:
            text = text[:i] + draw(st.text(max_size=j - i + 1)) + text[j:]
    return text
