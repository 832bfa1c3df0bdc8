"""The CLI contract every hardening test checks: a documented exit code, one line, no traceback.

``invoke`` runs ``costeer.cli.main`` in this process with stdout and stderr captured (what a
user sees); ``assert_contract`` checks the answer: exit 0/2/3/4/5 (or the one given), at most
one ``costeer: error:`` line and nothing that looks like a traceback.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from costeer.cli import main

ROOT = Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "library" / "kitchen"
CATS = KITCHEN / "cats"
DOCUMENTED = {0, 2, 3, 4, 5}
"""Exit codes of user mistakes and outcomes; 1 is a bug, 130/143 are signals."""


@dataclass(frozen=True)
class Answer:
    code: int
    out: str
    err: str

    @property
    def error_lines(self) -> list[str]:
        return [ln for ln in self.err.splitlines()
                if ln.strip() and not ln.startswith("costeer: warning:")]


def invoke(*args: str) -> Answer:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(args))
    return Answer(code, out.getvalue(), err.getvalue())


def assert_contract(answer: Answer, code: int | None = None, *words: str) -> None:
    """The documented answer: ``code`` (or any documented code), one line with ``words``."""
    text = answer.out + answer.err
    assert "Traceback" not in text, text[-2000:]
    if code is not None:
        assert answer.code == code, (answer.code, text[-2000:])
    else:
        assert answer.code in DOCUMENTED, (answer.code, text[-2000:])
    if answer.code != 0:
        lines = answer.error_lines
        assert len(lines) <= 1, lines
        if lines:
            assert lines[0].startswith("costeer: "), lines
            for word in words:
                assert word in lines[0], (word, lines[0])


def costeer_env(**extra: str) -> dict[str, str]:
    """The environment for a real ``costeer`` subprocess running this tree's sources."""
    env = dict(os.environ)
    src = str(ROOT / "src")
    env["PYTHONPATH"] = src + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.update(extra)
    return env


def costeer_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "costeer", *args]
