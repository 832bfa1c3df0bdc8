"""The MuJoCo scene of the humanoid: the prepared G1 on a terrain, with lights and cameras.

The robot's geoms touch the terrain and never each other (contact bits: robot ``2``/``0``,
terrain ``1``/``2``), so self-collision neither props the robot up nor costs time.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from costeer.humanoid.g1 import G1, HumanoidSpec, prepare_humanoid
from costeer.humanoid.terrain import Terrain

__all__ = ["TIMESTEP_S", "build_scene"]

TIMESTEP_S = 0.002
"""Physics step [s]; the walking controller runs at every step (500 Hz)."""


def build_scene(terrain: Terrain, spec: HumanoidSpec = G1) -> Any:
    """A compiled ``mujoco.MjModel``: the terrain and the humanoid in its standing keyframe."""
    import mujoco

    prepared = prepare_humanoid(spec)
    mj = mujoco.MjSpec.from_file(str(prepared.mjcf_path))
    mj.option.timestep = TIMESTEP_S
    mj.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    mj.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    mj.visual.global_.offwidth = 1280
    mj.visual.global_.offheight = 960
    mj.visual.quality.shadowsize = 0
    world = mj.worldbody
    checker = mj.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
                             builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                             rgb1=[0.82, 0.82, 0.80], rgb2=[0.70, 0.70, 0.68],
                             width=256, height=256)
    del checker
    mj.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                   builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, rgb1=[0.75, 0.85, 0.95],
                   rgb2=[0.35, 0.45, 0.6], width=256, height=256)
    mat = mj.add_material(name="floor")
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "grid"
    mat.texrepeat = [8, 8]
    world.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[10, 10, 0.1],
                   material="floor", contype=1, conaffinity=2, condim=3, friction=[1.0, 0.01, 1e-4])
    for patch in terrain.patches:
        if patch.height_m <= 0:
            continue
        v = np.asarray(patch.vertices_xy_m)
        lo, hi = v.min(axis=0), v.max(axis=0)
        centre, half = (lo + hi) / 2, (hi - lo) / 2
        shade = 0.75 - 1.5 * patch.height_m
        world.add_geom(name=f"terrain_{patch.name}", type=mujoco.mjtGeom.mjGEOM_BOX,
                       size=[half[0], half[1], patch.height_m / 2],
                       pos=[centre[0], centre[1], patch.height_m / 2],
                       rgba=[shade, shade * 0.85, shade * 0.7, 1], contype=1, conaffinity=2,
                       condim=3, friction=[1.0, 0.01, 1e-4])
    for ob in terrain.obstacles:
        world.add_geom(name=f"obstacle_{ob.name}", type=mujoco.mjtGeom.mjGEOM_BOX,
                       size=[s / 2 for s in ob.size_m], pos=list(ob.centre_m),
                       rgba=[0.55, 0.38, 0.22, 1], contype=1, conaffinity=2, condim=3)
    for prop in terrain.props:
        world.add_geom(name=f"prop_{prop.name}", pos=list(prop.centre_m),
                       type=(mujoco.mjtGeom.mjGEOM_CYLINDER if prop.kind == "cylinder"
                             else mujoco.mjtGeom.mjGEOM_BOX),
                       size=[*prop.size_m, 0.0, 0.0][:3], rgba=list(prop.rgba),
                       contype=0, conaffinity=0)
    world.add_light(name="sun", pos=[0, 0, 5], dir=[0.2, 0.3, -1], diffuse=[0.8, 0.8, 0.8],
                    type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    world.add_light(name="fill", pos=[2, -3, 3], dir=[-0.3, 0.6, -0.5], diffuse=[0.3, 0.3, 0.3])
    side = world.add_camera(name="side", pos=[1.2, -2.6, 1.2])
    side.mode = mujoco.mjtCamLight.mjCAMLIGHT_TARGETBODY
    side.targetbody = spec.base_link
    follow = world.add_camera(name="follow", pos=[2.4, -2.2, 1.6])
    follow.mode = mujoco.mjtCamLight.mjCAMLIGHT_TARGETBODY
    follow.targetbody = spec.base_link
    world.add_camera(name="overview", pos=[1.0, -3.5, 2.2], xyaxes=[1, 0, 0, 0, 0.5, 0.866])
    return mj.compile()
