"""The humanoid as a robot spec: library/robots/g1.yaml read into a HumanoidSpec, its errors
at file:line:col, and arms and humanoids told apart."""

from __future__ import annotations

import pytest

from costeer.errors import RobotSpecError
from costeer.robot.humanoid_spec import HumanoidSpec, load_humanoid_spec
from costeer.robot.models import any_robot_spec, humanoid_spec, robot_spec, robots_dir

G1_YAML = robots_dir() / "g1.yaml"


def test_the_g1_spec_gives_the_facts_the_planners_use() -> None:
    spec = humanoid_spec("g1")
    assert isinstance(spec, HumanoidSpec) and spec.base_link == "pelvis"
    assert spec.feet == ("left_ankle_roll_link", "right_ankle_roll_link")
    assert len(spec.sole_corners_m) == 4 and spec.sole_depth_m == pytest.approx(0.035)
    assert spec.hand("right").link == "right_wrist_yaw_link"
    assert spec.hand_of_link("left_wrist_yaw_link") == "left"
    assert spec.hand_of_link("pelvis") is None
    assert dict(spec.standing)["left_knee_joint"] == pytest.approx(0.7)
    with pytest.raises(RobotSpecError, match=r"no hand 'middle'.*left, right"):
        spec.hand("middle")


def test_the_humanoid_package_uses_the_library_spec() -> None:
    from costeer.humanoid import G1

    assert G1 == humanoid_spec("g1")


def test_arms_and_humanoids_are_told_apart() -> None:
    assert isinstance(any_robot_spec("g1"), HumanoidSpec)
    assert not isinstance(any_robot_spec("panda_wheelchair"), HumanoidSpec)
    with pytest.raises(RobotSpecError, match="'g1' is a humanoid"):
        robot_spec("g1")
    with pytest.raises(RobotSpecError, match="not a humanoid"):
        humanoid_spec("panda_wheelchair")


def _spec(tmp_path, text: str):
    path = tmp_path / "biped.yaml"
    path.write_text(text)
    return path


def test_an_unknown_key_names_its_place_and_the_valid_keys(tmp_path) -> None:
    text = G1_YAML.read_text().replace("    depth_m: 0.035", "    depth: 0.035")
    path = _spec(tmp_path, text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "depth: 0.035" in s)
    with pytest.raises(RobotSpecError) as err:
        load_humanoid_spec(path)
    msg = str(err.value)
    assert f"biped.yaml:{line}:5" in msg and "feet.sole" in msg
    assert "valid keys: corners_m, depth_m" in msg


def test_a_missing_hand_and_bad_values_are_reported(tmp_path) -> None:
    text = G1_YAML.read_text()
    no_left = text.replace("  left: {link: left_wrist_yaw_link, palm_point_m: [0.1, 0.0, 0.0]}\n",
                           "")
    with pytest.raises(RobotSpecError, match=r"hands\.left: missing required key"):
        load_humanoid_spec(_spec(tmp_path, no_left))
    same = text.replace("right: right_ankle_roll_link", "right: left_ankle_roll_link")
    with pytest.raises(RobotSpecError, match="the same link"):
        load_humanoid_spec(_spec(tmp_path, same))
    negative = text.replace("stance_width_m: 0.24", "stance_width_m: -0.24")
    with pytest.raises(RobotSpecError, match=r"feet\.stance_width_m: Input should be greater"):
        load_humanoid_spec(_spec(tmp_path, negative))


def test_a_spec_naming_a_missing_link_or_joint_fails_to_prepare(tmp_path, monkeypatch) -> None:
    from dataclasses import replace

    from costeer.errors import RobotError
    from costeer.humanoid.g1 import prepare_humanoid

    monkeypatch.setenv("COSTEER_CACHE", str(tmp_path))
    g1 = humanoid_spec("g1")
    with pytest.raises(RobotError, match=r"no link 'left_foot'.*valid links"):
        prepare_humanoid(replace(g1, feet=("left_foot", g1.feet[1])))
    with pytest.raises(RobotError, match=r"standing_rad names 'left_knee'.*'left_knee_joint'"):
        prepare_humanoid(replace(g1, standing=(("left_knee", 0.7),)))


@pytest.mark.slow
def test_the_prepared_model_follows_the_spec(tmp_path, monkeypatch) -> None:
    """Another spec value is another prepared model (the cache key is the spec, not a
    version number), and MuJoCo and Drake load the same links."""
    from dataclasses import replace

    import mujoco

    from costeer.humanoid.g1 import prepare_humanoid

    monkeypatch.setenv("COSTEER_CACHE", str(tmp_path))
    g1 = humanoid_spec("g1")
    a = prepare_humanoid(g1)
    b = prepare_humanoid(replace(g1, joint_damping=0.3))
    assert a.directory != b.directory
    model = mujoco.MjModel.from_xml_path(str(b.mjcf_path))
    knee = model.joint("left_knee_joint").dofadr[0]
    assert model.dof_damping[knee] == pytest.approx(0.3)
    assert prepare_humanoid(g1).directory == a.directory  # built once
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(a.urdf_path))
    plant.Finalize()
    for link in (g1.base_link, *g1.feet, *(h.link for _, h in g1.hands)):
        assert plant.HasBodyNamed(link) and model.body(link) is not None
