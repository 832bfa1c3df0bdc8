"""The simulated scene in the browser: every visible MuJoCo geom, posed from the live physics.

The robot and the objects are drawn from the model the simulation runs (the robot's MJCF is
prepared from the same URDF Drake loads), so the operator sees what physics does: the door
swinging open, the mug in the hand. Geoms are merged per body and colour into one triangle
mesh each; after that only body poses travel to the browser.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

__all__ = ["BodyMesh", "SimView", "body_meshes"]

_HIDDEN_GROUPS = {3, 4, 5}
"""MuJoCo geom groups not drawn (collision-only geometry)."""


@dataclass(frozen=True, eq=False)
class BodyMesh:
    """The visible geometry of one body in one colour, in the body's frame."""

    body: int
    body_name: str
    vertices: np.ndarray
    faces: np.ndarray
    rgba: tuple[float, float, float, float]


def _geom_mesh(model: Any, g: int) -> Any:
    import mujoco
    import trimesh

    kind = int(model.geom_type[g])
    size = model.geom_size[g]
    T = mujoco.mjtGeom
    if kind == T.mjGEOM_BOX:
        mesh = trimesh.creation.box(extents=2 * size)
    elif kind == T.mjGEOM_SPHERE:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=size[0])
    elif kind == T.mjGEOM_CYLINDER:
        mesh = trimesh.creation.cylinder(radius=size[0], height=2 * size[1], sections=24)
    elif kind == T.mjGEOM_CAPSULE:
        mesh = trimesh.creation.capsule(radius=size[0], height=2 * size[1], count=[12, 12])
    elif kind == T.mjGEOM_ELLIPSOID:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
        mesh.apply_scale(size)
    elif kind == T.mjGEOM_MESH:
        m = int(model.geom_dataid[g])
        v0, nv = int(model.mesh_vertadr[m]), int(model.mesh_vertnum[m])
        f0, nf = int(model.mesh_faceadr[m]), int(model.mesh_facenum[m])
        mesh = trimesh.Trimesh(model.mesh_vert[v0:v0 + nv].copy(),
                               model.mesh_face[f0:f0 + nf].copy(), process=False)
    else:
        return None  # planes (the floor) and height fields: the viewer's grid stands in
    from costeer.geometry.se3 import matrix_from_quat

    T_body_geom = np.eye(4)
    T_body_geom[:3, :3] = matrix_from_quat(model.geom_quat[g])
    T_body_geom[:3, 3] = model.geom_pos[g]
    mesh.apply_transform(T_body_geom)
    return mesh


def _rgba(model: Any, g: int) -> tuple[float, float, float, float]:
    mat = int(model.geom_matid[g])
    rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[g]
    r, g_, b, a = (round(float(c), 3) for c in rgba)
    return (r, g_, b, a)


def simplify(vertices: np.ndarray, faces: np.ndarray, cell_m: float) -> tuple[np.ndarray,
                                                                            np.ndarray]:
    """Vertex clustering: merge vertices within ``cell_m`` cells, drop collapsed triangles.

    The robot's visual meshes carry about 130k triangles, more than a browser without a GPU
    draws smoothly; at an operator's viewing distance 3 mm cells look the same.
    """
    keys = np.floor(vertices / cell_m).astype(np.int64)
    _, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    merged = np.zeros((len(counts), 3))
    np.add.at(merged, inverse, vertices)
    merged /= counts[:, None]
    f = inverse[faces]
    keep = (f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])
    return merged, f[keep].astype(np.int32)


def body_meshes(model: Any, cell_m: float | None = 0.003) -> list[BodyMesh]:
    """Visible geoms of every body but the world, merged per (body, colour).

    Meshes are simplified with :func:`simplify` (``cell_m=None`` keeps them as they are).
    """
    import trimesh

    groups: dict[tuple[int, tuple[float, float, float, float]], list[Any]] = defaultdict(list)
    for g in range(model.ngeom):
        body = int(model.geom_bodyid[g])
        if body == 0 or int(model.geom_group[g]) in _HIDDEN_GROUPS:
            continue
        rgba = _rgba(model, g)
        if rgba[3] <= 0.0:
            continue
        mesh = _geom_mesh(model, g)
        if mesh is not None:
            groups[(body, rgba)].append(mesh)
    out = []
    for (body, rgba), meshes in groups.items():
        merged = cast("trimesh.Trimesh", trimesh.util.concatenate(meshes))  # meshes in, a mesh out
        vertices = np.asarray(merged.vertices, dtype=float)
        faces = np.asarray(merged.faces, dtype=np.int32)
        if cell_m is not None and len(faces) > 2000:
            vertices, faces = simplify(vertices, faces, cell_m)
        out.append(BodyMesh(body, model.body(body).name, vertices, faces, rgba))
    return out


class SimView:
    """Scene nodes under ``/sim`` for a simulation's bodies, posed by :meth:`update`."""

    def __init__(self, server: Any, model: Any, root: str = "/sim", *, shadows: bool = True):
        self.server = server
        self.frames: dict[int, Any] = {}
        for i, mesh in enumerate(body_meshes(model)):
            # viser nests nodes by their "/"-separated names; bodies are posed in the world
            # frame, so their names must not nest ("lab_microwave/door").
            node = f"{root}/{mesh.body_name.replace('/', '__')}"
            if mesh.body not in self.frames:
                self.frames[mesh.body] = server.scene.add_frame(node, show_axes=False)
            color = tuple(int(255 * c) for c in mesh.rgba[:3])
            opacity = mesh.rgba[3] if mesh.rgba[3] < 1.0 else None
            server.scene.add_mesh_simple(
                f"{node}/mesh_{i}",
                mesh.vertices, mesh.faces, color=color, opacity=opacity, flat_shading=False,
                cast_shadow=shadows, receive_shadow=shadows)
        self._last: dict[int, np.ndarray] = {}

    def update(self, xpos: np.ndarray, xquat: np.ndarray) -> None:
        """Pose every body from ``data.xpos``/``data.xquat`` (copies taken under the sim lock).

        Only bodies that moved (more than 0.1 mm or 1e-4 in the quaternion) are sent, so a
        still scene costs the browser nothing.
        """
        with self.server.atomic():
            for body, frame in self.frames.items():
                pose = np.concatenate([xpos[body], xquat[body]])
                last = self._last.get(body)
                if last is not None and np.allclose(last, pose, atol=1e-4):
                    continue
                self._last[body] = pose
                frame.position = tuple(xpos[body])
                frame.wxyz = tuple(xquat[body])
