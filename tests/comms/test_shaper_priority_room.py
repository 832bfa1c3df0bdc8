"""A robot state offered while a camera image fills the link leaves within one slot.

The shaper's endpoint is driven on a clock of the test's own (no wall-clock timing): a 16 kB
camera image (lowest priority) is always waiting, so the window's budget is always used up,
and a robot state comes every 250 ms. The state must wait for no more than the slot of the
datagram sent before it (a full one: 1,050 bytes at 95 kbps, 88 ms) -- before the window
budget counted each datagram at its own size, it waited for a whole fragment's room to
expire from the window (up to 131 ms here, 0.2 s in ``bench link``) -- while no 1 s carries
more than the rate and the camera still uses what is left.
"""

from __future__ import annotations

import io
import json
import os

from costeer.comms.lcmtypes import costeer_lcm as t
from costeer.comms.shaper import ShaperEndpoint, default_shaper_config, load_shaper_config
from costeer.comms.shaper.trace import MessageTrace

RATE_BPS = 95_000.0
BUDGET_BYTES = RATE_BPS / 8  # per 1 s window
SLOT_S = 1050 * 8 / RATE_BPS  # a full datagram's slot at the rate
STEP_S = 0.001


def _drive(seconds: float = 20.0) -> tuple[list[float], int]:
    """(each robot state's wait from offer to its datagram, the most wire bytes in any 1 s)"""
    config = load_shaper_config(default_shaper_config())
    stream = io.StringIO()
    ep = ShaperEndpoint(config, "robot", "memq://", ("127.0.0.1", 0), ("127.0.0.1", 9),
                        rate_bps=RATE_BPS, trace=MessageTrace(stream))
    clock = [1000.0]
    ep._clock = lambda: clock[0]  # the send "returns" at the test's time
    cam, state = ep._out[config.channel_id("CAMERA")], ep._out[config.channel_id("ROBOT_STATE")]
    img = t.image_t()
    img.data = os.urandom(16_000)
    img.size = len(img.data)
    most = 0
    try:
        for step in range(int(seconds / STEP_S)):
            now = clock[0] = 1000.0 + step * STEP_S
            if not cam.queued:
                img.utime = int(now * 1e6)
                cam.offer(img.encode(), now)  # a camera that always has an image waiting
            if step % 250 == 0:
                msg = t.robot_state_t()
                msg.utime = int(now * 1e6)
                msg.joint_names, msg.q_rad, msg.qd_rad_s = ["j"] * 7, [0.1] * 7, [0.0] * 7
                msg.num_joints = 7
                state.offer(msg.encode(), now)
            ep._send_due(now)
            most = max(most, ep._pacer.window_bytes(now))
    finally:
        ep._sock.close()
    waits = [r["first"] - r["offer"] for r in map(json.loads, stream.getvalue().splitlines())
             if r["ch"] == "ROBOT_STATE"]
    return waits, most


def test_state_waits_one_slot_at_most_while_the_camera_fills_the_link() -> None:
    waits, most = _drive()
    assert len(waits) >= 70  # 4 Hz for 20 s
    assert max(waits) <= SLOT_S + 2 * STEP_S, max(waits)
    assert most <= BUDGET_BYTES  # the window budget holds
    assert most >= 0.9 * BUDGET_BYTES  # and the camera uses what is left
