"""Frames on the robot that constraints talk about: a link plus a fixed offset.

The DRC paper's "end effector" is any frame attached to a rigid body; here that is a
:class:`LinkFrame`. SCT states carry a ``FrameRef`` (link + offset) with the same two fields,
so :func:`as_link_frame` accepts either, or a bare link name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from costeer.errors import MotionError
from costeer.geometry import Pose

__all__ = ["WORLD_FRAME", "LinkFrame", "as_link_frame"]

WORLD_FRAME = "world"
"""Name of the world frame as a constraint's ``reference``."""


@dataclass(frozen=True)
class LinkFrame:
    """A frame fixed to a robot link: ``T_link_frame = offset``."""

    link: str
    """Link name in the robot model (e.g. ``panda_hand``)."""
    offset: Pose = field(default_factory=Pose.identity)
    """``T_link_frame`` [m, rad]; identity for the link frame itself."""

    def to_dict(self) -> dict[str, Any]:
        return {"link": self.link, "offset": self.offset.to_dict()}

    def __str__(self) -> str:
        if self.offset.isclose(Pose.identity()):
            return self.link
        return f"{self.link}{self.offset!r}"


def as_link_frame(value: object) -> LinkFrame:
    """A :class:`LinkFrame` from a LinkFrame, a link name, or anything with ``link``/``offset``."""
    if isinstance(value, LinkFrame):
        return value
    if isinstance(value, str):
        return LinkFrame(value)
    link = getattr(value, "link", None)
    if isinstance(link, str):
        offset = getattr(value, "offset", None)
        return LinkFrame(link, offset if isinstance(offset, Pose) else Pose.identity())
    raise MotionError(f"cannot use {value!r} as a robot frame: need a link name or link+offset")
