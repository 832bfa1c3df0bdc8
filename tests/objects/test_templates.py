"""Object templates: the format's checks, parameter resolution, lookup and the world's view."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest

from costeer.errors import WorldError
from costeer.geometry import Pose
from costeer.objects import (
    Expr,
    ExprError,
    TemplateLibrary,
    object_models,
    parse_template,
    resolve,
    with_templates,
)
from costeer.world import FrameSpec, Instance, load_world
from costeer.world.load import MAX_DEPTH

ROOT = Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "library" / "kitchen"
SHIPPED = TemplateLibrary.from_folders([ROOT / "library" / "objects"])

MINIMAL = """\
class: _crate
parameters:
  side: {default: 0.2, min: 0.1, max: 0.5, unit: m}
derived:
  half: side / 2
links:
  body:
    shapes:
      hull: {box: [side, side, side], xyz: [0, 0, half]}
"""


def test_the_shipped_templates_are_the_kitchen_classes_and_the_furniture() -> None:
    assert sorted(SHIPPED.templates) == ["_bottle", "_cupboard", "_drawer_unit", "_microwave",
                                         "_mug", "_table"]


def test_expressions_are_arithmetic_over_names_only() -> None:
    assert Expr("0.7 * f / s").value({"f": 4.0, "s": 0.006}) == pytest.approx(466.6667, 1e-4)
    assert Expr("radians(90) - pi / 2").value({}) == pytest.approx(0.0)
    assert Expr("latch or hinge < 0.1", condition=True).holds({"latch": 0.0, "hinge": 0.05})
    for bad in ("__import__('os').system('true')", "x.real", "x ** 2", "[1, 2]", "'a'",
                "lambda: 1", "x if y else z", "open('f')"):
        with pytest.raises(ExprError, match=r"not allowed|unknown function"):
            Expr(bad)
    with pytest.raises(ExprError, match="not allowed"):
        Expr("a < b")  # comparisons only in a fact's condition
    with pytest.raises(ExprError, match="did you mean 'width'"):
        Expr("widht / 2").value({"width": 1.0})
    with pytest.raises(ExprError, match="division by zero"):
        Expr("1 / (w - w)").value({"w": 1.0})


def _error(text: str) -> str:
    with pytest.raises(WorldError) as info:
        parse_template(text, "crate.yaml")
    return str(info.value)


def test_format_errors_name_the_file_line_and_column() -> None:
    assert _error(MINIMAL.replace("shapes:", "shapez:")).startswith(
        "crate.yaml:8:5: links.body.shapez: unknown key 'shapez'; valid keys:")
    assert _error(MINIMAL.replace("side / 2", "sied / 2")).startswith(
        "crate.yaml:5:9: derived.half: unknown name 'sied'")
    assert "did you mean 'side'" in _error(MINIMAL.replace("side / 2", "sied / 2"))
    assert _error(MINIMAL.replace("box:", "cube:")).startswith(
        "crate.yaml:9:14: links.body.shapes.hull.cube: unknown key")
    assert "unknown parent 'bdy'" in _error(MINIMAL + "  lid:\n    parent: bdy\n")
    assert "default 0.7 is outside" in _error(MINIMAL.replace("default: 0.2", "default: 0.7"))
    assert "unknown joint type 'rotary'" in _error(
        MINIMAL + "  lid:\n    parent: body\n    joint: {name: j, type: rotary}\n")
    assert "crate.yaml:1:1" in _error("- just a list\n")
    assert "unknown function 'eval'" in _error(MINIMAL.replace("side / 2", "eval('1')"))


def test_bad_yaml_is_located_as_in_a_world_file() -> None:
    # templates are read by the world loader's YAML reader: the same checks and positions
    assert _error(MINIMAL + "class: again\n").startswith("crate.yaml:")
    assert "duplicate key 'class'" in _error(MINIMAL + "class: again\n")
    assert _error("class: crate\nlinks: &l {body: *l}\n").startswith("crate.yaml:2:")
    assert "alias refers to a value that contains it" in _error(
        "class: crate\nlinks: &l {body: *l}\n")
    assert "a mapping key must be a plain value" in _error("? [1]\n: x\n")
    assert f"{MAX_DEPTH} levels" in _error("class: crate\nlinks: " + "[" * 150 + "]" * 150)


def test_cross_references_are_checked_at_load() -> None:
    hinge = ("  lid:\n    parent: body\n    joint: {name: lid_hinge, type: hinge, "
             "range: [0, 1.5]}\n")
    ok = parse_template(MINIMAL + hinge + "facts:\n  open: {holds: lid_hinge > 0.5}\n")
    assert ok.facts[0].predicate == "open"
    assert "unknown name 'lid_hinj'" in _error(
        MINIMAL + hinge + "facts:\n  open: {holds: lid_hinj > 0.5}\n")
    assert "unknown joint 'nope'" in _error(
        MINIMAL + hinge + "mechanisms:\n  l: {type: latch, joint: nope, release: lid_hinge, "
        "release_at: 1, arm_above: 1, catch_below: 0.1}\n")
    assert "only the root link may have a free joint" in _error(
        MINIMAL + "  lid:\n    parent: body\n    joint: {name: f, type: free}\n")
    assert "unknown frame 'grip'" in _error(MINIMAL + "  lid:\n    parent: body\n    frame: grip\n")


def test_properties_set_parameters_within_their_range(kitchen: Path) -> None:
    world = load_world(kitchen / "demo1.yaml")
    micro = world.instances["lab_microwave"]
    template = SHIPPED.templates["_microwave"]
    model = resolve(template, micro)
    assert model.params["button_k"] == pytest.approx(0.7 * 4.0 / 0.006)
    assert model.joint("door_hinge").range == (0.0, pytest.approx(math.radians(95)))
    wide = replace(micro, properties={**micro.properties, "width": 2.0})
    with pytest.raises(WorldError, match=r"'lab_microwave'.*'width' = 2.0 is outside "
                                         r"\[0.3, 0.9\] m \(template .*microwave.yaml:15:3\)"):
        resolve(template, wide, "demo1.yaml")
    heavy = replace(micro, properties={**micro.properties, "door_mass": "heavy"})
    with pytest.raises(WorldError, match=r"property 'door_mass' must be a number \[kg\]"):
        resolve(template, heavy)
    # the world file's button_contact (its own frame) moves the button
    assert model.frames["button_contact"].isclose(micro.frames["button_contact"].offset)


def test_world_frames_and_properties_win_over_the_templates(kitchen: Path) -> None:
    world = load_world(kitchen / "pour.yaml")
    bottle = world.instances["green_bottle"]
    bare = replace(bottle, frames={}, properties={"mass": 0.35})
    world2 = with_templates(replace(world, instances={**world.instances, "green_bottle": bare}))
    seen = world2.instances["green_bottle"]
    assert seen.frames["tip"].offset.isclose(Pose.from_xyz_rpy([0, 0, 0.15 + 0.05]))
    assert seen.properties["mass"] == 0.35 and seen.properties["radius"] == 0.032
    moved = replace(bottle, frames={"tip": FrameSpec("tip", Pose.from_xyz_rpy([0, 0, 0.3]))})
    world3 = with_templates(replace(world, instances={**world.instances, "green_bottle": moved}))
    assert world3.instances["green_bottle"].frames["tip"].offset.translation_m[2] == 0.3


def test_a_subclass_uses_its_nearest_ancestors_template(kitchen: Path) -> None:
    world = load_world(kitchen / "demo1.yaml")
    classes = {**world.classes, "_cup": "_mug", "_espresso_cup": "_cup"}
    mug = replace(world.instances["red_mug"], class_name="_espresso_cup")
    world = replace(world, classes=classes, instances={**world.instances, "red_mug": mug})
    assert object_models(world)["red_mug"].class_name == "_mug"


def test_a_placed_instance_without_template_is_an_error_a_symbolic_one_is_not(tmp_path) -> None:
    text = (KITCHEN / "demo1.yaml").read_text()
    text = text.replace("  _mug: _container\n", "  _mug: _container\n  _toaster: _object\n"
                        "  _token: _object\n")
    text = text.replace("instances:\n", "instances:\n  coin: {class: _token}\n"
                        "  toaster:\n    class: _toaster\n    pose: {xyz: [0.8, 0.3, 0.72]}\n", 1)
    path = tmp_path / "toaster.yaml"
    path.write_text(text)
    world = load_world(path)
    with pytest.raises(WorldError) as info:
        object_models(world)
    message = str(info.value)
    line = text.splitlines().index("  toaster:") + 1
    assert message.startswith(f"{path}:{line}: instance 'toaster' of class '_toaster'")
    assert "valid templates: _bottle, _cupboard, _drawer_unit, _microwave, _mug, _table" in message
    assert "coin" not in object_models(_without(world, "toaster"))


def _without(world, name):
    return replace(world, instances={k: v for k, v in world.instances.items() if k != name})


def test_a_template_beside_the_world_file_is_found_first(tmp_path) -> None:
    (tmp_path / "objects").mkdir()
    (tmp_path / "objects" / "crate.yaml").write_text(MINIMAL)
    (tmp_path / "w.yaml").write_text(
        "classes: {_object: null, _crate: _object}\n"
        "instances:\n  c: {class: _crate, pose: {xyz: [1, 0, 0]}, properties: {side: 0.3}}\n")
    world = load_world(tmp_path / "w.yaml")
    model = object_models(world)["c"]
    assert model.links[0].shapes[0].size_m == (0.3, 0.3, 0.3)
    assert Instance  # the public types are importable together


def test_the_root_link_is_the_instance_frame_and_meshes_must_exist() -> None:
    assert "the root link is the instance's frame" in _error(
        MINIMAL.replace("  body:\n", "  body:\n    xyz: [0, 0, 1]\n"))
    assert "no mesh file 'hull.stl'" in _error(MINIMAL.replace("box: [side, side, side]",
                                                                "mesh: hull.stl"))


def test_the_documented_example_loads_and_simulates(tmp_path) -> None:
    import re

    from costeer.sim import Simulation, build_scene
    from costeer.sim.facts import facts_from_truth

    doc = (ROOT / "docs" / "object-templates.md").read_text()
    section = doc.split("## A complete example", 1)[1]
    block = re.search(r"```yaml\n(.*?)```", section, re.S).group(1)
    (tmp_path / "objects").mkdir()
    (tmp_path / "objects" / "crate.yaml").write_text(block)
    (tmp_path / "w.yaml").write_text(
        "classes: {_object: null, _crate: _object}\n"
        "instances:\n  c: {class: _crate, pose: {xyz: [1, 0, 0]}}\ninit: ['(open c)']\n")
    sim = Simulation(build_scene(load_world(tmp_path / "w.yaml")))
    sim.step(1.0)  # the detent holds the lid open against its closing spring
    assert sim.truth.joint_position("c", "lid_hinge") > math.radians(95)
    assert "(open c)" in {str(a) for a in facts_from_truth(sim)}
    assert sim.frame_pose("c/lid_handle").translation_m[2] == pytest.approx(0.30)
