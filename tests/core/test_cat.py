"""The CAT language: the paper's Listing 2, the effect tally, syntax and validation errors,
and a fuzz test that mutated CAT files only ever raise CatError."""

from __future__ import annotations

import random

import pytest

from costeer.cat import Ref, load_cat, load_library, parse_cat, validate
from costeer.errors import CatError
from costeer.sct import known_operations
from costeer.world import load_world

LISTING_2 = """\
;; Header: declarative action specification in PDDL
(?micro - _microwave ?rob - _manipulator)
@precondition
(and (free ?rob) (enclosed ?micro))
@sets
use micro.sets.open[rob] as rmset
@block.approach_microwave
operation(rob, "move_fingers", rmset.open_hand)
operation(rob.frames.hand, "reach_full_pose", rmset.start_button)
effect = (and (not (free ?rob)))
@block.push_button
operation(rob, "move_fingers", rmset.microwave_pinch)
operation(rmset.fingertip, "reach_position", micro.frames.button_approach, use_constraint = "cone")
operation(rmset.fingertip, "reach_position", micro.frames.button_contact, use_constraint = "line",
          end_effector_force = force_button)
force_button = {axis: "x", value: micro.open_button_force}
effect = (and (not (enclosed ?micro)))
@block.go_back
operation(rob, "move_fingers", rmset.open_hand)
effect = (and (free ?rob))
"""


def test_listing_2_parses_with_the_tally_of_the_spec() -> None:
    cat = parse_cat(LISTING_2, "_microwave.open", "listing2.cat")
    assert [p.variable for p in cat.parameters] == ["?micro", "?rob"]
    assert [p.type for p in cat.parameters] == ["_microwave", "_manipulator"]
    assert str(cat.precondition) == "(and (free ?rob) (enclosed ?micro))"
    assert [b.name for b in cat.blocks] == ["approach_microwave", "push_button", "go_back"]
    assert [str(lit) for lit in cat.effect] == ["(free ?rob)", "(not (enclosed ?micro))"]
    push = cat.blocks[1]
    assert len(push.operations) == 3
    op = push.operations[2]
    assert op.type == "reach_position"
    assert op.keywords["use_constraint"] == "line"
    assert op.keywords["end_effector_force"] == Ref("force_button", ())
    assert str(push.bindings["force_button"]["value"]) == "micro.open_button_force"
    assert str(cat.uses[0].ref) == "micro.sets.open[rob]" and cat.uses[0].alias == "rmset"
    assert op.location is not None and op.location.line == 14


def test_tally_keeps_the_last_block_for_each_atom() -> None:
    text = LISTING_2.replace("effect = (and (free ?rob))",
                             "effect = (and (free ?rob) (enclosed ?micro))")
    cat = parse_cat(text, "_microwave.open")
    assert [str(lit) for lit in cat.effect] == ["(free ?rob)", "(enclosed ?micro)"]


def test_parameters_may_be_preceded_by_a_keyword_line() -> None:
    cat = parse_cat("@parameters\n" + LISTING_2, "_microwave.open")
    assert len(cat.parameters) == 2


def test_the_library_loads_and_validates(kitchen, cats_dir) -> None:
    lib = load_library(cats_dir)
    assert {"_microwave.open", "_container.grasp", "_microwave.place", "_table.place",
            "_microwave.close"} <= set(lib.actions)
    world = load_world(kitchen / "demo1.yaml")
    from costeer.cat import for_world

    assert validate(for_world(lib, world)[0], world, known_operations()) == []


@pytest.mark.parametrize(
    ("old", "new", "where", "words"),
    [
        ('operation(rob, "move_fingers", rmset.open_hand)\neffect = (and (free',
         'operation(rob, "move_fingers" rmset.open_hand)\neffect = (and (free',
         "x.cat:19:31", ["syntax error", "','"]),
        ("(and (free ?rob) (enclosed ?micro))", "(and (free ?rob) (enclosed ?micro)",
         "x.cat:4:1:", ["syntax error: unclosed '('", "the file ends inside it"]),
        ('operation(rob, "move_fingers", rmset.open_hand)\noperation(rob.frames',
         'operation(rob, "move_fingers", rmset.open_hand\noperation(rob.frames',
         "x.cat:8:10:", ["unclosed '('", "'operation' at 9:1 is still inside it", "')'"]),
        ("effect = (and (not (free ?rob)))", "effect = (and (not (free ?rob))",
         "x.cat:10:10:", ["unclosed '('", "the file ends inside it"]),
        ("effect = (and (free ?rob))", "effect = (and (free ?robot))", "x.cat:20:10",
         ["?robot", "not a parameter", "?rob"]),
        ("@block.go_back", "@block.push_button", "x.cat:18:1", ["used twice"]),
        ("rmset.microwave_pinch", "rset.microwave_pinch", "x.cat:12:32",
         ["rset", "did you mean 'rmset'"]),
        ("use micro.sets.open[rob] as rmset", "use mic.sets.open[rob] as rmset",
         "x.cat:6:5", ["must start at a parameter"]),
        ("(?micro - _microwave ?rob - _manipulator)", "(?micro - _microwave ?rob)",
         "x.cat:2:22", ["no type"]),
        ('force_button = {axis: "x",', 'force_button = {axis: "x" "y",', "x.cat:16:",
         ["syntax error"]),
    ],
)
def test_syntax_and_structure_errors_name_file_line_column(old, new, where, words) -> None:
    assert old in LISTING_2
    with pytest.raises(CatError) as info:
        parse_cat(LISTING_2.replace(old, new, 1), "_microwave.open", "x.cat")
    msg = str(info.value)
    assert msg.startswith(where), msg
    for w in words:
        assert w in msg, msg


