"""Objects where perception believes them: a robot whose object frames come from the fits.

In the simulator the robot interface resolves every frame from the simulated truth, which a
real robot cannot: it knows its own links, and the objects only as perception estimated them.
:class:`PerceivedRobot` wraps a simulated robot so that the frames of an object are where its
*fitted* pose puts them. The estimate's error is held in the object's own frame, so it moves
with the object (a mug carried in the hand keeps the offset its fit had, as tracking it through
the grasp would); a hinged part (the button on a door) still moves with its measured joint.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from costeer.geometry import Pose
from costeer.robot.interface import Wrench, wrench_in

__all__ = ["PerceivedRobot"]


class PerceivedRobot:
    """A :class:`costeer.robot.Robot` whose object frames follow perception's estimates."""

    def __init__(self, robot: Any, instance_of_frame: Callable[[str], str | None],
                 truth_pose: Callable[[str], Pose]):
        self._robot = robot
        self._instance_of = instance_of_frame
        self._truth = truth_pose
        self._error: dict[str, Pose] = {}
        """Per instance ``T_truth_belief`` in the object's frame, fixed when it was fitted."""
        self.on_frame: Callable[[str], None] | None = None
        """Called with the instance of every object frame asked for (perception may look)."""

    @classmethod
    def of_simulation(cls, sim: Any, robot: Any) -> PerceivedRobot:
        frames = sim.scene.frames
        objects = set(sim.scene.objects)

        def instance_of(frame: str) -> str | None:
            info = frames.get(frame)
            body = info.body if info is not None else frame
            name = body.split("/", 1)[0] if body else None
            return name if name in objects else None

        return cls(robot, instance_of, lambda name: sim.body_pose(name))

    def believe(self, instance: str, T_world_belief: Pose) -> None:
        """From now on, ``instance`` is where perception put it (its pose at this moment)."""
        self._error[instance] = self._truth(instance).inverse() @ T_world_belief

    def beliefs(self) -> Mapping[str, Pose]:
        """Current believed poses of the perceived instances."""
        return {n: self._truth(n) @ e for n, e in self._error.items()}

    def frame_pose(self, name: str) -> Pose:
        truth = self._robot.frame_pose(name)
        inst = self._instance_of(name)
        if inst is not None and self.on_frame is not None:
            self.on_frame(inst)
        if inst is None or inst not in self._error:
            return truth
        T_w_inst = self._truth(inst)
        correction = T_w_inst @ self._error[inst] @ T_w_inst.inverse()
        return correction @ truth

    def state(self, frames: Sequence[str] = ()) -> Any:
        from dataclasses import replace

        snap = self._robot.state(())
        return replace(snap, frames={f: self.frame_pose(f) for f in frames})

    def wrench(self, frame: str = "world") -> Wrench:
        native = self._robot.wrench(self._robot.info.wrist_frame)
        return wrench_in(native, frame, self.frame_pose)

    def __getattr__(self, name: str) -> Any:  # commands, info, time, q, hold ... unchanged
        return getattr(self._robot, name)
