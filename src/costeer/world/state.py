"""World state: the symbolic facts and the object poses at one moment of a task."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType

from costeer.errors import WorldError
from costeer.geometry import Pose
from costeer.world.facts import Atom, Formula, Literal, evaluate
from costeer.world.model import WORLD, FrameSpec, Instance, World

__all__ = ["WorldState", "frame_in_world"]


@dataclass(frozen=True)
class WorldState:
    """Facts (closed world) and ``T_world_instance`` per placed instance."""

    facts: frozenset[Atom]
    poses: Mapping[str, Pose] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "poses", MappingProxyType(dict(self.poses)))

    @classmethod
    def initial(cls, world: World) -> WorldState:
        poses = {n: i.pose for n, i in world.instances.items() if i.pose is not None}
        return cls(frozenset(world.init), poses)

    def apply(self, literals: Iterable[Literal]) -> WorldState:
        """The state after an effect: deletes first, then adds (PDDL semantics)."""
        lits = list(literals)
        facts = set(self.facts)
        facts.difference_update(lit.atom for lit in lits if not lit.positive)
        facts.update(lit.atom for lit in lits if lit.positive)
        return replace(self, facts=frozenset(facts))

    def with_pose(self, name: str, pose: Pose) -> WorldState:
        return replace(self, poses={**self.poses, name: pose})

    def satisfies(self, formula: Formula) -> bool:
        return evaluate(formula, self.facts)

    def sorted_facts(self) -> list[str]:
        return sorted(str(a) for a in self.facts)


def frame_in_world(world: World, holder: Instance, spec: FrameSpec,
                   poses: Mapping[str, Pose] | None = None) -> Pose:
    """``T_world_frame`` of a non-link frame held by ``holder`` (poses default to the world's).

    Instances without a pose sit at the world origin. Link frames need the robot's forward
    kinematics and are resolved by the robot backend, not here.
    """
    if spec.link is not None:
        raise WorldError(f"frame {spec.name!r} of {holder.name!r} is fixed to link "
                         f"{spec.link!r}; it has no pose without the robot's kinematics")
    anchor_name = spec.relative_to or holder.name
    if anchor_name == WORLD:
        return spec.offset
    if poses is not None and anchor_name in poses:
        T_world_anchor = poses[anchor_name]
    else:
        anchor = world.instance(anchor_name)
        T_world_anchor = anchor.pose if anchor.pose is not None else Pose.identity()
    return T_world_anchor @ spec.offset
