"""Bad world files get one line naming file:line:col and what was expected (exit 2), and the
fast loader gives the same values as PyYAML's safe loader."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from costeer.cli import main
from costeer.world import load_world


def _plan(capsys, world: Path, cats_dir: Path) -> tuple[int, str]:
    code = main(["plan", "--world", str(world), "--cats", str(cats_dir)])
    out, err = capsys.readouterr()
    return code, (out + err).strip()


def _demo1(kitchen: Path) -> str:
    return (kitchen / "demo1.yaml").read_text()


def _line_col(text: str, needle: str) -> tuple[int, int]:
    offset = text.index(needle)
    return text.count("\n", 0, offset) + 1, offset - (text.rfind("\n", 0, offset) + 1) + 1


def test_a_binary_file_is_not_a_world(capsys, tmp_path, cats_dir) -> None:
    world = tmp_path / "image.yaml"
    world.write_bytes(b"description: x\n\x89PNG\r\n\x1a\n\x00\xff\xfe")
    code, out = _plan(capsys, world, cats_dir)
    assert code == 2 and len(out.splitlines()) == 1
    assert f"{world}:2:1:" in out and "byte 0x89 is not UTF-8" in out


@pytest.mark.parametrize("char", ["\x07", "\x00", "\x1b", "\x7f"])
def test_a_control_character_is_named_with_its_position(capsys, tmp_path, kitchen, cats_dir,
                                                        char) -> None:
    text = _demo1(kitchen).replace("  red_mug:", f"  red{char}_mug:")
    world = tmp_path / "control.yaml"
    world.write_text(text)
    line, col = _line_col(text, char)
    code, out = _plan(capsys, world, cats_dir)
    assert code == 2 and len(out.splitlines()) == 1
    assert f"{world}:{line}:{col}: control character {char!r}" in out


@pytest.mark.parametrize(("old", "new", "key", "needle"), [
    ("xyz: [0.72, -0.40, 0.72]", "xyz: [.nan, -0.40, 0.72]", "instances.red_mug.pose.xyz.0",
     ".nan"),
    ("rpy: [0, 0, 3.1416]", "rpy: [0, 0, -.inf]", "instances.lab_microwave.pose.rpy.2", "-.inf"),
    ("grasp: {xyz: [-0.099, 0.0, 0.05]", "grasp: {xyz: [-0.099, .inf, 0.05]",
     "instances.red_mug.sets.grasp.edan_arm.grasp.xyz.1", ".inf"),
])
def test_a_pose_with_nan_or_inf_is_bad_input(capsys, tmp_path, kitchen, cats_dir, old, new,
                                             key, needle) -> None:
    text = _demo1(kitchen)
    assert old in text
    text = text.replace(old, new, 1)
    world = tmp_path / "nonfinite.yaml"
    world.write_text(text)
    line, col = _line_col(text, needle)
    code, out = _plan(capsys, world, cats_dir)
    assert code == 2 and len(out.splitlines()) == 1
    assert f"{world}:{line}:{col}: {key}: expected a finite number" in out


def test_duplicate_keys_and_recursive_aliases_are_located(capsys, tmp_path, kitchen,
                                                         cats_dir) -> None:
    text = _demo1(kitchen).replace("  red_mug:\n", "  lab_table:\n    class: _table\n"
                                   "  red_mug:\n")
    world = tmp_path / "dup.yaml"
    world.write_text(text)
    line = text.count("\n", 0, text.index("  lab_table:\n    class: _table\n  red")) + 1
    code, out = _plan(capsys, world, cats_dir)
    assert code == 2 and f"{world}:{line}:3: duplicate key 'lab_table'" in out
    world.write_text("classes: &c {_object: *c}\n")
    code, out = _plan(capsys, world, cats_dir)
    assert code == 2 and "alias refers to a value that contains it" in out


def test_the_fast_loader_reads_what_pyyaml_reads(tmp_path, kitchen) -> None:
    # Spellings the fast path does not handle itself go to PyYAML's constructor.
    text = _demo1(kitchen).replace(
        "properties: {radius: 0.035, height: 0.10, mass: 0.25}",
        "properties: {radius: 3.5e-2, height: 0.1_0, mass: +.25, count: 0o17, old: 017, "
        "big: 1_000, hex: 0x1F, sexa: '1:30', t: yes, n: ~, when: 2024-01-02, s: '0.5'}")
    path = tmp_path / "w.yaml"
    path.write_text(text)
    world = load_world(path)
    expected = yaml.safe_load(text)["instances"]["red_mug"]["properties"]
    assert dict(world.instances["red_mug"].properties) == expected
    assert world.instances["red_mug"].properties["old"] == 15  # YAML 1.1 octal
