"""Fixtures for the operator station tests: a live station on a free loopback port and a real
headless Chromium driven by Playwright.

Chromium is Debian's (``.ci/apt-packages.txt``); Playwright's own browser download is not
used. Without Chromium or the Playwright client the browser tests are skipped with a reason.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
]
TIMEOUT_MS = 60_000
"""Generous: a loaded 2-core machine renders WebGL in software."""


def chromium_path() -> str | None:
    for candidate in (os.environ.get("COSTEER_CHROMIUM"), "/usr/bin/chromium",
                      shutil.which("chromium"), shutil.which("chromium-browser")):
        if candidate and Path(candidate).exists():
            return candidate
    return None


@pytest.fixture(scope="session")
def browser() -> Iterator[object]:
    sync_api = pytest.importorskip("playwright.sync_api")
    path = chromium_path()
    if path is None:
        pytest.skip("Chromium is not installed (apt-get install chromium)")
    profile = tempfile.mkdtemp(prefix="costeer-chromium-")
    with sync_api.sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            profile, executable_path=path, headless=True, args=CHROMIUM_ARGS,
            viewport={"width": 1100, "height": 700})
        context.set_default_timeout(TIMEOUT_MS)
        sync_api.expect.set_options(timeout=TIMEOUT_MS)
        yield context
        context.close()
    shutil.rmtree(profile, ignore_errors=True)


def make_station(world_file: Path, cats_dir: Path, token: str | None = None):
    from costeer.pipeline import load_inputs
    from costeer.ui import OperatorStation, Session

    world, library, _ = load_inputs(world_file, cats_dir)
    session = Session(world, library)
    return OperatorStation(session, host="127.0.0.1", port=0, token=token, shadows=False)


@pytest.fixture(scope="module")
def station(kitchen: Path, cats_dir: Path) -> Iterator[object]:
    st = make_station(kitchen / "demo1.yaml", cats_dir)
    yield st
    st.close()
