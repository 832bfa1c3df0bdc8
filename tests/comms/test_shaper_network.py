"""The shaper between two real LCM networks (udpm, ttl=0), directly and over the emulated link."""

from __future__ import annotations

import os
import time

import lcm
import pytest

from costeer.comms.lcmtypes.costeer_lcm import robot_state_t, shaper_stats_t, stop_t
from costeer.comms.link import LinkEmulator, LinkParams
from costeer.comms.shaper import ShaperEndpoint, parse_shaper_config

from .conftest import BANDS_CONFIG, free_udp_port, state_bytes

CONFIG = BANDS_CONFIG + """channels:
  ROBOT_STATE: {from: robot, mode: decimate, hz: 4, priority: 5, coding: zstd}
  CAMERA: {from: robot, mode: latest, priority: 0, fec: true}
  SHAPER_STATS_ROBOT: {from: robot, mode: latest, priority: 1, coding: zstd}
  STOP: {from: station, priority: 7}
"""
LOCAL = "127.0.0.1"


def _wait(predicate, timeout_s: float = 30.0) -> bool:
    """Poll until ``predicate`` holds; the timeout only bounds a hang (a loaded machine)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    return predicate()


def test_nothing_crosses_between_the_networks_except_through_the_shaper(networks, listen):
    robot_url, station_url = networks
    robot_bus, station_bus = lcm.LCM(robot_url), lcm.LCM(station_url)
    on_robot, on_station = listen(robot_url), listen(station_url)
    stop = stop_t()
    stop.stop_id = 1

    robot_bus.publish("ROBOT_STATE", state_bytes(0))
    station_bus.publish("STOP", stop.encode())
    assert _wait(lambda: on_robot.on("ROBOT_STATE") and on_station.on("STOP"))
    time.sleep(0.5)
    assert not on_station.on("ROBOT_STATE") and not on_robot.on("STOP")  # no shaper: nothing

    config = parse_shaper_config(CONFIG)
    pr, ps = free_udp_port(), free_udp_port()
    with ShaperEndpoint(config, "robot", robot_url, (LOCAL, pr), (LOCAL, ps), rate_bps=1e6), \
            ShaperEndpoint(config, "station", station_url, (LOCAL, ps), (LOCAL, pr),
                           rate_bps=1e6):
        time.sleep(0.2)
        robot_bus.publish("ROBOT_STATE", state_bytes(1))
        robot_bus.publish("SECRET", b"not configured")
        robot_bus.publish("STOP", stop.encode())  # a station channel, published robot-side
        station_bus.publish("STOP", stop.encode())
        assert _wait(lambda: on_station.on("ROBOT_STATE") and len(on_robot.on("STOP")) == 2)
        time.sleep(0.5)
    assert robot_state_t.decode(on_station.on("ROBOT_STATE")[0][1]).seq == 1
    assert not [ch for _, ch, _ in on_station.got if ch == "SECRET"]
    assert len(on_station.on("STOP")) == 2  # its own two; the robot-side one stayed there
    assert len(on_robot.on("STOP")) == 2  # the one published there and the one carried


def _run_over_link(networks, listen, link: LinkParams, seconds: float, offset_s: float = 0.0,
                   camera_every: int = 2, config: str = CONFIG):
    robot_url, station_url = networks
    robot_bus = lcm.LCM(robot_url)
    on_station = listen(station_url)
    cfg = parse_shaper_config(config)
    pr, ps = free_udp_port(), free_udp_port()
    with LinkEmulator((LOCAL, 0), (LOCAL, 0), a_peer=(LOCAL, pr), b_peer=(LOCAL, ps),
                      a_to_b=link, b_to_a=link, seed=5) as emu:
        robot = ShaperEndpoint(cfg, "robot", robot_url, (LOCAL, pr), emu.addresses["a"])
        station = ShaperEndpoint(cfg, "station", station_url, (LOCAL, ps), emu.addresses["b"],
                                 clock_offset_s=offset_s)
        with robot, station:
            t0 = time.time()
            k = 0
            while time.time() - t0 < seconds:
                robot_bus.publish("ROBOT_STATE", state_bytes(k))
                if camera_every and k % camera_every == 0:
                    robot_bus.publish("CAMERA", os.urandom(16_000))  # a JPEG: incompressible
                k += 1
                time.sleep(0.05)
            time.sleep(link.delay_s + 0.5)
        counters = emu.counters()
    return on_station, robot, station, counters, t0


@pytest.mark.slow
def test_on_the_slow_band_state_keeps_its_rate_and_latency_under_a_camera_burst(
        networks, listen):
    link = LinkParams(rate_bps=100_000, delay_s=0.5)
    on_station, robot, station, counters, t0 = _run_over_link(networks, listen, link, 7.0,
                                                              offset_s=2.0)
    states = [(t, robot_state_t.decode(d)) for t, d in on_station.on("ROBOT_STATE")]
    late = [(t, m) for t, m in states if t - t0 > 2.0]
    assert len(late) / 5.0 >= 3.5  # 4 Hz decimated, none starved by the images
    latency = sorted(t - m.utime / 1e6 for t, m in late)
    assert latency[int(0.99 * (len(latency) - 1))] <= 0.8
    assert counters["a_to_b"].queue_drops == 0  # paced: the router's queue never overflows
    assert on_station.on("CAMERA")  # the lowest priority still gets what is left
    assert station.clock.offset_us / 1e6 == pytest.approx(-2.0, abs=0.01)
    assert robot.clock.offset_us / 1e6 == pytest.approx(2.0, abs=0.01)
    assert station.detector.band == "slow" and robot.detector.band == "slow"
    stats = [shaper_stats_t.decode(d) for _, d in on_station.on("SHAPER_STATS_ROBOT")]
    assert len(stats) >= 4  # 1 Hz, carried across
    sent_bps = [s.sent_bps for s in stats]
    assert max(sent_bps) <= 100_000 and min(sent_bps[1:]) >= 0.8 * 95_000  # the link is used
    rows = {r.channel: r for r in stats[-1].channels}
    assert rows["ROBOT_STATE"].direction == "sent" and rows["ROBOT_STATE"].messages >= 15
    assert rows["ROBOT_STATE"].dropped > 0  # decimated from 20 Hz


@pytest.mark.slow
def test_on_the_fast_band_the_shaper_detects_it_and_sends_more(networks, listen):
    link = LinkParams(rate_bps=1_000_000, delay_s=0.05)
    on_station, robot, _station, counters, _t0 = _run_over_link(networks, listen, link, 4.0,
                                                                camera_every=1)
    assert robot.detector.band == "fast" and robot.rate_bps == 950_000
    assert counters["a_to_b"].queue_drops == 0
    # 20 Hz x 16 kB offered; 17 fragments of 1,050 wire bytes each at 950 kbps: 6.6 Hz
    assert len(on_station.on("CAMERA")) >= 15


FEC_CONFIG = """
expected_loss: 0.2
channels:
  PROTECTED: {from: robot, mode: always, fec: true, queue: 64}
  PLAIN: {from: robot, mode: always, queue: 64}
