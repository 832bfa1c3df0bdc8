"""In the browser: the perception views come on request, and a click on the mug fits it."""

from __future__ import annotations

import re

import numpy as np
from playwright.sync_api import expect
from tests.ui.browser import click, open_station, wait_until


def _pixel_of(station, cid: int, page, point: np.ndarray) -> tuple[float, float]:
    """Where ``point`` shows in the page's 3-D view (the client's own camera, OpenCV axes)."""
    from costeer.geometry import matrix_from_quat

    camera = station.server.get_clients()[cid].camera
    R = matrix_from_quat(camera.wxyz)
    p = R.T @ (point - camera.position)
    t = np.tan(camera.fov / 2)
    u = 0.5 + p[0] / p[2] / (2 * t * camera.aspect)
    v = 0.5 + p[1] / p[2] / (2 * t)
    box = page.locator("canvas").first.bounding_box()
    return box["x"] + u * box["width"], box["y"] + v * box["height"]


def test_views_and_a_fit_from_a_click_in_the_view(browser, station) -> None:
    page = open_station(browser, station.port)
    wait_until(lambda: len(station.server.get_clients()) > 0, "the client to connect")
    cid = max(station.server.get_clients())
    click(page, "Take control")
    wait_until(lambda: station.lock.holds(cid), "control")
    truth = station.session.sim.body_pose("red_mug")
    wrong = truth @ type(truth).from_xyz_rpy([0.07, 0.05, 0.0])
    station.move_instance(cid, "red_mug", wrong)  # the world file was off by 8.6 cm
    page.get_by_text("Perception", exact=True).click()
    click(page, "Head image")
    expect(page.get_by_text(re.compile(r"head image 512x272 q50: [\d,]+ B"))).to_be_visible()
    click(page, "Point cloud")
    expect(page.get_by_text(re.compile(r"point cloud \([\d,]+ points\): [\d,]+ B"))).to_be_visible()
    page.locator("xpath=//p[normalize-space()='Fit object']/following::input[1]").click()
    page.get_by_role("option", name="red_mug").click()
    click(page, "Fit from a click")
    expect(page.get_by_text("Click red_mug in the 3-D view.")).to_be_visible()
    x, y = _pixel_of(station, cid, page, truth.translation_m + np.array([0.0, 0.0, 0.06]))
    page.mouse.click(x, y)
    expect(page.get_by_text(re.compile(r"red_mug at \(.*inliers"))).to_be_visible()
    assert np.linalg.norm(station.session.world.instance("red_mug").pose.translation_m
                          - truth.translation_m) > 0.08  # not yet accepted
    click(page, "Accept fit")
    wait_until(lambda: np.linalg.norm(station.session.world.instance("red_mug").pose.translation_m
                                      - truth.translation_m) < 0.006, "the fit in the world")
    page.close()
