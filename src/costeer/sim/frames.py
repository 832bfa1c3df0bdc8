"""World-file frames as MuJoCo sites, named by the robot interface's scheme.

Every frame of the world file -- an instance's frames and the frame entries of its
object-robot sets -- becomes a site on the body it is anchored to: the holder instance's body,
the ``relative_to`` instance's body, the world, or (``link:``) a link of the robot. Targets
therefore move with their objects. Names: ``<instance>/<frame>`` and
``<instance>/<set>/<robot>/<entry>`` (see :mod:`costeer.robot.interface`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from costeer.errors import WorldError, format_choices
from costeer.geometry import Pose
from costeer.world import WORLD, FrameSpec, Instance, World

__all__ = ["FrameInfo", "add_frame_sites", "world_frames"]


@dataclass(frozen=True)
class FrameInfo:
    """Where a named frame lives in the MuJoCo model."""

    name: str
    body: str
    """The MuJoCo body the frame is fixed to ("world" for the world body)."""
    offset: Pose
    """``T_body_frame``."""
    site: str | None = None
    """The site that marks the frame; None for a robot link (the body is the frame)."""
    robot: str | None = None
    """The robot instance when the frame is fixed to one of its links (commandable)."""


def world_frames(world: World) -> Iterator[tuple[str, Instance, FrameSpec, str | None]]:
    """(name, holder, spec, set robot) for every frame of the world file, in file order."""
    for inst in world.instances.values():
        for frame_name, spec in inst.frames.items():
            yield f"{inst.name}/{frame_name}", inst, spec, None
        for set_name, per_robot in inst.sets.items():
            for robot, entries in per_robot.items():
                for entry_name, entry in entries.items():
                    if isinstance(entry, FrameSpec):
                        yield f"{inst.name}/{set_name}/{robot}/{entry_name}", inst, entry, robot


def add_frame_sites(spec: Any, world: World, body_of: Callable[[str], str],
                    link_body: Callable[[str, str], str]) -> Mapping[str, FrameInfo]:
    """Add one site per world-file frame; return the frames by name.

    ``body_of(instance)`` names an instance's root body; ``link_body(robot, link)`` names a
    robot link's body (raising a :class:`WorldError` for an unknown link).
    """
    frames: dict[str, FrameInfo] = {}
    for name, holder, frame, set_robot in world_frames(world):
        robot = None
        if frame.link is not None:
            robot = set_robot or (holder.name if holder.is_robot else None)
            if robot is None:
                raise WorldError(f"frame {name!r} is fixed to link {frame.link!r}, but "
                                 f"{holder.name!r} is not a robot and the frame is in no set")
            body = link_body(robot, frame.link)
        else:
            anchor = frame.relative_to or holder.name
            if anchor == WORLD:
                body = WORLD
            elif anchor not in world.instances:
                raise WorldError(f"frame {name!r} is relative to unknown instance {anchor!r}; "
                                 f"{format_choices(anchor, world.instances, 'instances')}")
            else:
                body = body_of(anchor)
        parent = spec.worldbody if body == WORLD else spec.body(body)
        parent.add_site(name=name, pos=frame.offset.translation_m.tolist(),
                        quat=frame.offset.quat_wxyz.tolist(), size=[0.006, 0, 0], group=4,
                        rgba=[1.0, 0.6, 0.0, 1.0])
        frames[name] = FrameInfo(name, body, frame.offset, name, robot)
    return frames
