"""The fuzzed commands run in a scratch folder: an empty output path (``--pddl ''``) means
the current folder, and must not leave files in the repository."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator

import pytest


@pytest.fixture(autouse=True, scope="module")
def _scratch_cwd() -> Iterator[None]:
    before = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="costeer-fuzz-cwd-") as scratch:
        os.chdir(scratch)
        try:
            yield
        finally:
            os.chdir(before)
