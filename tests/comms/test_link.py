"""The link emulator: rate, queue, delay, jitter and loss as a router's, on loopback."""

from __future__ import annotations

import json
import random
import socket
import struct
import threading
import time

import pytest

from costeer.cli import main
from costeer.comms.link import Direction, LinkEmulator, LinkParams, parse_schedule
from costeer.errors import InputError

LOCAL = ("127.0.0.1", 0)


def _virtual(params: LinkParams, send_times: list[float], size: int = 972, seed: int = 0):
    """Feed a Direction in virtual time; return (send time, arrival time) per delivered packet."""
    d = Direction(params, random.Random(seed), 0.0)
    arrivals = []
    events = sorted(send_times)
    t, i = 0.0, 0
    horizon = events[-1] + params.delay_s + 10.0
    while t < horizon:
        nxt = min(events[i] if i < len(events) else float("inf"), d.next_event_s(t))
        if nxt == float("inf"):
            break
        t = nxt
        while i < len(events) and events[i] <= t:
            d.offer(struct.pack("!d", events[i]) + bytes(size - 8), t)
            i += 1
        for data in d.due(t):
            arrivals.append((struct.unpack("!d", data[:8])[0], t))
    return d, arrivals


def test_the_rate_is_the_token_bucket_rate_in_wire_bytes() -> None:
    p = LinkParams(rate_bps=100_000, delay_s=0.5)
    _, got = _virtual(p, [k * 0.04 for k in range(100)])  # 1,000 wire bytes at 200 kbps
    arrive = [a for _, a in got][3:]  # the first ones leave on the full bucket
    rate = (len(arrive) - 1) * 1000 * 8 / (arrive[-1] - arrive[0])
    assert rate == pytest.approx(100_000, rel=1e-6)


def test_the_default_queue_holds_one_second_at_the_rate_then_drops() -> None:
    p = LinkParams(rate_bps=100_000, delay_s=0.5)
    assert p.queue_limit_bytes == pytest.approx(12_500)
    d, got = _virtual(p, [k * 0.02 for k in range(200)])  # 400 kbps offered for 4 s
    latency = [a - s for s, a in got]
    assert max(latency) == pytest.approx(0.5 + 1.0, abs=0.09)  # delay + a full queue
    assert d.counters.queue_drops > 100
    assert min(latency) == pytest.approx(0.5)  # the first packet: the bucket was full


def test_light_traffic_sees_only_the_delay() -> None:
    _, got = _virtual(LinkParams(rate_bps=1e6, delay_s=0.05), [k * 0.1 for k in range(20)])
    assert len(got) == 20
    assert all(a - s == pytest.approx(0.05, abs=1e-9) for s, a in got)


def test_loss_is_its_probability_and_seeded() -> None:
    p = LinkParams(loss=0.1)
    sends = [k * 0.001 for k in range(4000)]
    d1, got1 = _virtual(p, sends, seed=3)
    _, got2 = _virtual(p, sends, seed=3)
    d3, _ = _virtual(p, sends, seed=4)
    assert d1.counters.lost / 4000 == pytest.approx(0.1, abs=0.015)
    assert got1 == got2
    assert d3.counters.lost != d1.counters.lost


def test_jitter_varies_the_delay_without_reordering() -> None:
    _, got = _virtual(LinkParams(delay_s=0.1, jitter_s=0.01), [k * 0.05 for k in range(400)])
    lat = [a - s for s, a in got]
    mean = sum(lat) / len(lat)
    std = (sum((x - mean) ** 2 for x in lat) / len(lat)) ** 0.5
    assert mean == pytest.approx(0.1, abs=0.003) and std == pytest.approx(0.01, rel=0.25)
    sent = [s for s, _ in got]
    assert sent == sorted(sent)


def test_bad_settings_name_the_setting() -> None:
    with pytest.raises(InputError, match="loss"):
        LinkParams(loss=1.5)
    with pytest.raises(InputError, match="did you mean 'delay_s'"):
        LinkParams().with_changes({"delay": 0.1})


def test_a_schedule_steps_through_bands_and_bad_entries_are_located() -> None:
    sched = parse_schedule("schedule:\n  - {band: 1mbps-50ms, for_s: 60}\n"
                           "  - {band: 100kbps-500ms, for_s: 60}\nrepeat: true\n")
    assert sched.at(10).band == "1mbps-50ms" and sched.at(61).band == "100kbps-500ms"
    assert sched.at(125).band == "1mbps-50ms"
    with pytest.raises(InputError, match=r"s.yaml:2:\d+: unknown band 'slo'"):
        parse_schedule("schedule:\n  - {band: slo, for_s: 1}\n", "s.yaml")


def _relay_probe(link_params: LinkParams, offered_bps: float, seconds: float):
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(LOCAL)
    rx.settimeout(link_params.delay_s + 1.5)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    got: list[tuple[float, float]] = []

    def receive() -> None:
        try:
            while True:
                data = rx.recv(2048)
                now = time.monotonic()
                got.append((struct.unpack("!d", data[:8])[0], now))
        except TimeoutError:
            pass

    thread = threading.Thread(target=receive)
    thread.start()
    with LinkEmulator(LOCAL, LOCAL, b_peer=rx.getsockname(), a_to_b=link_params,
                      seed=1) as link:
        t0 = time.monotonic()
        k = 0
        while time.monotonic() - t0 < seconds:
            tx.sendto(struct.pack("!d", time.monotonic()) + bytes(964), link.addresses["a"])
            k += 1
            time.sleep(max(0.0, t0 + k * 8000 / offered_bps - time.monotonic()))
        thread.join()
        counters = link.counters()["a_to_b"]
    rx.close()
    tx.close()
    return got, counters


def test_the_relay_on_loopback_keeps_rate_and_delay() -> None:
    got, counters = _relay_probe(LinkParams(rate_bps=1e6, delay_s=0.05), 2e6, 1.2)
    arrive = [a for _, a in got]
    rate = (len(arrive) - 1) * 1000 * 8 / (arrive[-1] - arrive[0])
    assert rate == pytest.approx(1e6, rel=0.05)
    assert min(a - s for s, a in got) == pytest.approx(0.05, abs=0.004)
    assert counters.queue_drops > 0 and counters.delivered == len(got)


def test_the_link_changes_while_running_through_its_control_socket() -> None:
    with LinkEmulator(LOCAL, LOCAL, control=LOCAL) as link:
        ctl = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        ctl.settimeout(2.0)
        ctl.sendto(json.dumps({"rate_bps": 1e5, "delay_s": 0.5}).encode(),
                   link.addresses["control"])
        assert json.loads(ctl.recv(1000)) == {"ok": True}
        ctl.sendto(json.dumps({"rate": 1}).encode(), link.addresses["control"])
        reply = json.loads(ctl.recv(1000))
        assert not reply["ok"] and "rate_bps" in reply["error"]
        deadline = time.monotonic() + 2.0
        while link.directions["b_to_a"].params.delay_s != 0.5 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert link.directions["a_to_b"].params.rate_bps == 1e5
        assert link.directions["b_to_a"].params.delay_s == 0.5
        ctl.close()


def test_the_cli_names_a_bad_band(capsys) -> None:
    assert main(["link", "--band", "1mbps", "--duration", "0"]) == 2
    assert "did you mean '1mbps-50ms'" in capsys.readouterr().err
