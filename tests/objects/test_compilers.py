"""The two template compilers agree: MuJoCo geoms and the motion engine's shapes coincide."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.objects import TemplateLibrary, object_models
from costeer.objects.shapes import shapes_at
from costeer.world import FrameSpec, Instance, World

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = TemplateLibrary.from_folders([ROOT / "library" / "objects"])


def _random_instance(template, rng: np.random.Generator, name: str = "thing") -> Instance:
    """An instance at a random pose with each parameter within +-20% of its default."""
    props = {}
    for p in template.parameters.values():
        lo = p.min if p.min is not None else -np.inf
        hi = p.max if p.max is not None else np.inf
        props[p.name] = float(np.clip(p.default * rng.uniform(0.8, 1.2), lo, hi))
    pose = Pose.from_xyz_rpy(rng.uniform(-1, 1, 3), rng.uniform(-np.pi, np.pi, 3))
    frames = {}
    if "button_contact" in template.frames and rng.uniform() < 0.5:
        # a world file that moves the button (in the object's own frame)
        frames["button_contact"] = FrameSpec("button_contact", Pose.from_xyz_rpy(
            [0.2, 0.15, 0.1], rng.uniform(-0.3, 0.3, 3) + np.array([0, np.pi / 2, 0])))
    return Instance(name, template.class_name, pose, properties=props, frames=frames)


@pytest.mark.parametrize("class_name", sorted(SHIPPED.templates))
def test_mujoco_and_the_collision_compiler_put_the_same_geometry_in_the_same_place(class_name):
    import mujoco

    from costeer.sim import build_scene

    template = SHIPPED.templates[class_name]
    rng = np.random.default_rng(sum(map(ord, class_name)))
    for trial in range(4):
        inst = _random_instance(template, rng)
        world = World({"_object": None, class_name: "_object"}, {inst.name: inst}, frozenset())
        scene = build_scene(world)
        model, data = scene.model, mujoco.MjData(scene.model)
        obj = object_models(world)[inst.name]
        joints = {}
        for j in obj.joints:
            lo, hi = (float(v) for v in j.range) if j.range is not None else (-1.0, 1.0)
            joints[j.name] = float(rng.uniform(lo, hi))
            data.qpos[model.joint(f"{inst.name}/{j.name}").qposadr[0]] = joints[j.name]
        mujoco.mj_kinematics(model, data)
        shapes = shapes_at(obj, inst.pose, joints, collides_only=False)
        assert len(shapes) == sum(len(k.shapes) for k in obj.links) > 0
        for s in shapes:
            g = model.geom(s.name).id
            T_mj = Pose(data.geom_xmat[g].reshape(3, 3), data.geom_xpos[g])
            assert T_mj.isclose(s.T_world_shape, 1e-9, 1e-9), (trial, s.name)
            half = model.geom_size[g]
            size = {"box": 2 * half, "cylinder": [half[0], 2 * half[1]],
                    "capsule": [half[0], 2 * half[1]], "sphere": [half[0]]}[s.kind]
            np.testing.assert_allclose(size, s.size_m, atol=1e-12, err_msg=s.name)
            solid = bool(model.geom_contype[g])
            assert solid == (s.name.split("/")[1] in {
                sh.name for k in obj.links for sh in k.shapes if sh.collides})


def test_a_user_template_with_every_shape_kind_compiles_both_ways(tmp_path) -> None:
    import mujoco

    from costeer.sim import build_scene

    (tmp_path / "objects").mkdir()
    (tmp_path / "objects" / "box.obj").write_text(
        "v 0 0 0\nv 0.1 0 0\nv 0 0.2 0\nv 0 0 0.3\nv 0.1 0.2 0.3\n"
        "f 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 5\nf 2 4 5\nf 3 4 5\n")
    (tmp_path / "objects" / "gadget.yaml").write_text("""
class: _gadget
parameters: {r: {default: 0.02, min: 0.01, max: 0.05, unit: m}}
links:
  base:
    shapes:
      plate: {box: [0.2, 0.1, 0.01]}
      ball: {sphere: r, xyz: [0.05, 0, 0.03]}
      rod: {capsule: [r / 2, 0.1], xyz: [-0.05, 0, 0.06], rpy: [0, pi / 2, 0]}
      shell: {mesh: box.obj, xyz: [0, 0.1, 0], role: collision}
  arm:
    parent: base
    xyz: [0, 0, 0.1]
    joint: {name: pivot, type: hinge, axis: [0, 1, 0], range: [-1, 1], damping: 0.1}
    shapes:
      bar: {cylinder: [r, 0.2], xyz: [0, 0, 0.1]}
""")
    world_file = tmp_path / "gadget_world.yaml"
    world_file.write_text("classes: {_object: null, _gadget: _object}\n"
                          "instances:\n  g: {class: _gadget, pose: {xyz: [0.5, 0, 0.7]}}\n")
    from costeer.world import load_world

    world = load_world(world_file)
    scene = build_scene(world)
    model, data = scene.model, mujoco.MjData(scene.model)
    data.qpos[model.joint("g/pivot").qposadr[0]] = 0.4
    mujoco.mj_kinematics(model, data)
    obj = object_models(world)["g"]
    shapes = {s.name: s for s in shapes_at(obj, world.instances["g"].pose, {"pivot": 0.4})}
    assert set(shapes) == {"g/plate", "g/ball", "g/rod", "g/shell", "g/bar"}
    for name in ("g/plate", "g/ball", "g/rod", "g/bar"):
        g = model.geom(name).id
        assert Pose(data.geom_xmat[g].reshape(3, 3), data.geom_xpos[g]).isclose(
            shapes[name].T_world_shape, 1e-9, 1e-9)
    # the mesh becomes its bounding box for the motion engine; MuJoCo has the mesh itself
    assert shapes["g/shell"].kind == "box"
    np.testing.assert_allclose(shapes["g/shell"].size_m, [0.1, 0.2, 0.3], atol=1e-12)
    np.testing.assert_allclose(shapes["g/shell"].T_world_shape.translation_m,
                               [0.55, 0.2, 0.85], atol=1e-12)
    assert int(model.geom_type[model.geom("g/shell").id]) == int(mujoco.mjtGeom.mjGEOM_MESH)
    assert model.geom_group[model.geom("g/shell").id] == 3
