"""Mesh conversion for prepared robot models: every mesh becomes Wavefront .obj.

MuJoCo cannot read Collada (.dae) and Drake reads only .obj, so each source mesh is loaded
with trimesh (scene-graph transforms applied) and written as one .obj per coloured part.
Collada files declare an up axis; a loader that ignores it hands back the mesh rotated by 90
degrees. :func:`check_same_extent` compares a converted visual mesh with its collision
counterpart (or its source) and refuses a rotated or rescaled result.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np

from costeer.errors import RobotError

if TYPE_CHECKING:
    import trimesh

RGBA = tuple[float, float, float, float]

__all__ = ["MeshPart", "check_same_extent", "convert_mesh", "mesh_bounds"]


@dataclass(frozen=True)
class MeshPart:
    """One converted part of a mesh: an .obj file and its colour."""

    filename: str
    """File name inside the prepared model's ``meshes/`` folder."""
    rgba: tuple[float, float, float, float]
    """Colour of the part (from the source material), each in [0, 1]."""


def _parts(source: Path) -> list[tuple[trimesh.Trimesh, RGBA]]:
    import trimesh

    loaded = trimesh.load(str(source))
    if isinstance(loaded, trimesh.Trimesh):
        return [(loaded, _colour(loaded))]
    if not isinstance(loaded, trimesh.Scene):
        raise RobotError(f"mesh {source} is a {type(loaded).__name__}, not a mesh or a scene")
    parts = []
    for node in loaded.graph.nodes_geometry:
        transform, geom_name = loaded.graph[node]
        geometry = loaded.geometry[geom_name]
        if not isinstance(geometry, trimesh.Trimesh):
            continue  # lines and points in a scene have no surface to collide with or draw
        mesh = geometry.copy()
        mesh.apply_transform(transform)
        parts.append((mesh, _colour(mesh)))
    if not parts:
        raise RobotError(f"mesh {source} holds no geometry")
    return parts


def _colour(mesh: object) -> tuple[float, float, float, float]:
    visual = getattr(mesh, "visual", None)
    material = getattr(visual, "material", None)
    colour = getattr(material, "main_color", None)
    if colour is None:
        colour = getattr(visual, "main_color", None)
    if colour is None:
        return (0.7, 0.7, 0.7, 1.0)
    c = np.asarray(colour, dtype=float)[:4] / 255.0
    return (float(c[0]), float(c[1]), float(c[2]), 1.0)


def convert_mesh(source: Path, out_dir: Path, stem: str, split_colours: bool) -> list[MeshPart]:
    """Convert ``source`` into ``out_dir/stem*.obj``.

    With ``split_colours`` a multi-material mesh gives one part per material (for visuals);
    otherwise all parts are merged into one file (for collision geometry).
    """
    import trimesh

    parts = _parts(source)
    if not split_colours or len(parts) == 1:
        merged = cast("trimesh.Trimesh", trimesh.util.concatenate([p for p, _ in parts]))
        groups = [(merged, parts[0][1])]
    else:
        groups = parts
    out = []
    for i, (mesh, rgba) in enumerate(groups):
        name = f"{stem}.obj" if len(groups) == 1 else f"{stem}_{i}.obj"
        plain = trimesh.Trimesh(vertices=mesh.vertices, faces=mesh.faces, process=False)
        plain.export(str(out_dir / name), file_type="obj", include_normals=False,
                     include_texture=False)
        out.append(MeshPart(name, rgba))
    return out


def mesh_bounds(paths: list[Path]) -> np.ndarray:
    """Axis-aligned bounds (2x3, [m]) of the union of meshes."""
    import trimesh

    meshes = [trimesh.load_mesh(str(p)) for p in paths]
    vertices = np.vstack([m.vertices for m in meshes])
    return np.array([vertices.min(axis=0), vertices.max(axis=0)])


def check_same_extent(converted: np.ndarray, reference: np.ndarray, what: str,
                      tol_m: float = 0.01) -> None:
    """Refuse a converted mesh whose bounds differ from the reference's (rotated or scaled).

    A 90-degree Z-up/Y-up mix-up swaps two extents, which moves the bounds by centimetres
    for any link of an arm; ``tol_m`` allows small differences between visual and collision
    meshes of the same link.
    """
    error = float(np.max(np.abs(np.asarray(converted) - np.asarray(reference))))
    if error > tol_m:
        raise RobotError(
            f"converted mesh {what} does not line up with its reference: bounds differ by "
            f"{error:.3f} m (> {tol_m} m); {np.round(converted, 3).tolist()} vs "
            f"{np.round(reference, 3).tolist()} (a Collada up-axis problem?)"
        )
