"""Seeded perturbation of object poses, for success-rate benchmarks.

Each object template's class has a documented range (:data:`RANGES`): a uniform offset in the
floor plane within ``+-xy_m`` and a yaw within ``+-yaw_rad``. An object inside a container
uses the tighter range of :data:`INSIDE_RANGES`: a mug in the microwave was put there by a
hand through a 0.35 m opening, so it sits near the place pose; a 20 degree yaw there asks
the 0.2 m wide Panda hand to enter the cavity at 20 degrees, where its forearm meets the
divider (a different grasp, not the same one perturbed). An object that the initial
facts put ``on`` another moves with its support first (a mug inside the microwave stays
inside), then by its own offset. Robots do not move. Frames move with their objects because
they are sites on the objects' bodies.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from costeer.geometry import Pose
from costeer.objects import library_for
from costeer.world import World

__all__ = ["INSIDE_RANGES", "RANGES", "PoseRange", "randomize_world"]


@dataclass(frozen=True)
class PoseRange:
    """Half-widths of a uniform pose perturbation."""

    xy_m: float
    """Offset along world X and Y within [-xy_m, xy_m] [m]."""
    yaw_rad: float
    """Rotation about the object's vertical axis within [-yaw_rad, yaw_rad] [rad]."""


RANGES: dict[str, PoseRange] = {
    "_table": PoseRange(xy_m=0.02, yaw_rad=0.0),
    "_microwave": PoseRange(xy_m=0.02, yaw_rad=0.05),
    "_mug": PoseRange(xy_m=0.03, yaw_rad=0.35),
}
"""Perturbation ranges by template class."""

INSIDE_RANGES: dict[tuple[str, str], PoseRange] = {
    ("_mug", "_microwave"): PoseRange(xy_m=0.015, yaw_rad=0.10),
}
"""Ranges of an object (template class, support's template class) resting inside a container."""


def _model_of(world: World, name: str) -> str | None:
    template = library_for(world).template_for(world, world.instances[name].class_name)
    return template.class_name if template is not None else None


def _support_of(world: World, name: str) -> str | None:
    for atom in world.init:
        if atom.predicate == "on" and len(atom.args) == 2 and atom.args[0] == name:
            return str(atom.args[1])
    return None


def randomize_world(world: World, seed: int, scale: float = 1.0) -> World:
    """A copy of ``world`` with object poses perturbed (same seed, same world)."""
    rng = np.random.default_rng(seed)
    deltas: dict[str, Pose] = {}
    for name, inst in world.instances.items():
        if inst.is_robot or inst.pose is None:
            continue
        model = _model_of(world, name)
        support = _support_of(world, name)
        r = RANGES.get(model or "", PoseRange(0.0, 0.0))
        if support is not None and support in world.instances:
            r = INSIDE_RANGES.get((model or "", _model_of(world, support) or ""), r)
        dx, dy = rng.uniform(-r.xy_m, r.xy_m, size=2) * scale
        yaw = rng.uniform(-r.yaw_rad, r.yaw_rad) * scale
        deltas[name] = Pose.from_xyz_rpy([dx, dy, 0.0], [0.0, 0.0, yaw])

    def moved(name: str, seen: tuple[str, ...] = ()) -> Pose:
        inst = world.instances[name]
        assert inst.pose is not None
        pose = inst.pose
        support = _support_of(world, name)
        if support in deltas and support not in seen:
            T_old = world.instances[support].pose
            assert T_old is not None
            pose = moved(support, (*seen, name)) @ T_old.inverse() @ pose
        d = deltas[name]
        # Rotate about the object's own vertical axis, shift in the world plane.
        return Pose.from_xyz_rpy(pose.translation_m + d.translation_m, [0, 0, 0]) @ \
            Pose(d.rotation, np.zeros(3)) @ Pose(pose.rotation, np.zeros(3))

    out = world
    for name in deltas:
        out = out.with_instance_pose(name, moved(name))
    return out
