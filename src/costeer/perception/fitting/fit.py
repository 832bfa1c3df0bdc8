"""Human-assisted affordance fitting (the DRC's section 5.1): a hint, primitives, a pose.

The operator picks what the object is and clicks near it; :func:`select_near_ray` keeps the
points near the click's ray, RANSAC finds the supporting surface and the object's primitives,
and the object's pose and parameters (within their ranges) follow from them:

- an upright cylinder with a handle (a mug): a circle in the plane of the support; its yaw is
  observed only through the handle (the one feature that breaks the symmetry); when no handle
  points are seen the handle is taken to face away from the sensor (the hidden side) and the
  yaw is reported as unobserved;
- a box standing on a support (a microwave): its top plane and its front face (the face the
  sensor sees, +X of the object, out through the door);
- a horizontal top (a table): its plane and the extent of its points.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from costeer.errors import InputError
from costeer.geometry import Pose
from costeer.perception.fitting.ransac import Plane, fit_circle_xy, fit_plane

__all__ = ["Fit", "FitError", "Hint", "fit_box_on_support", "fit_table_top",
           "fit_upright_cylinder", "select_near_ray"]

_UP = np.array([0.0, 0.0, 1.0])


class FitError(InputError):
    """The points near the hint do not show the object (too few, or no primitive found)."""


@dataclass(frozen=True)
class Hint:
    """A click: the ray from the camera through the clicked pixel (world frame)."""

    origin_m: np.ndarray
    direction: np.ndarray


@dataclass(frozen=True)
class Fit:
    """A fitted affordance: pose of the object frame, parameters, and how good it is."""

    T_world_object: Pose
    params: dict[str, float]
    inliers: int
    points: int
    time_ms: float
    observed: dict[str, bool] = field(default_factory=dict)
    """Which degrees of freedom the data fixed (``yaw`` False: kept from the prior)."""


def select_near_ray(points_m: np.ndarray, hint: Hint, radius_m: float) -> np.ndarray:
    """Points in front of the hint's origin within ``radius_m`` of its ray."""
    p = np.asarray(points_m, np.float32)
    d = np.asarray(hint.direction, np.float32)
    d = d / np.linalg.norm(d)
    rel = p - np.asarray(hint.origin_m, np.float32)
    along = rel @ d
    perp = rel - along[:, None] * d
    keep = (along > 0) & (np.einsum("ij,ij->i", perp, perp) < radius_m**2)
    return p[keep]


def _peel_planes(points: np.ndarray, rng: np.random.Generator, *, count: int, tries: int,
                 min_inliers: int, keep: Callable[[Plane], bool] = lambda _p: True,
                 **fit: Any) -> list[Plane]:
    """Fit a plane, take its points away, fit again: up to ``count`` planes that ``keep``.

    Each plane's ``inliers`` is a mask over all of ``points``; the largest come first.
    """
    left = np.ones(len(points), bool)
    out: list[Plane] = []
    for _ in range(tries):
        idx = np.flatnonzero(left)
        if len(idx) < min_inliers or len(out) == count:
            break
        plane = fit_plane(points[idx], rng=rng, **fit)
        if plane is None or plane.inliers.sum() < min_inliers:
            break
        mask = np.zeros(len(points), bool)
        mask[idx[plane.inliers]] = True
        left &= ~mask
        if keep(plane):
            out.append(Plane(plane.normal, plane.offset_m, mask))
    return out


def _horizontal_planes(points: np.ndarray, rng: np.random.Generator, *, count: int = 3,
                       min_inliers: int = 50) -> list[tuple[float, np.ndarray]]:
    """Up to ``count`` horizontal planes (height, inlier mask), largest first."""
    planes = _peel_planes(points, rng, count=count, tries=count, min_inliers=min_inliers,
                          normal_near=_UP, max_angle_rad=np.radians(8.0))
    return [(float(points[p.inliers, 2].mean()), p.inliers) for p in planes]


def _support(points: np.ndarray, rng: np.random.Generator) -> float:
    """Height of the surface the object stands on: the lowest large horizontal plane.

    Seen from above, a box's own top can be the largest plane near the hint; the support is
    the lowest plane at least a sixth the size of the largest.
    """
    return _support_of(_horizontal_planes(points, rng))


def _support_of(planes: list[tuple[float, np.ndarray]]) -> float:
    if not planes:
        raise FitError("no supporting surface near the hint: click on the object where it "
                       "stands on the table")
    largest = max(int(m.sum()) for _, m in planes)
    return min(z for z, m in planes if m.sum() >= largest / 6)


