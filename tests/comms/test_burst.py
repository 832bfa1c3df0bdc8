"""A burst of large messages never delays robot state or Stop beyond their budgets.

Real shaper endpoints and the link emulator (threads of this process) between two real LCM
networks, on the DRC's slow band (100 kbps, 500 ms each way). Each tick (20 Hz) the robot side
publishes a 16 kB camera image and its state, the station a 16 kB plan-sized message; the
station presses a new Stop every half second. Budgets (the issue's, slow band): robot state
at >= 4 Hz (3.5 with the start) and p99 latency <= 1.0 s, every Stop in <= 0.8 s, the link
never above 95 % of its rate in any 1 s, the router's queue never overflowing. The same
traffic bridged plainly (the configuration's ``unshaped``) breaks them, so the test sees
the shaping.
"""

from __future__ import annotations

import os
import time

import lcm
import pytest

from costeer.comms.lcmtypes.costeer_lcm import robot_state_t, stop_t
from costeer.comms.link import WINDOW_S, LinkEmulator, LinkParams
from costeer.comms.shaper import ShaperEndpoint, parse_shaper_config

from .conftest import BANDS_CONFIG, free_udp_port, state_bytes

CONFIG = BANDS_CONFIG + """channels:
  ROBOT_STATE: {from: robot, mode: decimate, hz: 4, priority: 5, coding: zstd}
  CAMERA: {from: robot, mode: latest, priority: 0}
  STOP: {from: station, mode: always, priority: 7, queue: 8}
  PLAN: {from: station, mode: latest, priority: 3, fec: true}
"""
LOCAL = "127.0.0.1"
RATE_BPS, DELAY_S, SECONDS = 100_000, 0.5, 6.0


def _burst(networks, listen, shaped: bool):
    robot_url, station_url = networks
    robot_bus, station_bus = lcm.LCM(robot_url), lcm.LCM(station_url)
    on_station, on_robot = listen(station_url, "^ROBOT_STATE$"), listen(robot_url, "^STOP$")
    cfg = parse_shaper_config(CONFIG)
    rate = None
    if not shaped:
        cfg, rate = cfg.unshaped(), 1e9
    link = LinkParams(rate_bps=RATE_BPS, delay_s=DELAY_S)
    pr, ps = free_udp_port(), free_udp_port()
    stops: list[int] = []
    with LinkEmulator((LOCAL, 0), (LOCAL, 0), a_peer=(LOCAL, pr), b_peer=(LOCAL, ps),
                      a_to_b=link, b_to_a=link, seed=3) as emu, \
            ShaperEndpoint(cfg, "robot", robot_url, (LOCAL, pr), emu.addresses["a"],
                           rate_bps=rate), \
            ShaperEndpoint(cfg, "station", station_url, (LOCAL, ps), emu.addresses["b"],
                           rate_bps=rate):
        t0 = time.time()
        k = 0
        while time.time() - t0 < SECONDS:
            robot_bus.publish("ROBOT_STATE", state_bytes(k))
            robot_bus.publish("CAMERA", os.urandom(16_000))  # a JPEG: incompressible
            station_bus.publish("PLAN", os.urandom(16_000))
            if k % 10 == 5:
                stop = stop_t()
                stop.utime = stop.stop_id = int(time.time() * 1e6)
                stop.reason = "operator"
                station_bus.publish("STOP", stop.encode())
                stops.append(stop.utime)
            k += 1
            time.sleep(0.05)
        time.sleep(DELAY_S + 1.5)  # what is still on its way
        counters = emu.counters()
    states = [(t, robot_state_t.decode(d)) for t, d in on_station.on("ROBOT_STATE")]
    state_lat = sorted(t - m.utime / 1e6 for t, m in states if t - t0 > 1.5)
    arrived = {stop_t.decode(d).stop_id: t for t, d in on_robot.on("STOP")}
    stop_lat = [arrived[s] - s / 1e6 if s in arrived else float("inf") for s in stops]
    rate_hz = len([1 for t, _ in states if 1.5 < t - t0 <= SECONDS]) / (SECONDS - 1.5)
    return state_lat, stop_lat, rate_hz, counters


def _p99(values: list[float]) -> float:
    return values[int(0.99 * (len(values) - 1))] if values else float("inf")


@pytest.mark.slow
def test_a_camera_image_every_tick_keeps_state_and_stop_within_budget(networks, listen):
    state_lat, stop_lat, rate_hz, counters = _burst(networks, listen, shaped=True)
    assert rate_hz >= 3.5, rate_hz  # 4 Hz decimated, not starved by the images
    assert _p99(state_lat) <= 1.0, state_lat
    assert len(stop_lat) >= 10 and max(stop_lat) <= 0.8, stop_lat
    for name, c in counters.items():
        assert c.queue_drops == 0, name  # paced below the rate: the router queue stays empty
        assert c.max_window_bytes * 8.0 / WINDOW_S <= 0.95 * RATE_BPS, (name, c)
        assert c.max_window_bytes * 8.0 / WINDOW_S >= 0.8 * RATE_BPS, (name, c)  # link used


@pytest.mark.slow
def test_the_same_burst_bridged_plainly_breaks_the_budgets(networks, listen):
    state_lat, stop_lat, _rate_hz, counters = _burst(networks, listen, shaped=False)
    assert counters["a_to_b"].queue_drops > 0 and counters["b_to_a"].queue_drops > 0
    assert _p99(state_lat) > 1.0  # behind a full router queue (1 s at the rate)
    assert max(stop_lat) > 0.8
