"""The Drake side of a robot: a MultibodyPlant with frames, limits, FK, CoM and distances.

Built from a URDF (for costeer's robots: the *prepared* description that the MuJoCo model is
built from too, see :meth:`KinematicModel.for_robot`), welded to the world at the robot
instance's pose, or mounted on a planar joint (x, y, yaw) when a planner may move the base.
Obstacles are primitive shapes welded to the world so that minimum-distance constraints see
them. One plant context is reused by every constraint: a model is not thread-safe.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from costeer.errors import MotionError, format_choices
from costeer.geometry import Pose
from costeer.motion.collisions import CollisionQueries
from costeer.motion.frames import WORLD_FRAME, LinkFrame, as_link_frame

if TYPE_CHECKING:  # pydrake is read as untyped (pyproject.toml): these name what is meant
    from pydrake.geometry import SceneGraph, Shape
    from pydrake.math import RigidTransform
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.multibody.tree import Frame
    from pydrake.systems.framework import Diagram

    from costeer.robot.description import RobotDescription

__all__ = ["ROBOT_FRAME", "KinematicModel", "Obstacle"]

ROBOT_FRAME = "robot"
"""Name of the robot's root frame as a constraint's ``reference`` (the "robot frame")."""

_SAMPLE_LIMIT_RAD = np.pi  # sampling range of unlimited (continuous) joints


@dataclass(frozen=True)
class Obstacle:
    """A primitive shape fixed in the world, for collision (minimum-distance) checks."""

    name: str
    shape: str
    """``box`` (size: full extents x, y, z), ``sphere`` (radius), ``cylinder`` (radius, length),
    ``capsule`` (radius, length of the straight part; both along the shape's Z)."""
    size_m: tuple[float, ...]
    pose: Pose
    """``T_world_shape``: the shape's centre and axes in the world [m, rad]."""


def _rigid(pose: Pose) -> RigidTransform:
    from pydrake.math import RigidTransform, RotationMatrix

    return RigidTransform(RotationMatrix(np.asarray(pose.rotation)), np.asarray(pose.translation_m))


def _shape(obstacle: Obstacle) -> Shape:
    from pydrake.geometry import Box, Capsule, Cylinder, Sphere

    s = obstacle.size_m
    if obstacle.shape == "box" and len(s) == 3:
        return Box(*s)
    if obstacle.shape == "sphere" and len(s) == 1:
        return Sphere(s[0])
    if obstacle.shape == "cylinder" and len(s) == 2:
        return Cylinder(s[0], s[1])
    if obstacle.shape == "capsule" and len(s) == 2:
        return Capsule(s[0], s[1])
    raise MotionError(f"obstacle {obstacle.name!r}: bad shape {obstacle.shape!r} with size {s}; "
                      "valid shapes: box (3 sizes), cylinder (2), capsule (2), sphere (1)")


class KinematicModel(CollisionQueries):
    """One robot as a Drake plant; build it with :meth:`from_urdf` or :meth:`for_robot`."""

    description: RobotDescription | None = None
    """The prepared description it was built from (:meth:`for_robot`; None from a URDF)."""

    def __init__(self, diagram: Diagram, plant: MultibodyPlant, scene_graph: SceneGraph,
                 root_link: str,
                 fixed_positions: Mapping[str, float], nominal: Mapping[str, float] | None,
                 name: str = "robot"):
        self.name = name
        self.diagram, self.plant, self.scene_graph = diagram, plant, scene_graph
        self.root_link = root_link
        self.root_context = diagram.CreateDefaultContext()
        self.context = plant.GetMyMutableContextFromRoot(self.root_context)
        names = plant.GetPositionNames(add_model_instance_prefix=False, always_add_suffix=False)
        self.position_names: tuple[str, ...] = tuple(names)
        unknown = set(fixed_positions) - set(names)
        if unknown:
            bad = sorted(unknown)[0]
            raise MotionError(f"unknown joint {bad!r}; {format_choices(bad, names, 'joints')}")
        lower = np.array(plant.GetPositionLowerLimits(), dtype=float)
        upper = np.array(plant.GetPositionUpperLimits(), dtype=float)
        default = np.clip(np.zeros(len(names)), lower, upper)
        for k, v in (nominal or {}).items():
            default[self.index(k)] = v
        for k, v in fixed_positions.items():
            lower[self.index(k)] = upper[self.index(k)] = default[self.index(k)] = v
        self.lower, self.upper = lower, upper
        self.active = lower < upper
        """Positions the solvers may change (the others are fixed, e.g. fingers)."""
        self.nominal_q = default
        for a in (self.lower, self.upper, self.active, self.nominal_q):
            a.setflags(write=False)

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_urdf(cls, path: str | Path | None = None, *, text: str | None = None,
                  package_map: Mapping[str, str | Path] | None = None,
                  root_link: str | None = None, T_world_root: Pose | None = None,
                  planar_base: bool = False, obstacles: Sequence[Obstacle] = (),
                  fixed_positions: Mapping[str, float] | None = None,
                  nominal: Mapping[str, float] | None = None,
                  excluded_link_pairs: Sequence[tuple[str, str]] = (),
                  filter_collisions_at_nominal: bool = True, name: str = "robot",
                  ) -> KinematicModel:
        """Parse a URDF file (or text) into a plant welded (or planar-jointed) to the world."""
        from pydrake.geometry import CollisionFilterDeclaration, GeometrySet
        from pydrake.multibody.parsing import Parser
        from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, CoulombFriction
        from pydrake.multibody.tree import FixedOffsetFrame, PlanarJoint
        from pydrake.systems.framework import DiagramBuilder

        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        parser = Parser(plant)
        for package, folder in (package_map or {}).items():
            parser.package_map().Add(package, str(folder))
        try:
            models = (parser.AddModels(str(path)) if path is not None
                      else parser.AddModelsFromString(text or "", "urdf"))
        except Exception as exc:  # Drake raises RuntimeError with the parser's message
            raise MotionError(f"cannot load robot description {path or '<text>'}: {exc}") from exc
        bodies = plant.GetBodyIndices(models[0])
        root = root_link or plant.get_body(bodies[0]).name()
        try:
            root_frame = plant.GetFrameByName(root)
        except RuntimeError:
            links = [plant.get_body(b).name() for b in bodies]
            raise MotionError(f"unknown root link {root!r}; {format_choices(root, links, 'links')}"
                              ) from None
        X = _rigid(T_world_root or Pose.identity())
        if planar_base:
            mount = plant.AddFrame(FixedOffsetFrame("base_mount", plant.world_frame(), X))
            plant.AddJoint(PlanarJoint("base", mount, root_frame, np.zeros(3)))
        else:
            plant.WeldFrames(plant.world_frame(), root_frame, X)
        friction = CoulombFriction(0.5, 0.5)
        for ob in obstacles:
            plant.RegisterCollisionGeometry(plant.world_body(), _rigid(ob.pose), _shape(ob),
                                            ob.name, friction)
        plant.Finalize()
        diagram = builder.Build()
        model = cls(diagram, plant, scene_graph, root, fixed_positions or {}, nominal, name)
        manager = scene_graph.collision_filter_manager(
            scene_graph.GetMyMutableContextFromRoot(model.root_context))
        for a, b in excluded_link_pairs:  # e.g. the prepared description's exclusions
            sets = [GeometrySet(plant.GetCollisionGeometriesForBody(plant.GetBodyByName(n)))
                    for n in (a, b) if plant.HasBodyNamed(n)]
            if len(sets) == 2:
                manager.Apply(CollisionFilterDeclaration().ExcludeBetween(*sets))
        if filter_collisions_at_nominal:
            # Like an SRDF's disabled pairs: robot parts that overlap at the nominal posture
            # (mesh hulls of neighbouring links) are never reported as collisions.
            by_name = model._geometry_by_name
            for a, b in model._colliding_pairs(model.nominal_q):
                if not (a.startswith("world:") or b.startswith("world:")):
                    manager.Apply(CollisionFilterDeclaration().ExcludeBetween(
                        GeometrySet(by_name[a]), GeometrySet(by_name[b])))
        return model

    @classmethod
    def for_robot(cls, robot: str, *, T_world_robot: Pose | None = None,
                  obstacles: Sequence[Obstacle] = (), planar_base: bool = False,
                  ) -> KinematicModel:
        """The model of a costeer robot (``panda_wheelchair`` ...) from its prepared description.

        The same prepared files build the MuJoCo model, so both engines see one robot.
        """
        from costeer.motion.robots import load_prepared

        return load_prepared(cls, robot, T_world_robot, obstacles, planar_base)

    # -- names --------------------------------------------------------------------------
    def index(self, joint: str) -> int:
        """Index of a position (joint) name in ``q``."""
        try:
            return self.position_names.index(joint)
        except ValueError:
            raise MotionError(f"unknown joint {joint!r}; "
                              f"{format_choices(joint, self.position_names, 'joints')}") from None

    @property
    def nq(self) -> int:
        return len(self.position_names)

    def frame_names(self) -> list[str]:
        from pydrake.multibody.tree import FrameIndex

        return [self.plant.get_frame(FrameIndex(i)).name()
                for i in range(self.plant.num_frames())]

    def frame(self, name: str) -> Frame:
        """The Drake frame of a link (``world`` and ``robot`` are the world and root frames)."""
        if name == WORLD_FRAME:
            return self.plant.world_frame()
        if name == ROBOT_FRAME:
            name = self.root_link
        if not self.plant.HasFrameNamed(name):
            names = [n for n in self.frame_names() if not n.startswith("_")]
            raise MotionError(f"unknown frame {name!r} in robot {self.name!r}; "
                              f"{format_choices(name, names, 'frames')}")
        return self.plant.GetFrameByName(name)

    # -- kinematics ---------------------------------------------------------------------
    def check_q(self, q: npt.ArrayLike) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if q.shape != (self.nq,):
            raise MotionError(f"configuration has shape {q.shape}, robot {self.name!r} needs "
                              f"({self.nq},) for joints {', '.join(self.position_names)}")
        return q

    def set_q(self, q: npt.ArrayLike) -> None:
        self.plant.SetPositions(self.context, self.check_q(q))

    def fk(self, q: npt.ArrayLike, frame: LinkFrame | str, reference: str = WORLD_FRAME) -> Pose:
        """``T_reference_frame`` at configuration ``q``."""
        ref = as_link_frame(frame)
        self.set_q(q)
        X = self.plant.CalcRelativeTransform(self.context, self.frame(reference),
                                             self.frame(ref.link))
        return Pose.from_matrix(X.GetAsMatrix4()) @ ref.offset

    def com_w(self, q: npt.ArrayLike) -> np.ndarray:
        """Centre of mass of the whole robot in the world [m]."""
        self.set_q(q)
        return np.array(self.plant.CalcCenterOfMassPositionInWorld(self.context))

    def clip(self, q: npt.ArrayLike) -> np.ndarray:
        return np.clip(self.check_q(q), self.lower, self.upper)

    def random_q(self, rng: np.random.Generator) -> np.ndarray:
        """A uniform sample within the joint limits (unlimited joints in [-pi, pi])."""
        lo = np.maximum(self.lower, -_SAMPLE_LIMIT_RAD)
        hi = np.minimum(self.upper, _SAMPLE_LIMIT_RAD)
        q = np.array(self.nominal_q)
        q[self.active] = rng.uniform(lo[self.active], hi[self.active])
        return q

    def __repr__(self) -> str:
        active = [n for n, a in zip(self.position_names, self.active, strict=True) if a]
        return f"KinematicModel({self.name!r}, root={self.root_link!r}, active={active})"
