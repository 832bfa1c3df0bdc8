"""A user's template simulates without Python: a drawer on a slide with a detent, its fact."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from costeer.world import load_world

DRAWER = """
class: _drawer_box
parameters:
  hold_force: {default: 3.0, min: 0.0, max: 20.0, unit: N}
links:
  cabinet:
    shapes:
      base: {box: [0.4, 0.4, 0.02], xyz: [0, 0, 0.01]}
  drawer:
    parent: cabinet
    xyz: [0, 0, 0.1]
    joint: {name: slide, type: slide, axis: [1, 0, 0], range: [0, 0.3], damping: 2.0}
    shapes:
      tray: {box: [0.3, 0.3, 0.05], mass_kg: 1.0}
mechanisms:
  click: {type: detent, joint: slide, at: 0, width: 0.01, force: hold_force}
facts:
  open:
    holds: slide > 0.1
    if_true: {joints: {slide: 0.2}}
"""

WORLD = """
classes: {_object: null, _drawer_box: _object}
instances:
  box1: {class: _drawer_box, pose: {xyz: [1, 0, 0]}}
init: []
"""


@pytest.fixture()
def sim(tmp_path: Path):
    from costeer.sim import Simulation, build_scene

    (tmp_path / "objects").mkdir()
    (tmp_path / "objects" / "drawer.yaml").write_text(DRAWER)
    (tmp_path / "w.yaml").write_text(WORLD)
    return Simulation(build_scene(load_world(tmp_path / "w.yaml")))


def _pull(sim, force_n: float, duration_s: float = 1.0) -> float:
    body = sim.model.body("box1/drawer").id
    sim.data.xfrc_applied[body, :3] = [force_n, 0.0, 0.0]
    sim.step(duration_s)
    sim.data.xfrc_applied[body, :3] = 0.0
    return sim.truth.joint_position("box1", "slide")


def test_the_detent_holds_a_gentle_pull_and_gives_way_to_a_firm_one(sim) -> None:
    from costeer.sim.facts import facts_from_truth

    assert sim.truth.joint_position("box1", "slide") == 0.0
    assert not any(a.predicate == "open" for a in facts_from_truth(sim))
    held = _pull(sim, 1.0)  # a step pull: it overshoots to twice its rest, still short
    assert 0.0 < held < 0.005  # pulled against the detent, not past its peak
    sim.step(1.0)
    assert sim.truth.joint_position("box1", "slide") < 1e-3  # pulled back in
    opened = _pull(sim, 6.0)
    assert opened > 0.1
    assert any(str(a) == "(open box1)" for a in facts_from_truth(sim))


def test_the_initial_facts_set_the_start_and_the_detent_force_is_data(tmp_path) -> None:
    from costeer.sim import Simulation, build_scene
    from costeer.sim.mechanisms import Detent

    (tmp_path / "objects").mkdir()
    (tmp_path / "objects" / "drawer.yaml").write_text(DRAWER)
    (tmp_path / "w.yaml").write_text(WORLD.replace("init: []", "init: ['(open box1)']")
                                     .replace("pose: {xyz: [1, 0, 0]}",
                                              "pose: {xyz: [1, 0, 0]}, properties: "
                                              "{hold_force: 7.5}"))
    sim = Simulation(build_scene(load_world(tmp_path / "w.yaml")))
    assert sim.truth.joint_position("box1", "slide") == pytest.approx(0.2)
    detent = sim.detents[0]
    assert isinstance(detent, Detent) and detent.force == 7.5
    forces = [detent.generalized_force(q) for q in np.linspace(-0.02, 0.02, 41)]
    assert max(forces) == pytest.approx(7.5) and min(forces) == pytest.approx(-7.5)
    assert detent.generalized_force(0.0) == 0.0 and detent.generalized_force(0.011) == 0.0
