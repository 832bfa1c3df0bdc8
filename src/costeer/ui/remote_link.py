"""What a station over the link shows: the link, the level it supports, the robot's pose.

The shapers publish their statistics every second (``SHAPER_STATS_ROBOT`` carried across,
``SHAPER_STATS_STATION`` from this side's own endpoint). The station endpoint measures the
one-way latency of what reaches it from the robot; :func:`offered_level` maps it to the
level a person can work at, as the DRC team did: at 50 ms a person steers a 3-D input in a
closed loop (shared control), at 500 ms they cannot, and supervised autonomy (the Automaton
steers, the operator reviews and approves the plan) is what the link supports.
"""

from __future__ import annotations

from collections.abc import Collection
from typing import Any

__all__ = ["SHARED_MAX_LATENCY_S", "Carried", "RobotMirror", "channel_rows", "event_line",
           "grasped_by", "held_objects", "link_text", "offered_level", "review_lines",
           "robot_line"]

SHARED_MAX_LATENCY_S = 0.2
"""Largest one-way latency at which shared control is offered [s] (the robot side's stale
rule is 200 ms: input older than that holds the arm)."""


def offered_level(stats: Any) -> tuple[str, str]:
    """(``shared`` or ``auto``, why) from this side's shaper statistics (None: not measured)."""
    if stats is None:
        return "auto", "no link statistics yet: supervised autonomy"
    latency = float(stats.latency_s)
    if latency <= 0.0:
        return "auto", "latency not measured yet: supervised autonomy"
    if latency <= SHARED_MAX_LATENCY_S:
        return "shared", (f"{latency * 1e3:.0f} ms one way ({stats.band}): shared control "
                          "supported")
    return "auto", (f"{latency * 1e3:.0f} ms one way ({stats.band}): too slow to steer; "
                    "supervised autonomy")


def robot_line(connected: bool, status: Any, state: Any) -> str:
    """The robot side as the station sees it: connected or not, its SCT status (phase,
    state, level) and why it holds (from its state)."""
    if not connected:
        return "robot disconnected"
    line = "robot connected"
    if status is not None:
        line += (f" · {status.phase} · state {status.state_index + 1}/{status.num_states}"
                 f" {status.state_name} · {status.level}")
    if state is not None and state.holding:
        line += f" · HOLDING ({state.hold_reason})"
    return line


QUIET_EVENTS = frozenset({"state_entered", "state_left", "block_effect", "stale_command",
                          "command_fresh", "constraint_active", "constraint_released"})
"""The robot's SCT events the event log does not list (the SCT table shows them)."""


def event_line(msg: Any) -> str | None:
    """The event log's line for a robot's ``SCT_EVENT`` (None: not listed)."""
    import json

    from costeer.pipeline import clip

    if msg.kind in QUIET_EVENTS:
        return None
    detail = json.loads(msg.detail_json) if msg.detail_json else {}
    text = detail.get("message") or detail.get("reason") or ""
    return f"robot: {msg.kind} {msg.state_name} {clip(str(text), 200)}".rstrip()


def link_text(robot: Any, station: Any) -> str:
    """Both endpoints' band, pacing rate and use of the last second (markdown)."""
    lines = []
    for name, st in (("robot -> station", robot), ("station -> robot", station)):
        if st is None:
            lines.append(f"{name}: no statistics")
            continue
        lines.append(f"{st.side} endpoint: band **{st.band or '-'}**, "
                     f"{st.latency_s * 1e3:.0f} ms, sends {st.sent_bps / 1e3:.1f} of "
                     f"{st.target_bps / 1e3:.0f} kbps, receives {st.received_bps / 1e3:.1f} kbps")
    return "  \n".join(lines)


def channel_rows(*stats: Any) -> tuple[tuple[str, str, float, float, int], ...]:
    """Per channel sent by each endpoint in its last second: (channel, from, link kbps,
    messages, dropped), busiest first."""
    rows = []
    for st in stats:
        if st is None:
            continue
        for c in st.channels:
            if c.direction == "sent":
                rows.append((c.channel, st.side, c.link_bytes * 8 / 1e3, float(c.messages),
                             int(c.dropped)))
    return tuple(sorted(rows, key=lambda r: -r[2]))


def review_lines(report: Any, sct: Any) -> tuple[str, ...]:
    """The planned motions of a feasibility report, one line per SCT state."""
    out = []
    for s in report.states:
        state = sct.states[s.index]
        if s.reason == "not a motion":
            continue
        traj = report.trajectories.get(s.index)
        span = f", {float(traj.times_s[-1]):.1f} s" if traj is not None else ""
        near = f", clearance {s.min_distance_m * 1e3:.0f} mm" if s.min_distance_m else ""
        verdict = "ok" if s.ok else f"FAILS: {s.reason}"
        out.append(f"#{s.index} {state.operation} ({s.motion}{span}{near}): {verdict}")
    if not report.ok and report.failure is not None:
        out.append(f"motion check failed at state #{report.failure.index}")
    return tuple(out)


