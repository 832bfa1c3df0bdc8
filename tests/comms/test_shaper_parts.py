"""The shaper's parts without the network: config, header, FEC, clock, band, queue policy."""

from __future__ import annotations

import random

import pytest

from costeer.comms import CHANNELS
from costeer.comms.shaper import (
    Band,
    BandDetector,
    ClockEstimator,
    Header,
    default_shaper_config,
    load_shaper_config,
    parse_shaper_config,
)
from costeer.comms.shaper.coding import Assembly, compress, decompress, fragment
from costeer.comms.shaper.header import KIND_DATA, wrap_us
from costeer.comms.shaper.outgoing import Outgoing
from costeer.errors import InputError

SMALL = """
bands:
  - {name: fast, latency_s: 0.05, rate_bps: 950000}
  - {name: slow, latency_s: 0.5, rate_bps: 95000}
channels:
  STATE: {from: robot, mode: decimate, hz: 4, priority: 2}
  IMAGE: {from: robot, mode: on_request, queue: 2}
  LOG: {from: robot, mode: always, queue: 3}
  INPUT: {from: station, mode: latest}
"""


def test_the_shipped_config_carries_every_channel_of_the_registry() -> None:
    config = load_shaper_config(default_shaper_config())
    assert {c.name for c in config.channels} == set(CHANNELS)
    for c in config.channels:
        assert c.source == CHANNELS[c.name].source
    stop = config.channels[config.channel_id("STOP")]
    assert stop.priority == 7 and max(c.priority for c in config.channels) == 7


@pytest.mark.parametrize(("text", "message"), [
    ("channels:\n  A: {from: robot, mode: sometimes}\n", r"c.yaml:2:\d+: .*valid modes: always"),
    ("channels:\n  A: {from: robot, mode: decimate}\n", r"c.yaml:2:\d+: .*'hz' goes with"),
    ("channels:\n  A: {from: base}\n", r"c.yaml:2:\d+: .*'from' must be one of robot"),
    ("channels:\n  A: {from: robot, coding: gzip}\n", r"valid codings: lzma, none, zstd"),
    ("channels:\n  A: {from: robot}\nfragment_byte: 10\n", r"c.yaml:3:1: .*'fragment_bytes'"),
    ("channels:\n  A: {from: robot, priority: 9}\n", r"priority: expected 0..7"),
])
def test_config_errors_name_the_place_and_the_valid_names(text: str, message: str) -> None:
    with pytest.raises(InputError, match=message):
        parse_shaper_config(text, "c.yaml")


def test_the_header_round_trips_and_times_wrap() -> None:
    h = Header(KIND_DATA, 0xAB, 3, 65535, 2, 3, 4, 12345, (1 << 32) + 5, 7, 120)
    back = Header.unpack(h.pack() + b"payload")
    assert back == Header(KIND_DATA, 0xAB, 3, 65535, 2, 3, 4, 12345, 5, 7, 120)
    assert len(h.pack()) == 22
    assert wrap_us(5 - ((1 << 32) - 10)) == 15
    with pytest.raises(ValueError, match="version"):
        Header.unpack(b"\x20" + bytes(21))


