"""A set's frames authored ``relative_to`` another instance: demo 2's table place beside the
microwave (the alternative of the place in front of it) is written in the microwave's frame, so
it follows the microwave in every wide scene, stays on the table's free top, and the place
still touches the table (the set's owner), not the microwave."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from costeer.cat import load_library
from costeer.motion.targets import may_touch
from costeer.sct import generate, to_dict
from costeer.sct.alternatives import variants
from costeer.sct.export import from_dict
from costeer.sim.spread import sample_wide_scene
from costeer.symbolic import plan
from costeer.world import load_world

_GRASP_DEPTH_M = 0.099
"""The mug's axis along hand Z in demo 2's grasp (the held mug's centre from the hand)."""


@pytest.fixture(scope="module")
def library(cats_dir):  # type: ignore[no-untyped-def]
    return load_library(cats_dir)


def _place_states(world, library):  # type: ignore[no-untyped-def]
    """The SCT with the table place grounded as its alternative beside the microwave, and
    that alternative's states."""
    steps = plan(library, world).steps
    place = next(i for i, st in enumerate(steps) if st.action == "_table.place")
    beside = replace(steps[place], sets=(("lab_table", "place", "place_beside_microwave"),))
    assert beside in variants(library, world, steps[place])  # declared in the world file
    steps = (*steps[:place], beside, *steps[place + 1:])
    sct = generate(steps, library, world, goal=world.goal)
    beside_states = [s for s in sct.states if s.action == "_table.place"
                     and s.target.kind == "frame" and s.target.frame is not None
                     and "/place_beside_microwave/" in s.target.frame.name]
    return sct, beside_states


@pytest.mark.parametrize("world_file", ["demo2.yaml", "jaco/demo2.yaml"])
def test_the_place_moves_with_the_microwave_and_touches_the_table(kitchen, library,
                                                                  world_file):
    world = load_world(kitchen / world_file)
    sct, states = _place_states(world, library)
    assert states
    for s in states:
        frame = s.target.frame
        assert frame.anchor == "lab_microwave" and frame.owner == "lab_table"
    lower = next(s for s in states if s.transition.force is not None)
    assert may_touch(lower) == ("lab_table",)  # the touch-down meets the table
    again = from_dict(to_dict(sct))
    assert [s.target.frame.holder for s in again.states if s.target.frame] == \
        [s.target.frame.holder for s in sct.states if s.target.frame]


def _corners_local(points_xy: np.ndarray, centre_xy: np.ndarray, yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    d = points_xy - centre_xy
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


@pytest.mark.parametrize("seed", range(6))
def test_the_placed_mug_stands_on_the_free_table_top_in_wide_scenes(kitchen, library, seed):
    """The mug's footprint (radius + handle) inside the table, beside the microwave's body on
    the side away from its door, wherever the sampler puts the microwave."""
    nominal = load_world(kitchen / "demo2.yaml")
    world = sample_wide_scene(nominal, seed, touching=None).world
    _, states = _place_states(world, library)
    place = next(s for s in states if s.transition.force is not None).target.frame.pose_world
    mug_xy = (place.translation_m + _GRASP_DEPTH_M * place.axis("z"))[:2]
    footprint_m = float(world.instances["red_mug"].properties["radius"]) + 0.03
    table = world.instances["lab_table"]
    half = np.array([table.properties["depth"], table.properties["width"]]) / 2
    on_table = np.abs(mug_xy - table.pose.translation_m[:2])
    assert np.all(on_table + footprint_m <= half)
    mw = world.instances["lab_microwave"]
    R = mw.pose.rotation
    local = _corners_local(mug_xy, mw.pose.translation_m[:2], float(np.arctan2(R[1, 0], R[0, 0])))
    depth, width = (float(mw.properties[k]) for k in ("depth", "width"))
    # beside the body on the control panel's side (+Y): the door hinges on -Y and sweeps the
    # front, so there the mug is off both
    assert local[1] - footprint_m >= width / 2 and abs(local[0]) <= depth / 2