def test_validation_names_unknown_types_operations_and_keywords(kitchen, tmp_path) -> None:
    world = load_world(kitchen / "demo1.yaml")
    cases = [
        (LISTING_2.replace("?micro - _microwave", "?micro - _oven"), "_oven",
         ["unknown type", "valid classes"]),
        (LISTING_2.replace('"reach_full_pose"', '"reach_full_pos"'), "reach_full_pos",
         ["did you mean 'reach_full_pose'", "valid operation types"]),
        (LISTING_2.replace('use_constraint = "cone"', 'use_constrain = "cone"'),
         "use_constrain", ["no keyword", "valid keywords"]),
    ]
    for text, name, words in cases:
        path = tmp_path / "_microwave.open.cat"
        path.write_text(text)
        from costeer.cat import CatLibrary

        lib = CatLibrary.of([load_cat(path)])
        with pytest.raises(CatError) as info:
            validate(lib, world, known_operations())
        msg = str(info.value)
        assert str(path) in msg and name in msg, msg
        for w in words:
            assert w in msg, msg


def test_a_predicate_only_the_world_uses_is_a_warning(kitchen) -> None:
    from costeer.world import parse_world

    text = (kitchen / "demo1.yaml").read_text().replace("  - (free edan_arm)",
                                                        "  - (free edan_arm)\n  - (fre edan_arm)")
    world = parse_world(text, "w.yaml")
    from costeer.cat import for_world

    lib = for_world(load_library(kitchen / "cats"), world)[0]
    warnings = validate(lib, world, known_operations())
    assert len(warnings) == 1 and "'fre'" in warnings[0]
    line = text.splitlines().index("  - (fre edan_arm)") + 1
    assert warnings[0].startswith(f"w.yaml:{line}:5: predicate 'fre'"), warnings[0]


_MUTATIONS = ["(", ")", "{", "}", "[", "]", ",", "=", '"', "?", "@", "@block.x", ".", ":",
              "\n", " ", "-", "operation", "effect", "use", "as", "1e", ";;", "#", "\\"]


@pytest.mark.parametrize("seed", range(300))
def test_random_mutations_only_raise_cat_errors(seed: int) -> None:
    rng = random.Random(seed)
    text = LISTING_2
    for _ in range(rng.randint(1, 4)):
        i = rng.randrange(len(text))
        kind = rng.random()
        if kind < 0.4:
            text = text[:i] + text[i + rng.randint(1, 5):]
        elif kind < 0.8:
            text = text[:i] + rng.choice(_MUTATIONS) + text[i:]
        else:
            j = rng.randrange(len(text))
            text = text[:i] + text[j:j + rng.randint(1, 20)] + text[i:]
    try:
        parse_cat(text, "_microwave.open", "fuzz.cat")
    except CatError as exc:
        assert str(exc).startswith("fuzz.cat"), str(exc)


def test_a_world_without_the_action_class_does_not_use_the_action(kitchen) -> None:
    from costeer.cat import for_world
    from costeer.pipeline import load_inputs

    lib = load_library(kitchen / "cats")
    assert "_bottle.pour" in lib.actions
    world = load_world(kitchen / "demo1.yaml")
    narrowed, notes = for_world(lib, world)
    assert "_bottle.pour" not in narrowed.actions and "_microwave.open" in narrowed.actions
    unused = sorted(a for a in lib.actions if a.split(".")[0] not in world.classes)
    assert "_bottle.pour" in unused and "_drawer_unit.close" in unused
    # the humanoid's actions: their own class is declared, their robot's (_humanoid) is not
    humanoid = ["_container.reach", "_table.walk_to"]
    assert not set(humanoid) & set(narrowed.actions) and not set(humanoid) & set(unused)
    # one note per action the world has no class for
    assert len(notes) == len(unused) + len(humanoid)
    assert any("'_table.walk_to' is not used" in n and "no class '_humanoid'" in n
               for n in notes)
    assert any("'_bottle.pour' is not used" in n and "no class '_bottle'" in n for n in notes)
    _w, loaded, warnings = load_inputs(kitchen / "demo1.yaml", kitchen / "cats")
    assert set(loaded.actions) == set(narrowed.actions) and warnings == []
    _pour_world, pour_lib, _ = load_inputs(kitchen / "pour.yaml", kitchen / "cats")
    assert "_bottle.pour" in pour_lib.actions and "_microwave.open" not in pour_lib.actions
