"""World files: the shipped demos load; bad files give file:line:col errors."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.errors import WorldError
from costeer.world import (
    Atom,
    Fingers,
    FrameSpec,
    WorldState,
    frame_in_world,
    load_world,
    parse_world,
)

SPEC_EXAMPLE = """\
classes:
  _object: null
  _manipulator: _object
  _surface: _object
  _table: _surface
  _microwave: _surface
  _container: _object
  _mug: _container

instances:
  edan_arm:
    class: _manipulator
    robot: panda_wheelchair
    frames:
      hand: {link: panda_hand}
  lab_table:
    class: _table
    pose: {xyz: [0.7, 0.0, 0.0], rpy: [0, 0, 0]}
    properties: {height: 0.72}
  lab_microwave:
    class: _microwave
    pose: {xyz: [0.8, 0.35, 0.72], rpy: [0, 0, 3.1416]}
    properties:
      open_button_force: 4.0
    frames:
      button_approach: {xyz: [0.25, 0.18, 0.20], rpy: [0, 1.5708, 0]}
      button_contact:  {xyz: [0.21, 0.18, 0.20], rpy: [0, 1.5708, 0]}
    sets:
      open:
        edan_arm:
          open_hand: {fingers: [0.04, 0.04]}
          microwave_pinch: {fingers: [0.0, 0.0]}
          start_button: {xyz: [0.40, 0.18, 0.20], rpy: [0, 1.5708, 0], relative_to: lab_microwave}
          fingertip: {link: panda_hand, xyz: [0, 0, 0.105]}
  red_mug:
    class: _mug
    pose: {xyz: [0.6, -0.1, 0.72], rpy: [0, 0, 0]}

init:
  - (free edan_arm)
  - (enclosed lab_microwave)
  - (on red_mug lab_table)

goal: (on red_mug lab_microwave)
"""


def test_spec_example_loads() -> None:
    w = parse_world(SPEC_EXAMPLE, "spec.yaml")
    assert set(w.instances) == {"edan_arm", "lab_table", "lab_microwave", "red_mug"}
    assert w.is_subclass("_mug", "_container") and not w.is_subclass("_table", "_container")
    assert [i.name for i in w.instances_of("_surface")] == ["lab_table", "lab_microwave"]
    assert Atom("free", ("edan_arm",)) in w.init
    mw = w.instance("lab_microwave")
    entry = mw.sets["open"]["edan_arm"]
    assert isinstance(entry["open_hand"], Fingers) and entry["open_hand"].values == (0.04, 0.04)
    assert isinstance(entry["fingertip"], FrameSpec) and entry["fingertip"].link == "panda_hand"
    assert mw.properties["open_button_force"] == 4.0
    # A frame relative to the microwave moves with it: its z axis is the microwave's -x.
    contact = frame_in_world(w, mw, mw.frames["button_contact"])
    assert np.allclose(contact.translation_m, [0.8 - 0.21, 0.35 - 0.18, 0.92], atol=1e-3)
    assert np.allclose(contact.axis("z"), [-1, 0, 0], atol=1e-3)


def test_demo_worlds_share_instances_and_differ_in_state(kitchen) -> None:
    worlds = [load_world(kitchen / f"demo{i}.yaml") for i in (1, 2, 3)]
    for w in worlds:
        assert {i.name for i in w.robots} == {"edan_arm"}
        assert set(w.instances) == {"edan_arm", "lab_table", "lab_microwave", "red_mug"}
    d1, d2, d3 = worlds
    assert str(d1.goal) == "(on red_mug lab_microwave)"
    assert str(d2.goal) == "(on red_mug lab_table)"
    assert str(d3.goal) == "(not (enclosed lab_microwave))"
    assert Atom("on", ("red_mug", "lab_microwave")) in d2.init
    # one microwave, described alike in demos 1 and 2 (its alternative sets included)
    assert d1.instance("lab_microwave") == d2.instance("lab_microwave")


def test_world_state_applies_deletes_then_adds(kitchen) -> None:
    w = load_world(kitchen / "demo1.yaml")
    s = WorldState.initial(w)
    from costeer.world import Literal

    free = Atom("free", ("edan_arm",))
    s2 = s.apply([Literal(free, False), Literal(free, True)])
    assert free in s2.facts and free in s.facts
    s3 = s.apply([Literal(free, False)])
    assert free not in s3.facts and free in s.facts  # the original is unchanged


@pytest.mark.parametrize(
    ("text", "where", "words"),
    [
        (SPEC_EXAMPLE.replace("class: _mug", "class: _mugg"), ":36:12:", ["_mugg", "_mug"]),
        (SPEC_EXAMPLE.replace("- (on red_mug lab_table)", "- (on red_mugg lab_table)"),
         ":42:9:", ["red_mugg", "did you mean 'red_mug'"]),
        (SPEC_EXAMPLE.replace("goal: (on red_mug lab_microwave)", "goal: (on red_mug oven)"),
         ":44:19:", ["oven", "valid instances"]),
        (SPEC_EXAMPLE.replace("    properties: {height: 0.72}", "    propertys: {height: 0.72}"),
         ":19:", ["propertys"]),
        (SPEC_EXAMPLE.replace("xyz: [0.7, 0.0, 0.0]", "xyz: [0.7, 0.0]"), ":18:", ["xyz"]),
        (SPEC_EXAMPLE.replace("_table: _surface", "_table: _surfac"), ":5:", ["_surfac"]),
        (SPEC_EXAMPLE.replace("goal: (on red_mug lab_microwave)", "goal: (on red_mug"),
         ":44:7:", ["not closed"]),
        (SPEC_EXAMPLE.replace("relative_to: lab_microwave", "relative_to: microwave"),
         ":33:85:", ["microwave", "valid names"]),
        (SPEC_EXAMPLE + "classes: {}\n", ":45:1:", ["duplicate key"]),
        ("instances: [\n", ":", ["invalid YAML"]),
    ],
)
def test_bad_world_files_name_the_place(text: str, where: str, words: list[str]) -> None:
    with pytest.raises(WorldError) as info:
        parse_world(text, "bad.yaml")
    msg = str(info.value)
    assert msg.startswith("bad.yaml" + where), msg
    for w in words:
        assert w in msg, msg


def test_missing_file_is_a_world_error(tmp_path) -> None:
    with pytest.raises(WorldError, match="cannot read"):
        load_world(tmp_path / "nope.yaml")
