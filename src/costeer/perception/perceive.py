"""Execute from perception: priors perturbed, objects fitted from an operator's clicks.

``costeer run --perceive``: the simulated truth stands where the world file says; costeer is
given priors perturbed by up to 10 cm and 30 degrees (:func:`perturb_priors`); the robot looks
(the head camera, 8 frames while it holds still), a seeded simulated operator clicks near each
object the plan needs (the truth's projection plus 10-20 px: the fit must come from the points),
and the fitter estimates it (:class:`Perception`). An object out of view (the mug inside the
closed microwave) keeps its prior until it comes into view: :meth:`Perception.look` is called
again as states are entered, and the rest of the plan uses the fit.

Furniture (a table) is an installation the robot knows: its prior is not perturbed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from costeer.geometry import Pose
from costeer.perception.fitting.affordance import apply_fit, fit_instance, fittable, fitter_for
from costeer.perception.fitting.fit import FitError
from costeer.world import World

__all__ = ["FIXED_CLASSES", "Perception", "perturb_priors"]

FIXED_CLASSES = ("_table",)
"""Classes whose instances are installations with known poses (not perturbed, not fitted)."""


def _fittable(world: World, name: str) -> bool:
    """Placed, fittable and not an installation with a known pose."""
    inst = world.instance(name)
    return (fittable(world, name) and inst.pose is not None
            and not any(c in FIXED_CLASSES for c in world.ancestors(inst.class_name)))


def perturb_priors(world: World, seed: int, *, max_m: float = 0.10,
                   max_rad: float = np.radians(30.0)) -> World:
    """Each fittable instance moved by up to ``max_m`` in the plane and turned up to ``max_rad``."""
    rng = np.random.default_rng(seed)
    for name in sorted(world.instances):
        if not _fittable(world, name):
            continue
        pose = world.instance(name).pose
        assert pose is not None
        r, a = max_m * np.sqrt(rng.uniform()), rng.uniform(0, 2 * np.pi)
        delta = Pose.from_xyz_rpy([r * np.cos(a), r * np.sin(a), 0.0],
                                  [0.0, 0.0, rng.uniform(-max_rad, max_rad)])
        world = world.with_instance_pose(
            name, Pose(delta.rotation @ pose.rotation, pose.translation_m + delta.translation_m))
    return world


@dataclass
class Perception:
    """The fits of one run: who was fitted, who waits to come into view."""

    sim: Any
    robot: Any
    """A :class:`~costeer.perception.belief.PerceivedRobot`."""
    world: World
    """The belief: priors, replaced by fits as they come."""
    seed: int = 0
    camera: str = "head"
    frames: int = 8
    pending: list[str] = field(default_factory=list)
    fitted: dict[str, dict[str, Any]] = field(default_factory=dict)
    retry_s: float = 1.0
    """An object still out of view is looked for again at most this often [s, sim time]."""

    def __post_init__(self) -> None:
        from costeer.perception.mounts import DEFAULT_SENSORS
        from costeer.perception.sensors import DepthCamera

        self._camera = DepthCamera(DEFAULT_SENSORS.camera(self.camera), seed=self.seed)
        self._rng = np.random.default_rng(self.seed + 7)
        self._last_look_s = -np.inf

    def wanted(self, instance: str) -> None:
        """Execution asks for a frame of ``instance``: look if it is still unfitted."""
        if instance in self.pending and self.sim.time_s - self._last_look_s >= self.retry_s:
            self.look()

    def need(self, names: list[str]) -> None:
        """The objects to fit; until fitted, each is believed where its prior says."""
        self.pending = [n for n in names if _fittable(self.world, n) and n not in self.fitted]
        for name in self.pending:
            pose = self.world.instance(name).pose
            assert pose is not None
            self.robot.believe(name, pose)
        self.robot.on_frame = self.wanted

    def look(self) -> list[str]:
        """Fit every pending object now in view; return the names fitted."""
        if not self.pending:
            return []
        self._last_look_s = self.sim.time_s
        frame = self._camera.read(self.sim, frames=self.frames)
        done = []
        for name in list(self.pending):
            click = self._operator_click(frame, name)
            if click is None:
                continue
            try:
                fit = fit_instance(self.world, name, frame, click, seed=self.seed)
            except FitError:
                continue
            self.world = apply_fit(self.world, name, fit)
            self.robot.believe(name, fit.T_world_object)
            truth = self.sim.body_pose(name)
            self.fitted[name] = {
                "pos_err_m": float(np.linalg.norm(fit.T_world_object.translation_m
                                                  - truth.translation_m)),
                "yaw_observed": fit.observed.get("yaw", True), "time_s": self.sim.time_s}
            self.pending.remove(name)
            done.append(name)
        return done

    def _operator_click(self, frame: Any, name: str) -> tuple[float, float] | None:
        """Where a person would click: on the object if it is in view, else nowhere."""
        kind = fitter_for(self.world, name)
        truth = self.sim.body_pose(name)
        centre = truth.translation_m + truth.rotation @ np.array([0.0, 0.0, kind.click_lift_m])
        u, v = frame.project(centre[None])[0]
        h, w = frame.depth_m.shape
        if not (np.isfinite(u) and 0 <= u < w and 0 <= v < h):
            return None
        seen = frame.depth_m[int(v), int(u)]
        expected = (frame.T_world_camera.inverse().transform_point(centre))[2]
        if not np.isfinite(seen) or seen < expected - kind.size_m:
            return None  # something stands in front of it (a closed door)
        angle = self._rng.uniform(0, 2 * np.pi)
        d = self._rng.uniform(10, 20)
        return (float(u + d * np.cos(angle)), float(v + d * np.sin(angle)))

    def close(self) -> None:
        self._camera.close()
