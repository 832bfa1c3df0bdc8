"""The operator station for the humanoid: a draggable walking goal, the planned footsteps,
review and approve, the G1 walking them in MuJoCo (``costeer ui --humanoid``)."""

from costeer.ui.humanoid.session import WalkSession
from costeer.ui.humanoid.station import HumanoidStation

__all__ = ["HumanoidStation", "WalkSession"]
