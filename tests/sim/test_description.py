"""Robot preparation: cached files load in MuJoCo and agree with the source URDF."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from costeer.errors import RobotError, RobotSpecError
from costeer.robot import prepare
from costeer.robot.meshes import check_same_extent
from costeer.robot.models import arm_names as robot_names


def test_unknown_robot_lists_valid_names():
    with pytest.raises(RobotSpecError, match="valid robots: g1, jaco_wheelchair, panda_wheelchair"):
        prepare("panda_wheelchar")


@pytest.mark.parametrize("name", robot_names())
def test_prepared_model_loads_and_rests_without_self_contact(name):
    d = prepare(name)
    assert d.urdf_path.is_file() and d.mjcf_path.is_file()
    assert "package://" not in d.urdf_path.read_text()
    assert ".dae" not in d.urdf_path.read_text() and ".stl" not in d.urdf_path.read_text()
    model = mujoco.MjModel.from_xml_path(str(d.mjcf_path))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    assert data.ncon == 0, [(model.body(model.geom_bodyid[c.geom1]).name,
                             model.body(model.geom_bodyid[c.geom2]).name)
                            for c in data.contact[: data.ncon]]
    for joint in (*d.arm_joints, *d.finger_joints):
        assert model.joint(joint).id >= 0
    assert model.body(d.hand_link).id >= 0
    # The arm base sits where the description says, in the wheelchair's frame.
    base = model.body(d.arm_base_link).id
    np.testing.assert_allclose(data.xpos[base], d.T_base_arm.translation_m, atol=1e-12)


def test_exclusions_are_needed_for_the_jaco():
    """The Jaco's overlapping shells touch when it is folded (its transport posture): with
    the exclusions nothing is in contact there, without them something is."""
    d = prepare("jaco_wheelchair")
    folded = dict(zip(d.arm_joints, (0.0, 2.9, 1.3, -2.07, 1.4, 0.0), strict=True))

    def contacts(keep_exclusions: bool) -> int:
        spec = mujoco.MjSpec.from_file(str(d.mjcf_path))
        if not keep_exclusions:
            for exclude in list(spec.excludes):
                spec.delete(exclude)
        model = spec.compile()
        data = mujoco.MjData(model)
        for joint, value in folded.items():
            data.qpos[model.joint(joint).qposadr[0]] = value
        mujoco.mj_forward(model, data)
        return data.ncon

    assert contacts(keep_exclusions=True) == 0
    assert contacts(keep_exclusions=False) > 0


def test_prepare_is_cached_and_stable():
    a = prepare("panda_wheelchair")
    b = prepare("panda_wheelchair")
    assert a == b


def test_rotated_mesh_is_refused():
    bounds = np.array([[-0.05, -0.05, 0.0], [0.05, 0.05, 0.3]])
    rotated = bounds[:, [0, 2, 1]]  # a Y-up mesh read as Z-up swaps Y and Z extents
    check_same_extent(bounds, bounds, "same")
    with pytest.raises(RobotError, match="up-axis"):
        check_same_extent(rotated, bounds, "rotated")


def test_a_y_up_collada_mesh_converts_like_its_stl_twin(tmp_path):
    """TIAGo's head_2_collision.dae declares Y_UP; its .stl visual twin shows the intended
    shape. Converted to .obj (what both engines read), the two must line up, not be turned
    by 90 degrees."""
    from costeer.robot.meshes import convert_mesh, mesh_bounds
    from costeer.robot.urdf import example_robot_data_dir

    head = example_robot_data_dir() / "robots" / "tiago_description" / "meshes" / "head"
    source = head / "head_2_collision.dae"
    assert "<up_axis>Y_UP</up_axis>" in source.read_text(errors="ignore")
    parts = convert_mesh(source, tmp_path, "head_2", split_colours=False)
    converted = mesh_bounds([tmp_path / p.filename for p in parts])
    check_same_extent(converted, mesh_bounds([head / "head_2.stl"]), "head_2", tol_m=0.01)
