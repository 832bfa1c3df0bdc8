"""A third arm from example-robot-data that the library does not ship: a UR5 whose gripper
is described in its spec (tests/sim/third_arm.py), in a world whose ``robot:`` is the spec's
path. Its meshes (Collada visuals, STL collisions) must convert without a rotation."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from costeer.cli import main
from costeer.robot import prepare
from costeer.robot.meshes import mesh_bounds

from .third_arm import write_ur5


@pytest.fixture(scope="module")
def ur5(tmp_path_factory):
    return write_ur5(tmp_path_factory.mktemp("ur5"))


def test_ur5_prepares_with_its_gripper_and_meshes_that_line_up(ur5):
    d = prepare(str(ur5["spec"]))
    assert d.finger_joints == ("gripper_finger_left_joint", "gripper_finger_right_joint")
    assert d.finger_open == (0.04, 0.04) and d.finger_closed == (0.0, 0.0)
    assert d.hand_link == "gripper_palm" and d.finger_mimic
    root = ET.parse(d.urdf_path).getroot()
    assert "world" not in {link.get("name") for link in root.findall("link")}
    checked = 0
    for link in root.findall("link"):
        files = {tag: [d.directory / m.get("filename") for el in link.findall(tag)
                       for m in el.iter("mesh")] for tag in ("visual", "collision")}
        if not files["visual"] or not files["collision"]:
            continue
        # A Collada visual read with the wrong up axis is 90 degrees off its collision mesh:
        # the bounds differ by centimetres. Converted right, they agree within 1 cm.
        gap = np.max(np.abs(mesh_bounds(files["visual"]) - mesh_bounds(files["collision"])))
        assert gap < 0.01, (link.get("name"), gap)
        checked += 1
    assert checked >= 6  # base, shoulder, upper arm, forearm, wrists 1-3


def test_ur5_world_plans_and_checks(capsys, ur5):
    code = main(["plan", "--world", str(ur5["demo3"]), "--check", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["check"]["ok"]


@pytest.mark.slow
@pytest.mark.parametrize("demo", ["demo1", "demo2"])
def test_ur5_checks_demos_1_and_2(capsys, ur5, demo):
    # Demo 2's world has the UR5's own level grasp and places (third_arm.UR5_DEMO2_SETS): with
    # the Panda's 15-degree tilted grasp of library/kitchen/demo2.yaml this check rejects.
    code = main(["plan", "--world", str(ur5[demo]), "--check", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["check"]["ok"]


@pytest.mark.slow
def test_ur5_opens_the_microwave_in_mujoco(capsys, ur5):
    code = main(["run", "--world", str(ur5["demo3"]), "--autonomy", "auto", "--json"])
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert code == 0
    assert out["success"] and out["physics_agrees"] and out["recoveries"] == 0
    assert "(enclosed lab_microwave)" not in out["final_facts"]
