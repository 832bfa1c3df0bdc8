"""The headless station's planning, done while it keeps listening to the robot side.

The task plan (Fast Downward, seconds) and the motion check for review (seconds of solvers
that hold the interpreter lock; tens of seconds on a loaded machine) must not stop the
station's heartbeat or its reading of the robot's messages: the task plan runs in a thread
(:func:`while_listening`), the motion check in a forked child (:func:`review_in_child`;
both from :mod:`costeer.remote.background`). The headless station is
:func:`costeer.remote.station_side.run_station`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.remote.background import in_thread, run_in_child

if TYPE_CHECKING:
    from costeer.remote.bus import Bus
    from costeer.remote.station_side import StationRun

__all__ = ["plan_and_review", "review_in_child", "while_listening"]


def plan_and_review(world: Any, library: Any, goal: Any, run: StationRun
                    ) -> tuple[Any, list[t.motion_path_t]]:
    """The task plan (Fast Downward) and, with ``review_motions``, its motions planned for
    review from the world model (the motion check), as the plan carries them."""
    from costeer.pipeline import plan_task

    task = plan_task(world, library, goal)
    if not (task.found and task.sct is not None and run.review_motions):
        return task, []
    return task, review_in_child(task.sct, world)


def review_in_child(sct: Any, world: Any) -> list[t.motion_path_t]:
    """The motion check in a forked process (:func:`~costeer.remote.background.run_in_child`):
    in a thread of this one, its solvers held the interpreter lock for up to 1.7 s at a time
    (at a load average of 30), and the heartbeat and the robot's messages waited."""
    from costeer.motion.feasibility import check_sct
    from costeer.remote.motion_msg import reviewed_motions

    def review() -> list[bytes]:
        return [m.encode() for m in reviewed_motions(check_sct(sct, world), sct, world)]

    encoded = run_in_child(review, name="motion check for review")
    return [t.motion_path_t.decode(b) for b in encoded]


def while_listening(bus: Bus, beat: Callable[[], None], seen: dict[str, Any],
                    fn: Callable[[], Any]) -> Any:
    """Run ``fn`` (planning: seconds, tens of them on a loaded machine) in a thread
    (:func:`~costeer.remote.background.in_thread`) while this one reads the bus and keeps the
    heartbeat going. Robot states read meanwhile count no latency: this process, busy
    planning, may read them late (with the task plan and the motion check run in this thread,
    at a load average of 27, a run's state latency p99 was 44 s, and the idle robot reported
    the heartbeat lost)."""
    seen["busy"] = True
    work = in_thread(fn, "station-planning")
    t_beat = 0.0
    try:
        while not work.done():
            bus.poll(0.05)
            if time.monotonic() - t_beat >= 0.25:
                beat()
                t_beat = time.monotonic()
        bus.poll(0.0)  # what queued up meanwhile
    finally:
        seen["busy"] = False
    return work.result()
