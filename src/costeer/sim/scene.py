"""Build the MuJoCo model of a world file: robots, objects from their templates, frames.

The result is a :class:`Scene`: the compiled model plus the names the simulation needs (each
object's parts, each robot's description, each frame's site). Robots are attached from their
prepared MJCF (:func:`costeer.robot.prepare`) at the robot instance's pose with the prefix
``<instance>/``, so a link's body is named ``<instance>/<link>`` -- the robot interface's
frame name. Objects come from their templates (``costeer.objects``, compiled by
:mod:`costeer.sim.compile`); the template's frames become sites like the world file's.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from costeer.errors import WorldError, format_choices
from costeer.objects import object_models, with_templates
from costeer.robot.description import RobotDescription, prepare
from costeer.sim.compile import BuiltObject, add_object, pose_of
from costeer.sim.frames import FrameInfo, add_frame_sites
from costeer.world import World

__all__ = ["TIMESTEP_S", "Scene", "SceneRobot", "build_scene"]

TIMESTEP_S = 0.002
"""Physics step [s]."""
IMPRATIO = 20.0
"""Elliptic friction cones' impedance ratio: higher values make sticking friction stiffer."""


@dataclass(frozen=True)
class SceneRobot:
    """A robot instance in the scene."""

    instance: str
    description: RobotDescription
    prefix: str
    """Name prefix of its MuJoCo elements (``"edan_arm/"``)."""

    def name(self, element: str) -> str:
        return f"{self.prefix}{element}"


@dataclass(frozen=True, eq=False)
class Scene:
    """A compiled kitchen scene and the names to find things in it."""

    world: World
    model: Any
    """The ``mujoco.MjModel``."""
    objects: Mapping[str, BuiltObject]
    robots: Mapping[str, SceneRobot]
    frames: Mapping[str, FrameInfo] = field(default_factory=dict)
    """World-file frames and robot links by frame name."""

    def __post_init__(self) -> None:
        for name in ("objects", "robots", "frames"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))

    def frame(self, name: str) -> FrameInfo:
        try:
            return self.frames[name]
        except KeyError:
            raise WorldError(f"unknown frame {name!r}; "
                             f"{format_choices(name, self.frames, 'frames')}") from None


def _look_at(eye: np.ndarray, target: np.ndarray) -> list[float]:
    from costeer.geometry.se3 import quat_from_matrix

    back = (eye - target) / np.linalg.norm(eye - target)   # camera looks along its -Z
    right = np.cross([0.0, 0.0, 1.0], back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    return quat_from_matrix(np.column_stack([right, up, back])).tolist()


def _stage(spec: Any, timestep_s: float) -> None:
    import mujoco

    spec.compiler.degree = False  # every angle in costeer is in radians
    spec.option.timestep = timestep_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    # Frictional-to-normal impedance ratio of the elliptic cones. Soft contacts let a held
    # mug creep under gravity; at 5 it crept 0.4 mm/s in a 70 N grasp (24 mm a minute, the
    # slip fault) and turned 5 degrees in a carry; at 20 it holds (tests/sim/test_grasp.py).
    spec.option.impratio = IMPRATIO
    spec.visual.global_.offwidth = 1600
    spec.visual.global_.offheight = 1200
    spec.visual.quality.shadowsize = 4096
    spec.add_texture(name="grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, width=512, height=512,
                     rgb1=[0.78, 0.78, 0.76], rgb2=[0.70, 0.70, 0.68])
    spec.add_material(name="floor", textures=["", "grid"], texrepeat=[8, 8], reflectance=0.05)
    spec.add_texture(name="sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, width=256, height=256,
                     rgb1=[0.93, 0.95, 0.98], rgb2=[0.75, 0.80, 0.88])
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4, 4, 0.05],
                            material="floor", group=1)
    spec.worldbody.add_light(name="key", pos=[0.5, -1.0, 3.0], dir=[0.0, 0.3, -1.0],
                             castshadow=True, diffuse=[0.7, 0.7, 0.7])
    spec.worldbody.add_light(name="fill", pos=[-1.0, 1.5, 2.5], dir=[0.5, -0.5, -1.0],
                             castshadow=False, diffuse=[0.35, 0.35, 0.35])
    cameras = {
        # Behind the user's right shoulder: wheelchair, arm, table, microwave and mug.
        "overview": ((-0.55, -1.25, 1.95), (0.62, -0.02, 0.70), 50),
        # From the front left: the microwave's door and cavity, the mug, the hand.
        "front": ((0.15, 1.05, 1.35), (0.70, -0.05, 0.80), 55),
        # From the right, past the arm: the button panel.
        "side": ((0.15, -0.9, 1.15), (0.75, 0.0, 0.80), 55),
    }
    for name, (eye, target, fovy) in cameras.items():
        e, t = np.array(eye), np.array(target)
        spec.worldbody.add_camera(name=name, pos=e.tolist(), quat=_look_at(e, t), fovy=fovy)


