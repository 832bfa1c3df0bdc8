"""The MuJoCo simulation of a world file: scene builder, robots, mechanisms, ground truth.

- :func:`build_scene` turns a :class:`costeer.world.World` into a :class:`Scene` (compiled
  model plus names); objects come from their templates (:mod:`costeer.objects`, compiled by
  :mod:`costeer.sim.compile`).
- :class:`Simulation` runs it; :meth:`Simulation.robot` gives the :class:`SimRobot` that
  implements the robot interface (:class:`costeer.robot.Robot`).
- :class:`GroundTruth` (``sim.truth``) answers joint positions, latches, poses, containment,
  support and contacts; :meth:`Simulation.object_states` gives the measurements the motion
  engine and the facts readback use.
- :func:`randomize_world` perturbs object poses with a seed; :func:`render_png` draws a view.
- :func:`open_world` does load + build + simulate in one call.

MuJoCo is imported when a scene is built, not on ``import costeer.sim``.
"""

from __future__ import annotations

from pathlib import Path

from costeer.sim.randomize import INSIDE_RANGES, RANGES, PoseRange, randomize_world
from costeer.sim.render import render_png
from costeer.sim.robot import SimRobot
from costeer.sim.scene import TIMESTEP_S, Scene, SceneRobot, build_scene
from costeer.sim.simulation import CONTROL_RATE_HZ, Simulation
from costeer.sim.truth import Contact, GroundTruth
from costeer.world import World, load_world

__all__ = [
    "CONTROL_RATE_HZ",
    "INSIDE_RANGES",
    "RANGES",
    "TIMESTEP_S",
    "Contact",
    "GroundTruth",
    "PoseRange",
    "Scene",
    "SceneRobot",
    "SimRobot",
    "Simulation",
    "build_scene",
    "open_world",
    "randomize_world",
    "render_png",
]


def open_world(world: World | str | Path, *, seed: int | None = None,
               control_rate_hz: float = CONTROL_RATE_HZ) -> Simulation:
    """Load (if a path), optionally randomise object poses with ``seed``, build, simulate."""
    if not isinstance(world, World):
        world = load_world(world)
    if seed is not None:
        world = randomize_world(world, seed)
    return Simulation(build_scene(world), control_rate_hz=control_rate_hz)
