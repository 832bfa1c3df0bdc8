"""Wide scenes: objects anywhere free on the table in a region around their pose, plus model
error in the simulated truth (``costeer bench execute --spread wide``).

Each object class has a documented region (:data:`WIDE_RANGES`): the microwave within
+-10 cm and +-25 degrees of its pose, a mug or bottle within +-10 cm at any yaw. A sample
is kept only if every moved object's footprint stands on its table, no two footprints
overlap (the microwave's footprint includes the area its door sweeps in front of it, so
"free" means the door can open), and in the simulator's geometry nothing touches what it does
not rest on, the robot at its home posture included (a microwave cannot stand where the arm's
hand is); otherwise the scene is drawn again (the same seed gives the same scene). An object
resting on a moved object (a mug in the microwave) moves with it, by the small inside range
of :mod:`costeer.sim.randomize`. The sampler knows nothing of the robot's reach or of the
feasibility check: what is out of reach stays in the scene, for the check to reject.

Model error: door spring torques and the button force are scaled by factors within
+-:data:`MODEL_ERROR` in the world the simulator builds (``truth``), while the world the
planner, the check and the executor use keeps the nominal values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.sim.footprint import Footprint, inside, overlap
from costeer.sim.randomize import INSIDE_RANGES, PoseRange
from costeer.world import World

__all__ = ["MODEL_ERROR", "SCALED", "WIDE_RANGES", "WideScene", "sample_wide_scene",
           "touching_in_simulation"]

WIDE_RANGES: dict[str, PoseRange] = {
    "_microwave": PoseRange(xy_m=0.10, yaw_rad=math.radians(25.0)),
    "_mug": PoseRange(xy_m=0.10, yaw_rad=math.pi),
    "_bottle": PoseRange(xy_m=0.10, yaw_rad=math.pi),
}
"""Sampling regions by class (an instance uses its nearest ancestor's); tables stay put."""

MODEL_ERROR = 0.25
"""Half-width of the uniform scale factor applied to the :data:`SCALED` properties."""

SCALED: dict[str, dict[str, str]] = {
    "_microwave": {"door_torque_shut": "door", "door_torque_open": "door",
                   "open_button_force": "button"},
}
"""Properties scaled in the simulated truth, by class; properties of one group (the door's
two spring torques) share a factor, so the spring's stiffness scales and its rest stays."""

_HANDLE_M = 0.03
"""A mug's handle reaches this far beyond its radius (the footprint is a disc around it)."""
_MARGIN_M = 0.01
"""Clearance kept between footprints and inside the table's edge."""
_TRIES = 400


@dataclass(frozen=True)
class WideScene:
    """One sampled scene: the world as the user describes it, and the simulator's truth."""

    world: World
    """Objects moved; nominal properties (what planning, the check and the executor use)."""
    truth: World
    """The same poses with the model error in the :data:`SCALED` properties."""
    scales: dict[str, dict[str, float]]
    """instance -> property -> factor applied in ``truth``."""
    draws: int
    """Scenes drawn until one had no overlap."""


def _nominal(world: World, name: str, key: str, default: float) -> float:
    """An instance's numeric property, else its object template's default, else ``default``."""
    from costeer.objects import library_for

    inst = world.instances[name]
    if key in inst.properties:
        return float(inst.properties[key])
    template = library_for(world).template_for(world, inst.class_name)
    if template is not None and key in template.parameters:
        return float(template.parameters[key].default)
    return default


def _kind(world: World, name: str, table: dict[str, Any]) -> str | None:
    return next((a for a in world.ancestors(world.instances[name].class_name) if a in table),
                None)


def _support_of(world: World, name: str) -> str | None:
    for atom in world.init:
        if atom.predicate == "on" and len(atom.args) == 2 and atom.args[0] == name:
            return atom.args[1]
    return None


def _yaw_of(pose: Pose) -> float:
    R = pose.rotation
    return math.atan2(R[1, 0], R[0, 0])


def _footprints(world: World, name: str, pose: Pose) -> tuple[Footprint, list[Footprint]]:
    """The footprint that must stand on the table, and all that must stay free."""
    xy, yaw = np.asarray(pose.translation_m[:2], dtype=float), _yaw_of(pose)
    if _kind(world, name, {"_microwave": 0}) is not None:
        D = _nominal(world, name, "depth", 0.36)
        W = _nominal(world, name, "width", 0.50)
        body = Footprint(xy, yaw, (D / 2, W / 2))
        # the door sweeps a quarter disc of radius W in front (+X of the microwave frame)
        c, s = math.cos(yaw), math.sin(yaw)
        front = xy + (D / 2 + W / 2) * np.array([c, s])
        return body, [body, Footprint(front, yaw, (W / 2, W / 2))]
    radius = _nominal(world, name, "radius", 0.04) + _HANDLE_M
    disc = Footprint(xy, radius_m=radius)
    return disc, [disc]


def _table_footprint(world: World, name: str) -> Footprint | None:
    inst = world.instances[name]
    if inst.pose is None or _kind(world, name, {"_table": 0}) is None:
        return None
    return Footprint(np.asarray(inst.pose.translation_m[:2], dtype=float),
                      _yaw_of(inst.pose), (_nominal(world, name, "depth", 0.6) / 2,
                                           _nominal(world, name, "width", 1.2) / 2))


def _table_under(world: World, name: str) -> Footprint | None:
    """The table the object is ``on``, or else the one under its nominal position."""
    support = _support_of(world, name)
    if support in world.instances:
        found = _table_footprint(world, support or "")
        if found is not None:
            return found
    pose = world.instances[name].pose
    assert pose is not None
    for other in world.instances:
        table = _table_footprint(world, other)
        if table is not None and bool(np.all(np.abs(table.to_local(
                np.asarray(pose.translation_m[:2], dtype=float))) <= np.array(table.half))):
            return table
    return None


def touching_in_simulation(world: World) -> list[tuple[str, str]]:
    """Pairs of instances that touch in the simulated scene at rest, other than an object
    resting on a table or on what the initial facts put it ``on`` (the robot at its home
    posture counts: a microwave cannot stand where the arm's hand is)."""
    from costeer.sim.scene import build_scene
    from costeer.sim.simulation import Simulation

    sim = Simulation(build_scene(world))
    tables = {n for n in world.instances if _table_footprint(world, n) is not None}
    resting = {frozenset(a.args) for a in world.init if a.predicate == "on" and
               len(a.args) == 2}
    pairs = set()
    for c in sim.truth.contacts():
        a, b = c.body1.split("/")[0], c.body2.split("/")[0]
        if a == b or a not in world.instances or b not in world.instances:
            continue  # one body, or the floor
        if (a in tables or b in tables) and not (world.instances[a].is_robot
                                                 or world.instances[b].is_robot):
            continue
        if frozenset((a, b)) in resting:
            continue
        pairs.add((min(a, b), max(a, b)))
    return sorted(pairs)


def sample_wide_scene(world: World, seed: int, *,
                      touching: Any = touching_in_simulation) -> WideScene:
    """A wide scene of ``world`` drawn with ``seed`` (same seed, same scene).

    ``touching(world)`` lists the instances a drawn scene puts in contact (by default the
    simulator's geometry, with the robot at home); a scene with any is drawn again. None
    skips that test (the footprints alone)."""
    rng = np.random.default_rng(seed)
    movers = [n for n, i in world.instances.items()
              if not i.is_robot and i.pose is not None and _kind(world, n, WIDE_RANGES)
              and (_support_of(world, n) is None
                   or _kind(world, _support_of(world, n) or "", WIDE_RANGES) is None)]
    # fixtures first (the microwave), then loose objects, each in file order
    movers.sort(key=lambda n: WIDE_RANGES[_kind(world, n, WIDE_RANGES) or ""].yaw_rad)
    riders = [n for n, i in world.instances.items()
              if not i.is_robot and i.pose is not None and n not in movers
              and _support_of(world, n) in movers]
    fixed = [n for n, i in world.instances.items()
             if not i.is_robot and i.pose is not None and n not in movers and n not in riders
             and _table_footprint(world, n) is None]
    for draws in range(1, _TRIES + 1):
        poses = _draw(world, rng, movers, fixed)
        if not poses and movers:
            continue
        out = _place(world, rng, poses, riders)
        if touching is None or not touching(out):
            truth, scales = _model_error(out, rng)
            return WideScene(out, truth, scales, draws)
    raise ValueError(f"no overlap-free scene in {_TRIES} draws (seed {seed})")


def _place(world: World, rng: np.random.Generator, poses: dict[str, Pose],
           riders: list[str]) -> World:
    """The world with the drawn poses, and the objects resting on them carried along."""
    out = world
    for name, pose in poses.items():
        out = out.with_instance_pose(name, pose)
    for name in riders:
        support = _support_of(world, name)
        assert support is not None
        r = INSIDE_RANGES.get((_kind(world, name, WIDE_RANGES) or "",
                               _kind(world, support, WIDE_RANGES) or ""), PoseRange(0.0, 0.0))
        T_old, T_rider = world.instances[support].pose, world.instances[name].pose
        assert T_old is not None and T_rider is not None
        carried = poses[support] @ T_old.inverse() @ T_rider
        dx, dy = rng.uniform(-r.xy_m, r.xy_m, size=2)
        out = out.with_instance_pose(name, _turned(carried, dx, dy,
                                                   rng.uniform(-r.yaw_rad, r.yaw_rad)))
    return out


def _turned(pose: Pose, dx: float, dy: float, yaw: float) -> Pose:
    """``pose`` shifted in the floor plane and turned about its own vertical axis."""
    return Pose.from_xyz_rpy(pose.translation_m + np.array([dx, dy, 0.0]), [0, 0, yaw]) @ \
        Pose(pose.rotation, np.zeros(3))


def _draw(world: World, rng: np.random.Generator, movers: list[str],
          fixed: list[str]) -> dict[str, Pose]:
    """One draw of every mover's pose; empty when some mover found no free place."""
    taken: list[Footprint] = []
    for name in fixed:
        pose = world.instances[name].pose
        assert pose is not None
        taken.extend(_footprints(world, name, pose)[1])
    poses: dict[str, Pose] = {}
    for name in movers:
        r = WIDE_RANGES[_kind(world, name, WIDE_RANGES) or ""]
        pose0 = world.instances[name].pose
        assert pose0 is not None
        table = _table_under(world, name)
        for _ in range(50):
            dx, dy = rng.uniform(-r.xy_m, r.xy_m, size=2)
            pose = _turned(pose0, dx, dy, rng.uniform(-r.yaw_rad, r.yaw_rad))
            base, keep_free = _footprints(world, name, pose)
            if table is not None and not inside(base, table, _MARGIN_M):
                continue
            if any(overlap(a, b, _MARGIN_M) for a in keep_free for b in taken):
                continue
            poses[name] = pose
            taken.extend(keep_free)
            break
        else:
            return {}
    return poses


def _model_error(world: World, rng: np.random.Generator
                 ) -> tuple[World, dict[str, dict[str, float]]]:
    instances = dict(world.instances)
    scales: dict[str, dict[str, float]] = {}
    for name in sorted(world.instances):
        kind = _kind(world, name, SCALED)
        if kind is None:
            continue
        groups = {g: float(rng.uniform(1 - MODEL_ERROR, 1 + MODEL_ERROR))
                  for g in sorted(set(SCALED[kind].values()))}
        props = dict(world.instances[name].properties)
        scales[name] = {}
        for key, group in SCALED[kind].items():
            props[key] = _nominal(world, name, key, 0.0) * groups[group]
            scales[name][key] = groups[group]
        instances[name] = replace(world.instances[name], properties=props)
    return replace(world, instances=instances), scales
