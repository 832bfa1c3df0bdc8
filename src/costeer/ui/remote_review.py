"""The motions of a plan, planned at the station for the operator's review.

Over the link the operator approves a plan with its motions: the station plans every motion
of the SCT from the world model (:func:`costeer.motion.feasibility.check_sct`, no simulator)
while the session's live thread goes on (:func:`~costeer.remote.background.in_thread`), shows
one line per motion state (:func:`~costeer.ui.remote_link.review_lines`) and sends the
motions with the approved plan (:func:`~costeer.remote.motion_msg.reviewed_motions`); the
robot side executes them as approved. Approval waits until they are shown.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.pipeline import PlannedTask
from costeer.remote.background import in_thread
from costeer.ui.remote_link import review_lines

__all__ = ["MotionReview"]


class MotionReview:
    """The review of the current plan's motions: started at each plan, read by the panels
    (``lines``) and by the approval (``motions``, ``busy``)."""

    def __init__(self, note: Callable[..., None], enabled: bool = True):
        self._note, self.enabled = note, enabled
        self.lines: tuple[str, ...] = ()
        """One line per motion state of the plan, as reviewed (empty until planned)."""
        self.motions: list[t.motion_path_t] = []
        """The reviewed motions, as the approved plan carries them."""
        self.busy = False
        """The motions of the current plan are still being planned."""

    def start(self, task: PlannedTask, world: Any,
              current: Callable[[], PlannedTask | None], lock: Any) -> None:
        """Plan ``task``'s motions in the background; the result is kept while ``current()``
        is still ``task`` (a newer plan replaces it), under ``lock``."""
        self.lines, self.motions = (), []
        if not self.enabled or not task.found or task.sct is None:
            return
        self.busy = True
        in_thread(lambda: self._check(task, world, current, lock), "station-motion-review",
                  on_error=self._failed)

    def _check(self, task: PlannedTask, world: Any,
               current: Callable[[], PlannedTask | None], lock: Any) -> None:
        from costeer.motion.feasibility import check_sct
        from costeer.remote.motion_msg import reviewed_motions

        assert task.sct is not None
        self._note("planning the motions for review ...", headline=False)
        try:
            report = check_sct(task.sct, world)
            motions = reviewed_motions(report, task.sct, world)
        finally:
            if current() is task:
                self.busy = False
        with lock:
            if current() is task:
                self.lines, self.motions = review_lines(report, task.sct), motions
                verdict = "all feasible" if report.ok else "NOT feasible"
                self._note(f"motions planned for review: {verdict} ({report.time_s:.1f} s)")

    def _failed(self, exc: BaseException) -> None:
        self._note(f"the motion check for review failed: {type(exc).__name__}: {exc}")
