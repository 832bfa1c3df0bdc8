"""Vectorised RANSAC for the primitives affordances are made of: planes and upright circles.

All hypotheses of a round are scored at once as one (hypotheses x points) array in float32,
which is what makes 50k points fit in tens of milliseconds in numpy (a loop over hypotheses
costs about 20x more: ``benchmarks/perception.py`` measures both). Each winner is refined by
least squares on its inliers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Circle", "Plane", "fit_circle_xy", "fit_plane", "local_triples", "refine_circle"]


@dataclass(frozen=True)
class Plane:
    normal: np.ndarray
    """Unit normal."""
    offset_m: float
    """``normal . p + offset_m = 0`` on the plane."""
    inliers: np.ndarray
    """Boolean mask over the input points."""


@dataclass(frozen=True)
class Circle:
    centre_xy_m: np.ndarray
    radius_m: float
    inliers: np.ndarray


def local_triples(sub: np.ndarray, hypotheses: int, local_m: float,
                  rng: np.random.Generator) -> np.ndarray:
    """Index triples (H x 3) of points that share a grid cell of side ``local_m``.

    In clutter, three points drawn from anywhere rarely share a surface; drawn from one
    neighbourhood they mostly do. Points are sorted by cell once, and each hypothesis draws
    its anchor anywhere and its two partners from the anchor's cell.
    """
    cell = np.floor(sub / local_m).astype(np.int64)
    key = cell[:, 0] * 73856093
    for axis, prime in zip(range(1, cell.shape[1]), (19349663, 83492791), strict=False):
        key ^= cell[:, axis] * prime
    order = np.argsort(key, kind="stable")
    keys = key[order]
    anchor = rng.integers(0, len(sub), size=hypotheses)
    lo = np.searchsorted(keys, keys[anchor], "left")
    hi = np.searchsorted(keys, keys[anchor], "right")
    partners = lo[:, None] + (rng.random((hypotheses, 2)) * (hi - lo)[:, None]).astype(np.int64)
    return order[np.column_stack([anchor, partners])]


def fit_plane(points_m: np.ndarray, *, tol_m: float = 0.006, hypotheses: int = 192,
              rng: np.random.Generator, normal_near: np.ndarray | None = None,
              max_angle_rad: float = np.pi, sample: int = 4096,
              local_m: float = 0.08) -> Plane | None:
    """The plane with most points within ``tol_m``, optionally within an angle of a normal.

    Hypotheses come from local triples of a random subsample of ``sample`` points and are
    scored on it; the winner's inliers are then counted on all points and refitted by SVD.
    """
    p = np.asarray(points_m, np.float32)
    if len(p) < 3:
        return None
    sub = p[rng.choice(len(p), size=min(sample, len(p)), replace=False)]
    idx = local_triples(sub, hypotheses, local_m, rng)
    a, b, c = sub[idx[:, 0]], sub[idx[:, 1]], sub[idx[:, 2]]
    n = np.cross(b - a, c - a)
    norm = np.linalg.norm(n, axis=1)
    good = norm > 1e-9
    n[good] /= norm[good, None]
    if normal_near is not None:
        cos = np.abs(n @ np.asarray(normal_near, np.float32))
        good &= cos >= np.cos(max_angle_rad)
    if not good.any():
        return None
    n, a = n[good], a[good]
    d = -np.einsum("ij,ij->i", n, a)
    score = (np.abs(sub @ n.T + d) < tol_m).sum(axis=0)
    best = int(np.argmax(score))
    normal, offset = n[best].astype(np.float64), float(d[best])
    for _ in range(2):  # refit on the inliers, then recount
        inl = np.abs(p @ normal + offset) < tol_m
        if inl.sum() < 3:
            return None
        q = p[inl].astype(np.float64)
        centroid = q.mean(axis=0)
        normal = np.linalg.svd(q - centroid, full_matrices=False)[2][-1]
        offset = -float(normal @ centroid)
    inl = np.abs(p @ normal + offset) < tol_m
    return Plane(normal, offset, inl)


def fit_circle_xy(points_m: np.ndarray, *, radius_m: tuple[float, float],
                  tol_m: float = 0.003, hypotheses: int = 256, rng: np.random.Generator,
                  sample: int = 4096) -> Circle | None:
    """An upright cylinder's circle in XY: most points within ``tol_m`` of its rim."""
    xy = np.asarray(points_m, np.float32)[:, :2]
    if len(xy) < 3:
        return None
    sub = xy[rng.choice(len(xy), size=min(sample, len(xy)), replace=False)]
    idx = local_triples(sub, hypotheses, 2.0 * radius_m[1], rng)
    centre, r = _circumcircle(sub[idx[:, 0]], sub[idx[:, 1]], sub[idx[:, 2]])
    ok = np.isfinite(r) & (r >= radius_m[0]) & (r <= radius_m[1])
    if not ok.any():
        return None
    centre, r = centre[ok], r[ok]
    dist = np.sqrt(((sub[:, None, :] - centre[None]) ** 2).sum(-1))
    score = (np.abs(dist - r[None]) < tol_m).sum(axis=0)
    best = int(np.argmax(score))
    return refine_circle(xy, centre[best], float(r[best]), radius_m=radius_m, tol_m=tol_m)


def refine_circle(xy: np.ndarray, centre: np.ndarray, radius: float, *,
                  radius_m: tuple[float, float], tol_m: float, iterations: int = 8) -> Circle:
    """Geometric least-squares circle (Gauss-Newton) on the inliers of a first guess.

    The radius is kept within its bounds (a template's parameter range).
    """
    xy = np.asarray(xy, np.float64)
    c = np.asarray(centre, np.float64)
    r = float(radius)
    for _ in range(iterations):
        d = np.linalg.norm(xy - c, axis=1)
        inl = np.abs(d - r) < max(tol_m, 1e-4)
        if inl.sum() < 3:
            break
        q, dq = xy[inl], d[inl]
        u = (q - c) / dq[:, None]
        J = np.column_stack([-u, -np.ones(len(q))])   # d(residual)/d(cx, cy, r)
        res = dq - r
        step = np.linalg.lstsq(J, -res, rcond=None)[0]
        c = c + step[:2]
        r = float(np.clip(r + step[2], *radius_m))
        if np.linalg.norm(step) < 1e-6:
            break
    d = np.linalg.norm(xy - c, axis=1)
    return Circle(c, r, np.abs(d - r) < tol_m)


def _circumcircle(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centres (H x 2) and radii (H) of the circles through three points each (NaN: collinear)."""
    ax, ay, bx, by, cx, cy = a[:, 0], a[:, 1], b[:, 0], b[:, 1], c[:, 0], c[:, 1]
    d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    with np.errstate(divide="ignore", invalid="ignore"):
        ux = ((ax**2 + ay**2) * (by - cy) + (bx**2 + by**2) * (cy - ay)
              + (cx**2 + cy**2) * (ay - by)) / d
        uy = ((ax**2 + ay**2) * (cx - bx) + (bx**2 + by**2) * (ax - cx)
              + (cx**2 + cy**2) * (bx - ax)) / d
    centre = np.column_stack([ux, uy])
    r = np.sqrt((ax - ux) ** 2 + (ay - uy) ** 2)
    r[~np.isfinite(d) | (np.abs(d) < 1e-12)] = np.nan
    return centre, r
