"""Every loader reads its file the same way: a missing file or one that is not UTF-8 text is
bad input naming the file (and the line and column of the first bad byte), never a
traceback (``costeer.errors.read_source``)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from costeer.cat.load import load_cat
from costeer.comms.link.schedule import load_schedule
from costeer.comms.shaper.config import load_shaper_config
from costeer.errors import CatError, InputError, RobotSpecError, WorldError
from costeer.objects import load_template
from costeer.robot import load_robot_spec
from costeer.world import load_world

LOADERS: list[tuple[str, Callable[[Path], object], type[InputError], str]] = [
    ("world.yaml", load_world, WorldError, "world file"),
    ("grasp.cat", load_cat, CatError, "CAT file"),
    ("mug.yaml", load_template, WorldError, "object template"),
    ("arm.yaml", load_robot_spec, RobotSpecError, "robot spec"),
    ("shaper.yaml", load_shaper_config, InputError, "shaper config"),
    ("bands.yaml", load_schedule, InputError, "schedule"),
]


@pytest.mark.parametrize(("name", "load", "error", "what"), LOADERS)
def test_a_missing_file_is_bad_input_naming_it(tmp_path: Path, name: str,
                                               load: Callable[[Path], object],
                                               error: type[InputError], what: str) -> None:
    path = tmp_path / name
    with pytest.raises(error, match=f"cannot read {what}: No such file") as info:
        load(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize(("name", "load", "error", "what"), LOADERS)
def test_binary_bytes_are_located_at_the_first_bad_byte(tmp_path: Path, name: str,
                                                        load: Callable[[Path], object],
                                                        error: type[InputError],
                                                        what: str) -> None:
    path = tmp_path / name
    path.write_bytes(b"a: 1\nbb: \xff\xfe\n")
    with pytest.raises(error, match="byte 0xff is not UTF-8") as info:
        load(path)
    assert f"{path}:2:5" in str(info.value) and what in str(info.value)
