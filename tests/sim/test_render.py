"""Offscreen rendering: the scene is drawn, and the red mug is in the picture."""

from __future__ import annotations

from costeer.sim import Simulation, build_scene
from costeer.sim.render import render_image, render_png


def test_render_shows_the_scene(demo1, tmp_path):
    sim = Simulation(build_scene(demo1))
    image = render_image(sim, width=640, height=480)
    assert image.shape == (480, 640, 3)
    assert image.std() > 20
    red = (image[..., 0] > 120) & (image[..., 1] < 60) & (image[..., 2] < 60)
    assert red.sum() > 40  # the mug (about 64 pixels at this size in demo 1)
    path = render_png(sim, tmp_path / "scene.png", width=160, height=120)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