def build_scene(world: World, *, timestep_s: float = TIMESTEP_S) -> Scene:
    """The MuJoCo scene of a world; bad worlds raise :class:`WorldError`."""
    import mujoco

    world = with_templates(world)
    models = object_models(world)
    spec = mujoco.MjSpec()
    spec.modelname = "costeer_scene"
    _stage(spec, timestep_s)
    robots: dict[str, SceneRobot] = {}
    objects: dict[str, BuiltObject] = {}
    for inst in world.instances.values():
        if inst.is_robot:
            assert inst.robot is not None
            description = prepare(inst.robot)
            child = mujoco.MjSpec.from_file(str(description.mjcf_path))
            for key in list(child.keys):
                child.delete(key)
            child.nkey = 0
            pos, quat = pose_of(inst.pose)
            frame = spec.worldbody.add_frame(pos=pos, quat=quat)
            spec.attach(child, prefix=f"{inst.name}/", frame=frame)
            robots[inst.name] = SceneRobot(inst.name, description, f"{inst.name}/")
        elif inst.name in models:
            objects[inst.name] = add_object(spec, models[inst.name], inst.pose)

    def body_of(instance: str) -> str:
        if instance in robots:
            return robots[instance].name(robots[instance].description.base_link)
        if instance not in objects:
            raise WorldError(f"instance {instance!r} is symbolic (no pose, no template): "
                             "nothing in the scene to fix a frame to")
        return instance

    link_names = {r: _links(spec, sr.prefix) for r, sr in robots.items()}

    def link_body(robot: str, link: str) -> str:
        if robot not in robots:
            raise WorldError(f"{robot!r} is not a robot instance; "
                             f"{format_choices(robot, robots, 'robot instances')}")
        if link not in link_names[robot]:
            raise WorldError(f"robot {robot!r} has no link {link!r}; "
                             f"{format_choices(link, link_names[robot], 'links')}")
        return robots[robot].name(link)

    frames = dict(add_frame_sites(spec, world, body_of, link_body))
    from costeer.geometry import Pose

    for name in (*robots, *objects):
        frames.setdefault(name, FrameInfo(name, body_of(name), Pose.identity(),
                                          robot=name if name in robots else None))
    for robot, links in link_names.items():
        for link in links:
            full = f"{robot}/{link}"
            if full in frames:
                raise WorldError(f"frame {full!r} names both a world-file frame and a link of "
                                 f"{robot!r}; rename the frame")
            frames[full] = FrameInfo(full, full, Pose.identity(), robot=robot)
    try:
        model = spec.compile()
    except ValueError as exc:
        raise WorldError(f"the scene of {world.source} does not compile: {exc}") from exc
    return Scene(world, model, objects, robots, frames)


def _links(spec: Any, prefix: str) -> list[str]:
    return [b.name[len(prefix):] for b in spec.bodies if b.name.startswith(prefix)]