"""


@pytest.mark.slow
def test_fec_delivers_through_loss_that_loses_plain_messages(networks, listen):
    robot_url, station_url = networks
    robot_bus = lcm.LCM(robot_url)
    on_station = listen(station_url)
    cfg = parse_shaper_config(FEC_CONFIG)
    link = LinkParams(rate_bps=2_000_000, delay_s=0.02, loss=0.1)
    pr, ps = free_udp_port(), free_udp_port()
    with LinkEmulator((LOCAL, 0), (LOCAL, 0), a_peer=(LOCAL, pr), b_peer=(LOCAL, ps),
                      a_to_b=link, b_to_a=link, seed=11) as emu, \
            ShaperEndpoint(cfg, "robot", robot_url, (LOCAL, pr), emu.addresses["a"],
                           rate_bps=1_500_000) as robot, \
            ShaperEndpoint(cfg, "station", station_url, (LOCAL, ps), emu.addresses["b"],
                           rate_bps=1_500_000):
        for _ in range(60):  # 0.9 Mbps offered with the FEC: below the 1.5 Mbps pacing
            robot_bus.publish("PROTECTED", os.urandom(4_800))
            robot_bus.publish("PLAIN", os.urandom(4_800))
            time.sleep(0.1)
        time.sleep(1.0)
    protected, plain = len(on_station.on("PROTECTED")) / 60, len(on_station.on("PLAIN")) / 60
    assert protected >= 0.85 and plain <= 0.8, (protected, plain)
    assert robot.last_stats is not None


def test_an_on_request_channel_sends_only_what_the_far_side_asks_for(networks, listen):
    from costeer.comms.lcmtypes.costeer_lcm import shaper_request_t

    robot_url, station_url = networks
    robot_bus, station_bus = lcm.LCM(robot_url), lcm.LCM(station_url)
    on_station = listen(station_url)
    cfg = parse_shaper_config("channels:\n  MAP: {from: robot, mode: on_request, queue: 2}\n")
    pr, ps = free_udp_port(), free_udp_port()
    with ShaperEndpoint(cfg, "robot", robot_url, (LOCAL, pr), (LOCAL, ps), rate_bps=1e6), \
            ShaperEndpoint(cfg, "station", station_url, (LOCAL, ps), (LOCAL, pr), rate_bps=1e6):
        time.sleep(0.2)
        for i in range(3):
            robot_bus.publish("MAP", bytes([i]) * 3000)
        time.sleep(0.5)
        assert not on_station.on("MAP")  # nothing goes unasked
        req = shaper_request_t()
        req.channel, req.count = "MAP", 1
        station_bus.publish("SHAPER_REQUEST", req.encode())
        assert _wait(lambda: on_station.on("MAP"))
        time.sleep(0.3)
    maps = on_station.on("MAP")
    assert len(maps) == 1 and maps[0][1] == bytes([2]) * 3000  # the newest