@pytest.mark.parametrize("size", [1, 500, 999, 1000, 1001, 7777, 40_000])
def test_fec_rebuilds_from_any_k_of_n_fragments(size: int) -> None:
    rng = random.Random(size)
    data = rng.randbytes(size)
    k, blocks = fragment(data, 1000, fec=True, expected_loss=0.05, min_fragments=3)
    n = len(blocks)
    assert n > k and n == max(k + 1, -(-k * 100 // 95))
    for trial in range(5):
        keep = rng.sample(range(n), k)
        asm = Assembly(k, n, size, 0.0)
        out = [asm.add(i, blocks[i]) for i in keep]
        assert out[-1] == data and all(o is None for o in out[:-1]), trial


def test_without_fec_one_lost_fragment_loses_the_message() -> None:
    data = random.Random(1).randbytes(3500)
    k, blocks = fragment(data, 1000, fec=False, expected_loss=0.05, min_fragments=3)
    assert k == len(blocks) == 4
    asm = Assembly(k, k, len(data), 0.0)
    assert all(asm.add(i, blocks[i]) is None for i in (0, 1, 3))
    assert asm.add(2, blocks[2]) == data


@pytest.mark.parametrize("coding", ["none", "zstd", "lzma"])
def test_source_coding_round_trips_and_shrinks_redundant_data(coding: str) -> None:
    data = b"joint_1 0.125 " * 200
    coded = compress(data, coding)
    assert decompress(coded, coding) == data
    if coding != "none":
        assert len(coded) < len(data) / 10


def _exchange(est: ClockEstimator, offset_us: int, d_ab_us: int, d_ba_us: int, t_us: int,
              hold_us: int = 2000) -> Header:
    """We send at t (our clock); the peer receives, holds, answers; we receive."""
    peer_recv = t_us + d_ab_us + offset_us
    peer_send = peer_recv + hold_us
    header = Header(KIND_DATA, 0, send_us=peer_send, echo_us=t_us, hold_100us=hold_us // 100)
    recv = peer_send - offset_us + d_ba_us
    est.observe(header, recv, t_us / 1e6)
    return header


def test_the_clock_offset_comes_from_the_least_queued_exchange() -> None:
    est = ClockEstimator()
    offset = 3_217_000  # the peer's clock is 3.217 s ahead
    _exchange(est, offset, 500_000 + 400_000, 500_000, 1_000_000)  # queued on the way out
    _exchange(est, offset, 500_000, 500_000, 3_000_000)  # clean
    _exchange(est, offset, 500_000, 500_000 + 250_000, 5_000_000)
    assert est.known and est.offset_us == offset and est.rtt_us == 1_000_000
    # A datagram sent at peer time P arrives 50 ms later: its one-way latency on our clock.
    h = Header(KIND_DATA, 0, send_us=9_000_000 + offset)
    est.observe(h, 9_050_000, 9.05)  # no echo in it: the estimate stays
    assert est.latency_s(h, 9_050_000) == pytest.approx(0.05)


def test_band_detection_keeps_the_drc_hysteresis() -> None:
    bands = (Band("fast", 0.05, 950_000.0), Band("slow", 0.5, 95_000.0))
    d = BandDetector(bands, fallback_bps=95_000.0, disallow_s=10.0, fallback_s=60.0)

    def second(t: float, latency: float) -> bool:
        for _ in range(5):
            d.observe(latency)
        return d.update(t)

    assert d.rate_bps == 95_000.0
    assert second(1.0, 0.052) and d.rate_bps == 950_000.0 and d.band == "fast"
    assert not second(5.0, 0.51) and d.rate_bps == 950_000.0  # within 10 s: no change
    assert second(11.5, 0.51) and d.rate_bps == 95_000.0 and d.band == "slow"
    assert second(22.0, 0.06) and d.rate_bps == 950_000.0
    for t in range(23, 82):
        second(float(t), 0.06)
    assert d.rate_bps == 950_000.0
    assert second(82.5, 0.06) and d.band == "fallback" and d.rate_bps == 95_000.0  # 60 s
    assert not second(85.0, 0.06)
    assert second(93.0, 0.06) and d.rate_bps == 950_000.0


def _outgoing(name: str) -> Outgoing:
    config = parse_shaper_config(SMALL)
    cid = config.channel_id(name)
    return Outgoing(cid, config.channels[cid], config)


def _drain(o: Outgoing) -> list[int]:
    sent = []
    while o.has_data():
        no, i, k, _n, _size, _block = o.next_fragment()
        if i == k - 1:
            sent.append(no)
    return sent


def test_decimation_passes_the_configured_rate() -> None:
    o = _outgoing("STATE")
    sent = 0
    for tick in range(500):  # 50 Hz for 10 s
        o.offer(b"state", tick * 0.02)
        sent += len(_drain(o))
    assert sent == pytest.approx(40, abs=1)
    assert o.counters.dropped == 500 - sent
    jittered = _outgoing("STATE")  # 19 Hz with jitter: still 4 Hz on average, not 3
    rng, t, n = random.Random(2), 0.0, 0
    while t < 20.0:
        t += 0.052 + rng.uniform(-0.01, 0.01)
        jittered.offer(b"state", t)
        n += len(_drain(jittered))
    assert n / 20.0 == pytest.approx(4.0, abs=0.1)


def test_a_full_queue_drops_its_oldest() -> None:
    o = _outgoing("LOG")
    for i in range(5):
        o.offer(bytes([i]), float(i))
    assert o.queued == 3 and o.counters.dropped == 2
    assert o.head_time_s() == 2.0  # messages 0 and 1 went


def test_on_request_sends_only_what_was_asked_newest_first() -> None:
    o = _outgoing("IMAGE")
    for i in range(3):
        o.offer(bytes([i]) * 10, float(i))
    assert not o.has_data()
    o.request(1)
    assert o.has_data()
    assert o.head_time_s() == 1.0
    o.next_fragment()
    assert o.t_head_s == 2.0  # the newest went
    assert not o.has_data() and o.queued == 1
