"""Demo 1's physical work: open the microwave, lift the mug by friction, put it inside."""

from __future__ import annotations

import numpy as np

from costeer.sim import Simulation, build_scene

from .motions import grasp_and_lift, place_in_microwave, press_button


def _mug_only_touches(sim: Simulation, prefix: str) -> bool:
    touching = [c for c in sim.truth.contacts() if "red_mug" in (c.body1, c.body2)]
    others = [c.body2 if c.body1 == "red_mug" else c.body1 for c in touching]
    return bool(others) and all(o.startswith(prefix) for o in others)


def test_grasp_lifts_by_friction_then_the_mug_stays_in_the_microwave(demo1):
    sim = Simulation(build_scene(demo1))
    n_eq = sim.model.neq
    press_button(sim, 5.0)
    grasp_and_lift(sim)
    mug = sim.truth.object_pose("red_mug")
    table_height = sim.scene.objects["lab_table"].params["height"]
    assert mug.translation_m[2] > table_height + 0.05  # lifted 6 cm
    assert _mug_only_touches(sim, "edan_arm/panda_")  # held by the fingers' contacts
    assert sim.model.neq == n_eq and sim.data.eq_active.sum() <= n_eq  # no weld was added
    sim.step(1.0)  # held in the air by friction alone
    assert sim.truth.object_pose("red_mug").translation_m[2] > table_height + 0.05

    place_in_microwave(sim)
    assert sim.truth.is_inside("red_mug", "lab_microwave")
    assert sim.truth.is_on("red_mug", "lab_microwave")
    assert not sim.truth.in_contact("red_mug", "edan_arm")
    placed = sim.truth.object_pose("red_mug")
    sim.step(3.0)
    later = sim.truth.object_pose("red_mug")
    assert sim.truth.is_on("red_mug", "lab_microwave")
    assert np.linalg.norm(later.translation_m - placed.translation_m) < 0.002