def fit_upright_cylinder(points_m: np.ndarray, hint: Hint, *, radius_m: tuple[float, float],
                         height_m: tuple[float, float],
                         handle_reach_m: float = 0.035, seed: int = 0,
                         region_m: float = 0.15, tol_m: float = 0.004) -> Fit:
    """A mug: origin at the bottom centre on its support, +X towards the handle."""
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    region = select_near_ray(points_m, hint, region_m)
    if len(region) < 100:
        raise FitError(f"only {len(region)} points near the hint (need 100)")
    z0 = _support(region, rng)
    above = region[(region[:, 2] > z0 + 0.006) & (region[:, 2] < z0 + height_m[1] + 0.02)]
    if len(above) < 30:
        raise FitError(f"only {len(above)} points stand above the support near the hint")
    # The object nearest the ray: keep the points within a mug's reach of the nearest one.
    circle = fit_circle_xy(above, radius_m=radius_m, tol_m=tol_m, rng=rng)
    if circle is None or circle.inliers.sum() < 30:
        raise FitError("no cylinder of radius "
                       f"{radius_m[0]:.3f}-{radius_m[1]:.3f} m near the hint")
    c, r = circle.centre_xy_m, circle.radius_m
    # The support's height where the object stands (a plane fitted over the whole region
    # may tilt by a fraction of a degree: millimetres at the object).
    rho = np.linalg.norm(region[:, :2] - c, axis=1)
    ring = region[(rho > r + 0.01) & (rho < r + 0.10) & (np.abs(region[:, 2] - z0) < 0.015)]
    if len(ring) >= 30:
        z0 = float(np.median(ring[:, 2]))
    wall = above[circle.inliers]
    height = float(np.clip(np.percentile(wall[:, 2], 99.5) - z0, *height_m))
    # The handle: points well outside the wall (3 sd of the wall's noise) within its reach.
    rho = np.linalg.norm(above[:, :2] - c, axis=1)
    handle = above[(rho > r + max(3 * tol_m, 0.010)) & (rho < r + handle_reach_m + tol_m)
                   & (above[:, 2] < z0 + height)]
    observed = len(handle) >= 15
    if observed:
        angles = np.arctan2(handle[:, 1] - c[1], handle[:, 0] - c[0])
        mean = np.arctan2(np.sin(angles).mean(), np.cos(angles).mean())
        spread = np.angle(np.exp(1j * (angles - mean)))
        yaw = float(mean + np.median(spread))  # the circular median: robust to stray points
    else:
        # No handle in view: it is on the side the sensor cannot see, facing away from it.
        away = c - np.asarray(hint.origin_m, float)[:2]
        yaw = float(np.arctan2(away[1], away[0]))
    pose = Pose.from_xyz_rpy([c[0], c[1], z0], [0.0, 0.0, yaw])
    return Fit(pose, {"radius": r, "height": height}, int(circle.inliers.sum()),
               len(points_m), (time.perf_counter() - t0) * 1e3,
               {"position": True, "yaw": observed})


def fit_box_on_support(points_m: np.ndarray, hint: Hint, *, front_offset_m: float = 0.0,
                       prior_yaw_rad: float = 0.0, seed: int = 0, region_m: float = 0.35,
                       size_m: dict[str, tuple[float, float]] | None = None) -> Fit:
    """A box on a support (a microwave): origin at the bottom centre, +X out of its front.

    ``front_offset_m`` is how far the front face stands in front of the box's own +X face
    (a microwave's door thickness). ``prior_yaw_rad`` (the pose the operator was given)
    tells the front from a side when both are in view.
    """
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    region = select_near_ray(points_m, hint, region_m)
    if len(region) < 200:
        raise FitError(f"only {len(region)} points near the hint (need 200)")
    planes = _horizontal_planes(region, rng, count=4)
    z0 = _support_of(planes)
    tops = [(z, m) for z, m in planes if z > z0 + 0.05]
    if not tops:
        raise FitError("no top face found above the support near the hint")
    z_top, top_mask = max(tops, key=lambda zm: int(zm[1].sum()))
    above = region[region[:, 2] > z0 + 0.02]
    top_pts = region[top_mask]
    sides = above[above[:, 2] < z_top - 0.02]
    faces = _vertical_planes(sides, rng)
    prior_x = np.array([np.cos(prior_yaw_rad), np.sin(prior_yaw_rad)])
    # A turned box shows two faces; the front is the large one that faces the prior's +X
    # (the prior may be 30 degrees off: a side is 90 degrees off).
    front = max(faces, key=lambda f: abs(f.normal[:2] @ prior_x) * np.sqrt(f.inliers.sum()))
    n = np.array([front.normal[0], front.normal[1], 0.0])
    n /= np.linalg.norm(n)
    if n @ (np.asarray(hint.origin_m) - sides[front.inliers].mean(axis=0)) < 0:
        n = -n  # +X faces the sensor: the side it sees
    t = np.cross(_UP, n)
    along, across = top_pts[:, :2] @ n[:2], top_pts[:, :2] @ t[:2]
    x_front = float(sides[front.inliers, :2].mean(axis=0) @ n[:2]) - front_offset_m
    x_back = _extent(along)[0]
    y_lo, y_hi = _extent(across)
    depth, width, height = x_front - x_back, float(y_hi - y_lo), z_top - z0
    if size_m:
        depth = float(np.clip(depth, *size_m.get("depth", (depth, depth))))
        width = float(np.clip(width, *size_m.get("width", (width, width))))
        height = float(np.clip(height, *size_m.get("height", (height, height))))
    centre = (x_front - depth / 2) * n[:2] + (y_lo + y_hi) / 2 * t[:2]
    yaw = float(np.arctan2(n[1], n[0]))
    pose = Pose.from_xyz_rpy([centre[0], centre[1], z0], [0.0, 0.0, yaw])
    return Fit(pose, {"depth": depth, "width": width, "height": height},
               int(top_mask.sum() + front.inliers.sum()), len(points_m),
               (time.perf_counter() - t0) * 1e3, {"position": True, "yaw": True})


