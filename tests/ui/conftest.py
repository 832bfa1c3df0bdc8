"""Fixtures for the operator station tests: a live station on a free loopback port and a real
headless Chromium driven by Playwright.

Chromium is Debian's (``.ci/apt-packages.txt``); Playwright's own browser download is not
used. Without Chromium or the Playwright client the browser tests are skipped with a reason,
except in CI (``CI=true``, which ``.ci/run`` sets): there a missing browser is a failure, so
that the browser tests cannot silently stop running.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Generator, Iterator
from pathlib import Path

import pytest

CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
]
HANG_S = 300.0
"""How long a browser test waits for anything before it calls it a hang [s]. Every wait is for
an event (a text shown, a state reached), so this bounds a hang and is not a speed expected:
a 2-core CI machine under the whole suite renders WebGL in software and runs the physics
behind real time; 60 s was not enough there."""
TIMEOUT_MS = int(HANG_S * 1000)
"""The same for Playwright's own waits (``expect``, clicks, navigation) [ms]."""


def in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in {"1", "true", "yes"}


def unavailable(reason: str) -> None:
    """Skip a browser test for this reason, or fail it in CI."""
    if in_ci():
        pytest.fail(f"{reason}; CI=true requires the browser tests to run", pytrace=False)
    pytest.skip(reason)


@pytest.hookimpl(wrapper=True)
def pytest_make_collect_report(
        collector: pytest.Collector) -> Generator[None, pytest.CollectReport, pytest.CollectReport]:
    """In CI a test module of this folder skipped whole (``pytest.importorskip`` of the
    Playwright client) is a collection failure."""
    report = yield
    if in_ci() and report.skipped and isinstance(collector, pytest.Module):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = (f"{collector.path.name} would be skipped ({reason}); "
                           "CI=true requires the browser tests to run")
    return report


def chromium_path() -> str | None:
    for candidate in (os.environ.get("COSTEER_CHROMIUM"), "/usr/bin/chromium",
                      shutil.which("chromium"), shutil.which("chromium-browser")):
        if candidate and Path(candidate).exists():
            return candidate
    return None


@pytest.fixture(scope="session")
def browser() -> Iterator[object]:
    try:
        import playwright.sync_api as sync_api
    except ImportError:
        unavailable("the Playwright client is not installed (pip install -e '.[test]')")
    path = chromium_path()
    if path is None:
        unavailable("Chromium is not installed (apt-get install chromium)")
    assert path is not None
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
