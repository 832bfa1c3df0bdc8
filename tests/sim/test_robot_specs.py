"""Robot spec files: loading errors with their place, the CLI's exit 2, shipped specs' homes."""

from __future__ import annotations

import numpy as np
import pytest

from costeer.cli import main
from costeer.errors import RobotSpecError
from costeer.motion import KinematicModel
from costeer.robot import load_robot_spec, robot_names, robot_spec
from costeer.robot.models import arm_names

GOOD = """\
name: test_arm
urdf: {example_robot_data: panda_description/urdf/panda.urdf}
arm:
  base_link: panda_link0
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5,
           panda_joint6, panda_joint7]
  home_rad: [-0.49, -0.47, 1.2, -2.6, -2.21, 2.37, 0.56]
  kp: [1500, 1500, 1200, 1200, 400, 400, 200]
  kv: [60, 60, 45, 45, 12, 12, 6]
hand: {link: panda_hand, tool_frame: {xyz: [0, 0, 0.105]}}
fingers:
  joints: [panda_finger_joint1, panda_finger_joint2]
  coupled: true
  open: [0.04, 0.04]
  closed: [0.0, 0.0]
  kp: 2000
  force: 70
mount: {xyz: [0.10, -0.36, 0.62]}
workspace: {lower_m: [0.30, -0.9, 0.45], upper_m: [1.3, 0.9, 1.6]}
"""


def _spec(tmp_path, text: str):
    path = tmp_path / "arm.yaml"
    path.write_text(text)
    return path


def test_a_good_spec_loads_with_its_values(tmp_path):
    spec = load_robot_spec(_spec(tmp_path, GOOD))
    assert spec.name == "test_arm" and spec.hand_link == spec.wrist_link == "panda_hand"
    assert spec.finger_closed == (0.0, 0.0) and spec.finger_mimic
    np.testing.assert_allclose(spec.T_hand_tool.translation_m, [0, 0, 0.105])
    assert (spec.approach_axis, spec.closing_axis) == ("z", "y")
    jaco = robot_spec("jaco_wheelchair")
    assert (jaco.approach_axis, jaco.wrist_link) == ("x", "j2s6s200_link_6")


@pytest.mark.parametrize(("edit", "where", "message"), [
    (("  kv: [60, 60", "  kvv: [60, 60"), ":9:3", "unknown key 'kvv'; valid keys: base_link, "
                                                  "home_rad, joints, kp, kv"),
    (("home_rad: [-0.49, ", "home_rad: ["), ":4:3", "home_rad has 6 values for 7 joints"),
    (("  force: 70\n", ""), ":12:3", "fingers.force: missing required key"),
    (("lower_m: [0.30,", "lower_m: [1.5,"), ":19:12", "upper_m must exceed lower_m"),
    (("mount: {xyz:", "mount: {xyz"), ":18:13", "invalid YAML"),
])
def test_spec_errors_name_file_line_and_column(tmp_path, edit, where, message):
    path = _spec(tmp_path, GOOD.replace(*edit))
    with pytest.raises(RobotSpecError) as err:
        load_robot_spec(path)
    text = str(err.value)
    assert text.startswith(f"{path}{where}"), text
    assert message in text


def test_a_gripper_or_fingers_is_required(tmp_path):
    text = GOOD.split("fingers:")[0] + "mount: {xyz: [0.1, -0.36, 0.62]}\n" \
        + "workspace: {lower_m: [0.3, -0.9, 0.45], upper_m: [1.3, 0.9, 1.6]}\n"
    with pytest.raises(RobotSpecError, match="give hand and fingers"):
        load_robot_spec(_spec(tmp_path, text))


def test_the_library_ships_panda_jaco_and_the_g1():
    assert robot_names() == ["g1", "jaco_wheelchair", "panda_wheelchair"]
    assert arm_names() == ["jaco_wheelchair", "panda_wheelchair"]
    with pytest.raises(RobotSpecError, match="did you mean 'jaco_wheelchair'"):
        robot_spec("jaco_wheelchar")
    with pytest.raises(RobotSpecError, match="'g1' is a humanoid"):
        robot_spec("g1")


@pytest.mark.parametrize("name", arm_names())
def test_home_puts_the_hand_in_the_workspace_clear_of_everything(name):
    """The home posture is where a run starts: inside the spec's own workspace box (the
    executor clamps set-points into it) and free of self-collision."""
    model = KinematicModel.for_robot(name)
    spec = model.description.spec
    T_hand = model.fk(model.nominal_q, spec.hand_link)
    assert spec.workspace_in_world().distance(T_hand) == 0.0, (name, T_hand.translation_m)
    assert not model.in_collision(model.nominal_q)


def _world_with_robot(kitchen, tmp_path, robot: str):
    text = (kitchen / "demo3.yaml").read_text()
    text = text.replace("robot: panda_wheelchair", f"robot: {robot}")
    path = tmp_path / "world.yaml"
    path.write_text(text)
    line = text[: text.index(f"robot: {robot}")].count("\n") + 1
    return path, line


@pytest.mark.parametrize("command", ["plan", "run"])
def test_unknown_robot_is_bad_input_at_the_world_line(capsys, kitchen, tmp_path, command):
    path, line = _world_with_robot(kitchen, tmp_path, "panda_wheelchiar")
    code = main([command, "--world", str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{path}:{line}:" in err
    assert "did you mean 'panda_wheelchair'" in err and "jaco_wheelchair" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("command", ["plan", "run"])
def test_a_frame_on_a_link_the_robot_lacks_is_bad_input(capsys, kitchen, tmp_path, command):
    """Demo 1 written for the Panda (``link: panda_hand``) run with the Jaco: exit 2 at the
    ``robot:`` line, naming the frame's key and the Jaco's links, before any planning."""
    path, line = _world_with_robot(kitchen, tmp_path, "jaco_wheelchair")
    code = main([command, "--world", str(path), "--check"] if command == "plan"
                else [command, "--world", str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{path}:{line}:" in err and ".link: 'panda_hand' is not a link" in err
    assert "j2s6s200_end_effector" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("command", ["plan", "run"])
def test_missing_spec_file_is_bad_input(capsys, kitchen, tmp_path, command):
    path, line = _world_with_robot(kitchen, tmp_path, "robots/missing.yaml")
    code = main([command, "--world", str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{path}:{line}:" in err and "missing.yaml" in err and "not found" in err


def test_a_bad_spec_file_is_reported_at_its_own_line(capsys, kitchen, tmp_path):
    _spec(tmp_path, GOOD.replace("  kp: 2000", "  kp: -1"))
    path, _line = _world_with_robot(kitchen, tmp_path, "arm.yaml")
    code = main(["plan", "--world", str(path)])
    err = capsys.readouterr().err
    assert code == 2
    assert f"{tmp_path / 'arm.yaml'}:16:7:" in err and "fingers.kp" in err
