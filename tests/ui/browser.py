"""Helpers for driving the operator station's page: open it, find panels, wait for text."""

from __future__ import annotations

import re
import time
from collections.abc import Callable

from playwright.sync_api import Page, expect
from tests.ui.conftest import HANG_S

WAIT_S = HANG_S
"""Waits for an event give up after this long: a hang, not slowness [s]."""


def open_station(context, port: int, query: str = "") -> Page:
    page = context.new_page()
    page.goto(f"http://127.0.0.1:{port}/{query}")
    expect(page.get_by_role("button", name="STOP")).to_be_visible()
    # The shim has reported once the server lists this client with a parsed sample.
    return page


def status(page: Page):
    return page.locator("p", has_text="Mode:").first


def click(page: Page, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).first.click()


def expect_status(page: Page, pattern: str) -> None:
    expect(status(page)).to_have_text(re.compile(pattern), timeout=WAIT_S * 1000)


def wait_until(condition: Callable[[], bool], what: str, timeout_s: float = WAIT_S) -> None:
    """Poll ``condition`` until it holds; fail with ``what`` after a generous timeout."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout_s:.0f} s waiting for: {what}")


def focus_scene(page: Page) -> None:
    """Click on the 3-D view so keys go to the page, not to a text field."""
    page.mouse.click(300, 600)


def text_field(page: Page, label: str):
    """viser's text inputs are not tied to their labels: the first input after the label."""
    return page.locator(f"xpath=//p[normalize-space()='{label}']/following::input[1]")
