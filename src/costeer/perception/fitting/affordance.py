"""Fit a world instance from a camera frame and a click, and put the fit into the world.

The operator picks the instance (its class says which fitter applies: a registry by class,
inherited by subclasses) and clicks near it in the image; the points of a window around the
click (224 x 224 pixels for a mug, about 50k points; more for a large object) go to the
fitter with the click's ray as the hint.
Parameters are searched near the world's values (+-30%) within the object template's min/max
(``library/objects``); the feature that
breaks a symmetric object's symmetry (a mug's handle: the shapes its template's ``symmetry``
excepts) tells how far to look for it. :func:`apply_fit` returns the world with the fitted
pose and parameters; the next plan uses it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from costeer.errors import InputError, format_choices
from costeer.geometry import Pose
from costeer.perception.fitting.fit import (
    Fit,
    Hint,
    fit_box_on_support,
    fit_table_top,
    fit_upright_cylinder,
)
from costeer.world import World

__all__ = [
    "FITTERS",
    "WINDOW_PX",
    "Fitter",
    "Known",
    "apply_fit",
    "fit_instance",
    "fit_instance_on",
    "fitter_for",
    "known_of",
]

WINDOW_PX = 224
"""Side of the pixel window around a click whose points are fitted (about 50k points)."""
MAX_POINTS = 50_000
"""A larger window (a large object) is thinned to this many points, evenly at random."""

FitFn = Callable[[np.ndarray, Hint, "Known", float, int], Fit]


@dataclass(frozen=True)
class Known:
    """What is known before a fit: parameter values and the ranges a fit may search.

    Ranges are the world's value +-30% within the template's min/max.
    """

    values: dict[str, float]
    ranges: dict[str, tuple[float, float]]
    feature_reach_m: float | None = None
    """How far the symmetry-breaking feature (a handle) stands out of the body [m]."""

    def range(self, key: str, default: float) -> tuple[float, float]:
        if key in self.ranges:
            return self.ranges[key]
        value = self.values.get(key, default)
        return 0.7 * value, 1.3 * value


@dataclass(frozen=True)
class Fitter:
    """How one kind of object is fitted: the function and the image window it needs."""

    fit: FitFn
    window_px: int = WINDOW_PX
    """Side of the window around the click; a large object needs its whole outline."""
    click_lift_m: float = 0.05
    """Where on the object a person clicks: this far above its origin (its bottom centre)."""
    size_m: float = 0.06
    """About how far the object's visible surface lies in front of that point."""


def _mug(points: np.ndarray, hint: Hint, known: Known, prior_yaw: float, seed: int) -> Fit:
    return fit_upright_cylinder(points, hint, radius_m=known.range("radius", 0.035),
                                height_m=known.range("height", 0.10),
                                handle_reach_m=known.feature_reach_m or 0.035, seed=seed)


def _microwave(points: np.ndarray, hint: Hint, known: Known, prior_yaw: float,
               seed: int) -> Fit:
    size = {k: known.range(k, d) for k, d in (("depth", 0.36), ("width", 0.5), ("height", 0.3))}
    return fit_box_on_support(points, hint,
                              front_offset_m=known.values.get("door_thickness", 0.02),
                              size_m=size, prior_yaw_rad=prior_yaw, seed=seed)


def _table(points: np.ndarray, hint: Hint, known: Known, prior_yaw: float, seed: int) -> Fit:
    return fit_table_top(points, hint, seed=seed)


def known_of(world: World, instance: str) -> Known:
    """The instance's parameters and ranges from its template, and its feature's reach."""
    from costeer.objects import library_for, parameters_of, resolve, shapes_at

    inst = world.instance(instance)
    template = library_for(world).template_for(world, inst.class_name)
    if template is None:
        return Known({k: float(x) for k, x in inst.properties.items()
                      if isinstance(x, int | float) and not isinstance(x, bool)}, {})
    values = parameters_of(template, inst, world.source)
    ranges = {}
    for name, p in template.parameters.items():
        v = values[name]
        # Near the value the world gives (+-30%: a RANSAC over every mug size finds circles
        # in clutter), never outside the template's own limits.
        lo, hi = 0.7 * v, 1.3 * v
        ranges[name] = (max(lo, p.min) if p.min is not None else lo,
                        min(hi, p.max) if p.max is not None else hi)
    reach = None
    excepted = set(template.symmetry.get("except", ()))
    if excepted:
        model = resolve(template, inst, world.source)
        radius = values.get("radius", 0.0)
        for shape in shapes_at(model, Pose.identity(), collides_only=False):
            if shape.name.split("/", 1)[-1] in excepted:
                xy = shape.T_world_shape.translation_m[:2]
                half = 0.5 * shape.size_m[0] if shape.kind == "box" else 0.0
                r = float(np.linalg.norm(xy)) + half - radius
                reach = r if reach is None else max(reach, r)
    return Known(values, ranges, reach)


FITTERS: dict[str, Fitter] = {"_mug": Fitter(_mug), "_container": Fitter(_mug),
                              "_microwave": Fitter(_microwave, 400, 0.15, 0.35),
                              "_table": Fitter(_table, 480, 0.72, 0.4)}
"""Class -> fitter; an instance uses the fitter of its class or nearest ancestor."""


def fittable(world: World, instance: str) -> bool:
    """True for an object (not a robot) whose class or an ancestor has a fitter."""
    inst = world.instance(instance)
    return not inst.is_robot and any(c in FITTERS for c in world.ancestors(inst.class_name))


def fitter_for(world: World, instance: str) -> Fitter:
    inst = world.instance(instance)
    for cls in world.ancestors(inst.class_name):
        if cls in FITTERS:
            return FITTERS[cls]
    raise InputError(f"no fitter for {instance!r} (class {inst.class_name!r}); "
                     f"{format_choices(inst.class_name, FITTERS, 'fittable classes')}")


def fit_instance(world: World, instance: str, frame: Any, click_uv: tuple[float, float], *,
                 seed: int = 0) -> Fit:
    """Fit ``instance`` to a :class:`~costeer.perception.sensors.CameraFrame` from a click."""
    fitter = fitter_for(world, instance)
    u, v = click_uv
    half = fitter.window_px // 2
    points = frame.points_world_m(window=(u - half, v - half, u + half, v + half))
    if len(points) > MAX_POINTS:
        keep = np.random.default_rng(seed).choice(len(points), MAX_POINTS, replace=False)
        points = points[np.sort(keep)]
    origin, direction = frame.ray(u, v)
    return fit_instance_on(world, instance, points, Hint(origin, direction), seed=seed)


def fit_instance_on(world: World, instance: str, points_world_m: np.ndarray, hint: Hint, *,
                    seed: int = 0) -> Fit:
    """Fit ``instance`` to world points with a hint ray (a click in the 3-D view)."""
    fitter = fitter_for(world, instance)
    inst = world.instance(instance)
    prior_yaw = float(inst.pose.rpy[2]) if inst.pose is not None else 0.0
    return fitter.fit(points_world_m, hint, known_of(world, instance), prior_yaw, seed)


def apply_fit(world: World, instance: str, fit: Fit) -> World:
    """The world with the instance at the fitted pose and its fitted parameters."""
    world = world.with_instance_pose(instance, fit.T_world_object)
    inst = world.instance(instance)
    props = {**inst.properties, **{k: round(v, 4) for k, v in fit.params.items()
                                   if k in inst.properties}}
    return replace(world, instances={**world.instances,
                                     instance: replace(inst, properties=props)})