class RobotMirror:
    """The robot's measured joints (``ROBOT_STATE``) in a kinematic copy of the scene.

    The station's 3-D view draws a MuJoCo model of the scene built from its world model;
    nothing is simulated here: the robot's arm and finger joints are set from the message
    and the poses follow by forward kinematics. The objects stay where the world model puts
    them (the robot side does not send the object poses it measures yet), except an object
    the robot carries: from the moment the SCT's block effects say it is grasped (see
    :func:`held_objects`) it rides on the hand at its pose relative to the hand in the state
    that grasps it (the fingers close, the hand stands still; else at the first sight of it
    held), and stays where it is put down. An object already held when this station first
    saw the SCT (a station restarted mid-carry) is not carried: where it sits in the hand is
    not known.
    """

    def __init__(self, sim: Any, instance: str, hand_frame: str):
        import mujoco

        robot = sim.scene.robots[instance]
        m = sim.model
        self.sim = sim
        self.hand_frame = hand_frame
        self._arm = {j: int(m.joint(robot.name(j)).qposadr[0])
                     for j in robot.description.arm_joints}
        self._fingers = [int(m.joint(robot.name(j)).qposadr[0])
                         for j in robot.description.finger_joints]
        self._free: dict[str, int] = {}  # loose object -> qpos address of its free joint
        for name in sim.scene.objects:
            j = int(m.body(name).jntadr[0])
            if j >= 0 and int(m.jnt_type[j]) == mujoco.mjtJoint.mjJNT_FREE:
                self._free[name] = int(m.jnt_qposadr[j])
        self._seen_free: set[str] = set()
        self._carried: dict[str, Any] = {}  # object -> T_hand_object at the grasp

    def show(self, msg: Any, held: Collection[str] = (), grasping: Collection[str] = ()
             ) -> None:
        """Pose the copy as ``msg`` says, the objects in ``held`` in the hand; ``grasping``:
        the objects the running state grasps (call under the simulation's lock)."""
        import mujoco

        d = self.sim.data
        for name, q in zip(msg.joint_names, msg.q_rad, strict=False):
            if name in self._arm:
                d.qpos[self._arm[name]] = q
        for adr in self._fingers:  # the message has the opening: shared by the fingers
            d.qpos[adr] = msg.gripper_m / max(1, len(self._fingers))
        d.time = msg.sim_time_s
        mujoco.mj_kinematics(self.sim.model, d)
        if self._carry(held, grasping):
            mujoco.mj_kinematics(self.sim.model, d)

    def _carry(self, held: Collection[str], grasping: Collection[str]) -> bool:
        """Put each carried object on the hand; True when one moved."""
        d, T_world_hand, moved = self.sim.data, None, False
        for name, adr in self._free.items():
            if name not in held:
                self._carried.pop(name, None)  # put down: it stays where it is
                self._seen_free.add(name)
                if name in grasping:  # the fingers close on it here: where it sits
                    T_world_hand = T_world_hand or self.sim.frame_pose(self.hand_frame)
                    self._carried[name] = T_world_hand.inverse() @ self.sim.body_pose(name)
                continue
            if name not in self._seen_free:
                continue  # held before this station saw it free
            T_world_hand = T_world_hand or self.sim.frame_pose(self.hand_frame)
            if name not in self._carried:
                self._carried[name] = T_world_hand.inverse() @ self.sim.body_pose(name)
            T = T_world_hand @ self._carried[name]
            d.qpos[adr:adr + 3] = T.translation_m
            d.qpos[adr + 3:adr + 7] = T.quat_wxyz
            moved = True
        return moved


def held_objects(sct: Any, left: int) -> frozenset[str]:
    """The objects grasped once the first ``left`` states of ``sct`` were left: the
    ``(grasped ?object ?robot)`` block effects, applied in order (as the motion check
    attaches and releases them)."""
    held: set[str] = set()
    for state in sct.states[:max(0, left)]:
        for name, grasped in _grasps(state):
            (held.add if grasped else held.discard)(name)
    return frozenset(held)


def grasped_by(sct: Any, index: int) -> frozenset[str]:
    """The objects state ``index`` of ``sct`` grasps (its block effect), none out of range."""
    if not 0 <= index < len(sct.states):
        return frozenset()
    return frozenset(name for name, grasped in _grasps(sct.states[index]) if grasped)


class Carried:
    """What the robot carries and what its running state grasps, from the executing SCT's
    progress (the effects of the states left); after the end, of all its states; else as last
    known. Worked out again only when the plan or the state changes."""

    def __init__(self) -> None:
        self._key: Any = None
        self._now: tuple[frozenset[str], frozenset[str]] = (frozenset(), frozenset())

    def now(self, sct: Any, plan: Any, status: Any) -> tuple[frozenset[str], frozenset[str]]:
        """(held, grasping) for the SCT of ``plan`` at the robot's ``status``."""
        from costeer.ui.remote_attach import EXECUTING

        if sct is None or plan is None or status is None or status.sct_id != plan.plan_id:
            return self._now
        left = len(sct.states) if status.phase == "done" else (
            status.state_index if status.phase in EXECUTING else -1)
        key = (plan.plan_id, left)
        if left >= 0 and key != self._key:
            self._key, self._now = key, (held_objects(sct, left), grasped_by(sct, left))
        return self._now


def _grasps(state: Any) -> list[tuple[str, bool]]:
    out = []
    for lit in state.block_effect:
        atom = lit.atom
        if atom.predicate == "grasped" and len(atom.args) == 2:
            out.append((atom.args[0], lit.positive))
    return out