def _extent(values: np.ndarray, bin_m: float = 0.01, min_count: int = 3) -> tuple[float, float]:
    """The ends of the unbroken run of occupied bins around the median of ``values``.

    Something else at the height of a box's top (a hand in front of it) joins its plane
    but not its run: a gap of one empty bin ends the box.
    """
    lo = float(values.min())
    counts = np.bincount(((values - lo) / bin_m).astype(np.int64))
    occupied = counts >= min_count
    i = j = int((np.median(values) - lo) / bin_m)
    while i > 0 and occupied[i - 1]:
        i -= 1
    while j + 1 < len(occupied) and occupied[j + 1]:
        j += 1
    inside = values[(values >= lo + i * bin_m) & (values < lo + (j + 1) * bin_m)]
    return float(np.percentile(inside, 0.5)), float(np.percentile(inside, 99.5))


def _vertical_planes(points: np.ndarray, rng: np.random.Generator, count: int = 3,
                     min_inliers: int = 100) -> list[Plane]:
    """Up to ``count`` planes whose normal is horizontal (within 8 degrees), largest first."""
    out = _peel_planes(points, rng, count=count, tries=3 * count, min_inliers=min_inliers,
                       keep=lambda p: abs(p.normal[2]) < np.sin(np.radians(8.0)),
                       hypotheses=256)
    if not out:
        raise FitError("no vertical face found near the hint")
    return out


def fit_table_top(points_m: np.ndarray, hint: Hint, *, seed: int = 0,
                  region_m: float = 0.6) -> Fit:
    """A table: origin on the floor below the top's centre, the top's height and extent.

    Of the horizontal planes near the hint, the top is the first one the click's ray meets
    where the plane has points (a box standing on the table has a higher, smaller plane).
    """
    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    region = select_near_ray(points_m, hint, region_m)
    planes = _horizontal_planes(region, rng, count=4, min_inliers=100)
    origin = np.asarray(hint.origin_m, float)
    d = np.asarray(hint.direction, float) / np.linalg.norm(hint.direction)
    hits = []
    for z, mask in planes:
        if abs(d[2]) < 1e-6 or (z - origin[2]) / d[2] <= 0:
            continue
        at = origin + (z - origin[2]) / d[2] * d
        near = np.linalg.norm(region[mask, :2] - at[:2], axis=1) < 0.05
        if near.sum() >= 20:
            hits.append(((z - origin[2]) / d[2], z, mask))
    if not hits:
        raise FitError("no horizontal top under the click")
    _, z, mask = min(hits, key=lambda h: h[0])
    top = region[mask]
    (x0, x1), (y0, y1) = _extent(top[:, 0]), _extent(top[:, 1])
    pose = Pose.from_xyz_rpy([(x0 + x1) / 2, (y0 + y1) / 2, 0.0], [0.0, 0.0, 0.0])
    return Fit(pose, {"height": z, "depth": x1 - x0, "width": y1 - y0}, int(mask.sum()),
               len(points_m), (time.perf_counter() - t0) * 1e3,
               {"position": True, "yaw": False})
