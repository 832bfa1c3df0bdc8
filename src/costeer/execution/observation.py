"""What a command source sees at one tick: a frozen snapshot of the running SCT state.

Sources (the Automaton, a simulated person, a script, a keyboard) receive the same
:class:`Observation`, built by the executor from the robot snapshot; none of them talks to
the robot. The fields are what a person would see on the robot and the screen: where the
actuated frame is, where the target is, which mapping and transition are in force.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from costeer.execution.mappings import InputMapping, MappingContext
from costeer.geometry import Pose
from costeer.sct.model import SCTState

__all__ = ["Observation"]


@dataclass(frozen=True, eq=False)
class Observation:
    """The running state as a command source sees it at ``time_s``."""

    time_s: float
    """Executor clock [s] (the robot's time)."""
    tick: int
    """Tick counter since the start of execution."""
    state: SCTState
    """The SCT state being executed."""
    state_time_s: float
    """Time since the state was entered [s]."""
    mapping: InputMapping
    """The state's input mapping (sources use its shaping to ask for exact speeds)."""
    T_w_actuated: Pose
    """Set-point of the actuated frame (what the mapping moves)."""
    T_w_measured: Pose
    """Measured pose of the actuated frame."""
    T_w_target: Pose
    """Pose of the target frame now (frozen at entry for ``local_axis_motion``)."""
    T_w_entry: Pose
    """Set-point of the actuated frame when the state was entered."""
    dt_s: float
    """Tick period [s]."""
    force_n: float | None = None
    """Tared force along the force condition's axis [N], when the state has one."""
    R_w_input: np.ndarray = field(default_factory=lambda: np.eye(3))
    """Rotation from the input device's frame to the world."""
    T_w_entry_measured: Pose | None = None
    """Measured pose of the actuated frame at entry: displacement transitions count from it."""
    steering: str = ""
    """Role of the source in control when the tick began (``user`` or ``auto``): a person
    who has handed over to the Automaton keeps their hands off the stick."""

    def context(self) -> MappingContext:
        """The mapping context these values describe."""
        return MappingContext(self.T_w_actuated, self.T_w_target, self.T_w_entry, self.dt_s,
                              self.R_w_input)
