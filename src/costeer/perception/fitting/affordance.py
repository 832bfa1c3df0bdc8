"""Fit a world instance from a camera frame and a click, and put the fit into the world.

The operator picks the instance (its class says which fitter applies: a registry by class,
inherited by subclasses) and clicks near it in the image; the points of a window around the
click (224 x 224 pixels for a mug, about 50k points; more for a large object) go to the
fitter with the click's ray as the hint.
Parameter ranges are the instance's properties +-50% (the object template's min/max once a
template declares them). :func:`apply_fit` returns the world with the fitted pose and
parameters; the next plan uses it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from costeer.errors import InputError, format_choices
from costeer.perception.fitting.fit import (
    Fit,
    Hint,
    fit_box_on_support,
    fit_table_top,
    fit_upright_cylinder,
)
from costeer.world import World

__all__ = ["FITTERS", "WINDOW_PX", "Fitter", "apply_fit", "fit_instance", "fit_instance_on",
           "fitter_for"]

WINDOW_PX = 224
"""Side of the pixel window around a click whose points are fitted (about 50k points)."""

FitFn = Callable[[np.ndarray, Hint, dict[str, float], float, int], Fit]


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


def _range(props: dict[str, float], key: str, default: float) -> tuple[float, float]:
    value = float(props.get(key, default))
    return 0.5 * value, 1.5 * value


def _mug(points: np.ndarray, hint: Hint, props: dict[str, float], prior_yaw: float,
         seed: int) -> Fit:
    return fit_upright_cylinder(points, hint, radius_m=_range(props, "radius", 0.035),
                                height_m=_range(props, "height", 0.10), seed=seed)


def _microwave(points: np.ndarray, hint: Hint, props: dict[str, float], prior_yaw: float,
               seed: int) -> Fit:
    size = {k: _range(props, k, d) for k, d in (("depth", 0.36), ("width", 0.5), ("height", 0.3))}
    return fit_box_on_support(points, hint, front_offset_m=float(props.get("door_thickness",
                                                                           0.02)),
                              size_m=size, prior_yaw_rad=prior_yaw, seed=seed)


def _table(points: np.ndarray, hint: Hint, props: dict[str, float], prior_yaw: float,
           seed: int) -> Fit:
    return fit_table_top(points, hint, seed=seed)


FITTERS: dict[str, Fitter] = {"_mug": Fitter(_mug), "_container": Fitter(_mug),
                              "_microwave": Fitter(_microwave, 400, 0.15, 0.35),
                              "_table": Fitter(_table, 480, 0.72, 0.4)}
"""Class -> fitter; an instance uses the fitter of its class or nearest ancestor."""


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
    origin, direction = frame.ray(u, v)
    return fit_instance_on(world, instance, points, Hint(origin, direction), seed=seed)


def fit_instance_on(world: World, instance: str, points_world_m: np.ndarray, hint: Hint, *,
                    seed: int = 0) -> Fit:
    """Fit ``instance`` to world points with a hint ray (a click in the 3-D view)."""
    fitter = fitter_for(world, instance)
    inst = world.instance(instance)
    props = {k: float(x) for k, x in inst.properties.items()
             if isinstance(x, int | float) and not isinstance(x, bool)}
    prior_yaw = float(inst.pose.rpy[2]) if inst.pose is not None else 0.0
    return fitter.fit(points_world_m, hint, props, prior_yaw, seed)


def apply_fit(world: World, instance: str, fit: Fit) -> World:
    """The world with the instance at the fitted pose and its fitted parameters."""
    world = world.with_instance_pose(instance, fit.T_world_object)
    inst = world.instance(instance)
    props = {**inst.properties, **{k: round(v, 4) for k, v in fit.params.items()
                                   if k in inst.properties}}
    return replace(world, instances={**world.instances,
                                     instance: replace(inst, properties=props)})
