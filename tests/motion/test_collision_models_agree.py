"""The motion engine's collision model and MuJoCo's agree near every object's surfaces.

Issue 10: ``plan --check`` found the Panda's home posture clear where MuJoCo had its fingers
1.1 cm inside the microwave's shut door, and the run met 1.7 kN at t = 0. The check is only
what execution will do if both engines see the same solid. A probe sphere is put at points
around each collision shape of every shipped template (at seeded random poses, yaws and
joint positions) and the two engines' signed distances from it to the object are compared:
Drake's, from the obstacles the motion engine builds (``costeer.motion.scene``, every part:
fixed, on a hinge or slide, loose), and MuJoCo's, from the geoms the simulator compiles
(``costeer.sim.compile``). A shape, a pose, a rotation convention or a link that one of them
leaves out shows as a point that is inside for one engine and outside for the other.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from costeer.geometry import Pose
from costeer.motion import KinematicModel
from costeer.motion.attached import detach, rest
from costeer.motion.scene import shapes_from_states
from costeer.objects import TemplateLibrary, object_models
from costeer.objects.shapes import shapes_at
from costeer.objects.state import ObjectState
from costeer.sim.compile import add_object
from costeer.world import Instance, World

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = TemplateLibrary.from_folders([ROOT / "library" / "objects"])
PROBE_M = 0.005
"""Radius of the probe sphere [m]."""
NEAR_M = 0.03
"""Distances beyond this are not compared (both engines report "far")."""
TOL_M = 1e-3
"""Largest difference of the two signed distances [m] (MuJoCo's cylinder is not exact)."""

_PROBE_URDF = f"""<robot name="probe">
  <link name="base"/>
  <link name="px"/><link name="py"/>
  <link name="tip"><collision><geometry><sphere radius="{PROBE_M}"/></geometry></collision>
  </link>
  <joint name="x" type="prismatic"><parent link="base"/><child link="px"/>
    <axis xyz="1 0 0"/><limit lower="-5" upper="5" effort="1" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="px"/><child link="py"/>
    <axis xyz="0 1 0"/><limit lower="-5" upper="5" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="py"/><child link="tip"/>
    <axis xyz="0 0 1"/><limit lower="-5" upper="5" effort="1" velocity="1"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def probe() -> KinematicModel:
    """A sphere the motion engine can put anywhere (three slides from the origin)."""
    return KinematicModel.from_urdf(text=_PROBE_URDF, filter_collisions_at_nominal=False)


def _instance(template, rng: np.random.Generator) -> Instance:
    """The template at a random place, turned about Z by any yaw (and tilted a little),
    with its parameters within +-20% of their defaults."""
    props = {}
    for p in template.parameters.values():
        lo = p.min if p.min is not None else -np.inf
        hi = p.max if p.max is not None else np.inf
        props[p.name] = float(np.clip(p.default * rng.uniform(0.8, 1.2), lo, hi))
    rpy = [*rng.uniform(-0.3, 0.3, 2), rng.uniform(-2 * np.pi, 2 * np.pi)]
    pose = Pose.from_xyz_rpy(rng.uniform(-1, 1, 3), rpy)
    return Instance("thing", template.class_name, pose, properties=props)


def _mujoco(obj, pose: Pose):  # type: ignore[no-untyped-def]
    """The object as the simulator compiles it, plus a free probe sphere (no contacts)."""
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    add_object(spec, obj, pose)
    body = spec.worldbody.add_body(name="probe")
    body.add_freejoint(name="probe")
    body.add_geom(name="probe", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[PROBE_M, 0, 0],
                  contype=0, conaffinity=0)
    model = spec.compile()
    return model, mujoco.MjData(model)


def _points(shapes, rng: np.random.Generator, per_shape: int) -> np.ndarray:
    """Points in and around each shape: its box grown by 2 cm, in the shape's frame."""
    out = []
    for s in shapes:
        if s.kind == "box":
            half = np.asarray(s.size_m) / 2
        elif s.kind in ("cylinder", "capsule"):
            r, length = s.size_m
            half = np.array([r, r, length / 2 + (r if s.kind == "capsule" else 0.0)])
        else:
            half = np.full(3, s.size_m[0])
        local = rng.uniform(-1, 1, (per_shape, 3)) * (half + 0.02)
        T = s.T_world_shape
        out.append(local @ T.rotation.T + T.translation_m)
    return np.concatenate(out)


@pytest.mark.parametrize("class_name", sorted(SHIPPED.templates))
def test_a_probe_near_each_surface_is_inside_or_outside_for_both_engines(class_name, probe):
    template = SHIPPED.templates[class_name]
    rng = np.random.default_rng(sum(map(ord, class_name)))
    compared = inside = 0
    for trial in range(3):
        inst = _instance(template, rng)
        world = World({"_object": None, class_name: "_object"}, {inst.name: inst}, frozenset())
        obj = object_models(world)[inst.name]
        model, data = _mujoco(obj, inst.pose)
        joints = {}
        for j in obj.joints:
            if j.kind == "free":
                continue
            lo, hi = (float(v) for v in j.range) if j.range is not None else (-1.0, 1.0)
            joints[j.name] = float(rng.uniform(lo, hi)) if trial else 0.0
            data.qpos[model.joint(f"{inst.name}/{j.name}").qposadr[0]] = joints[j.name]
        free = [j for j in obj.joints if j.kind == "free"]
        if free:  # a loose object's free joint holds its pose (the body sits at the origin)
            adr = model.joint(f"{inst.name}/{free[0].name}").qposadr[0]
            data.qpos[adr:adr + 3] = inst.pose.translation_m
            data.qpos[adr + 3:adr + 7] = inst.pose.quat_wxyz
        # every part the motion engine has of the object: fixed, moving and loose
        scene = shapes_from_states({inst.name: obj},
                                   {inst.name: ObjectState(inst.pose, joints, {}, {})},
                                   sweep=False)
        obstacles = [*scene.static, *(o for v in scene.moving.values() for o in v),
                     *(o for v in scene.free.values() for o in v)]
        registered = rest(probe, inst.name, obstacles)
        solid = [g for g in range(model.ngeom) if model.geom_contype[g]
                 and model.geom(g).name != "probe"]
        probe_geom = model.geom("probe").id
        probe_adr = model.joint("probe").qposadr[0]
        try:
            placed = shapes_at(obj, inst.pose, joints)
            assert {o.name for o in obstacles} == {model.geom(g).name for g in solid}
            for p in _points(placed, rng, 40):
                data.qpos[probe_adr:probe_adr + 3] = p
                data.qpos[probe_adr + 3:probe_adr + 7] = [1, 0, 0, 0]
                mujoco.mj_kinematics(model, data)
                d_mj = min(mujoco.mj_geomDistance(model, data, probe_geom, g, NEAR_M, None)
                           for g in solid)
                d_drake = min((d for d, a, b in probe.distances(p, NEAR_M)
                               if "world:" in a + b), default=NEAR_M)
                if min(d_mj, d_drake) >= NEAR_M - TOL_M:
                    continue
                compared += 1
                inside += d_drake < 0
                where = f"{class_name} trial {trial}, probe at {np.round(p, 4).tolist()}"
                verdict = {True: "inside", False: "outside"}
                assert abs(d_mj - d_drake) <= TOL_M, (
                    f"{where}: MuJoCo {d_mj * 1e3:.2f} mm ({verdict[d_mj < 0]}), the motion "
                    f"engine {d_drake * 1e3:.2f} mm ({verdict[d_drake < 0]})")
        finally:
            detach(probe, registered)
    assert compared >= 40 and inside >= 5, (compared, inside)  # the probes met the surfaces
