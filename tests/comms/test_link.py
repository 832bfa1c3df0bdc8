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


def test_a_late_loop_neither_loses_tokens_nor_bunches_packets() -> None:
    """What load does to the relay: it looks rarely. The leave times are computed, so the
    packets delivered by each look are exactly those an always-awake loop delivers by then."""
    p = LinkParams(rate_bps=100_000, delay_s=0.05)
    sends = [k * 0.02 for k in range(200)]
    exact = _virtual(p, sends)[1]
    due_by = sorted(a for _, a in exact)
    late = Direction(p, random.Random(0), 0.0)
    delivered, i = 0, 0
    for look in [k * 0.37 for k in range(1, 40)]:  # a loop that wakes every 0.37 s
        while i < len(sends) and sends[i] <= look:
            late.offer(struct.pack("!d", sends[i]) + bytes(964), sends[i])
            i += 1
        delivered += len(late.due(look))
        assert delivered == sum(1 for a in due_by if a <= look)


def _relay_probe(link_params: LinkParams, count: int, hang_s: float = 60.0):
    """Send ``count`` datagrams through a real relay on loopback at once; return
    ``(sent at, arrived at, sequence number)`` per delivered one and the relay's counters.

    The waits are for events (the relay has accounted for every datagram, the receiver has
    them all); ``hang_s`` only bounds a hang, it is not a speed the test expects.
    """
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 * 1024 * 1024)
    rx.bind(LOCAL)
    rx.settimeout(0.1)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    got: list[tuple[float, float, int]] = []
    stop = threading.Event()

    def receive() -> None:
        while not stop.is_set():
            try:
                data = rx.recv(2048)
            except TimeoutError:
                continue
            sent, seq = struct.unpack("!dI", data[:12])
            got.append((sent, time.monotonic(), seq))

    def wait_for(condition) -> None:
        deadline = time.monotonic() + hang_s
        while not condition():
            assert time.monotonic() < deadline, "the relay hung"
            time.sleep(0.02)

    thread = threading.Thread(target=receive)
    thread.start()
    try:
        with LinkEmulator(LOCAL, LOCAL, b_peer=rx.getsockname(), a_to_b=link_params,
                          seed=1) as link:
            for seq in range(count):
                tx.sendto(struct.pack("!dI", time.monotonic(), seq) + bytes(960),
                          link.addresses["a"])

            def accounted() -> bool:
                c = link.counters()["a_to_b"]
                return c.received == count and c.delivered + c.queue_drops + c.lost == count

            wait_for(accounted)
            counters = link.counters()["a_to_b"]
            wait_for(lambda: len(got) >= counters.delivered)
    finally:
        stop.set()
        thread.join()
        rx.close()
        tx.close()
    return got, counters


def test_the_relay_on_loopback_keeps_rate_queue_and_delay() -> None:
    """A burst of 60 datagrams (60 kB) into a 10 kB queue at 100 kbps through the real relay.

    Load may make the relay and the receiver late, never early, so every check is a bound
    that holds however slow the machine is: no datagram arrives before its send time plus the
    delay; what got out fits the token bucket (burst + rate x time) measured to the last
    arrival; the queue never held more than its size; the rest was dropped at the queue.
    The exact leave times are checked in virtual time above.
    """
    p = LinkParams(rate_bps=100_000, delay_s=0.05, queue_bytes=10_000)
    got, counters = _relay_probe(p, 60)
    wire = 972 + p.overhead_bytes
    assert counters.delivered == len(got) and counters.lost == 0
    assert counters.queue_drops > 0  # 60 kB can't drain through 100 kbps while it is sent
    assert counters.max_queue_bytes <= p.queue_limit_bytes
    assert counters.delivered >= p.queue_limit_bytes // wire  # a full queue's worth got out
    assert [seq for _, _, seq in got] == sorted(seq for _, _, seq in got)  # FIFO
    assert all(a - s >= p.delay_s for s, a, _ in got)
    first_sent = min(s for s, _, _ in got)
    last_arrival = max(a for _, a, _ in got)
    wire_out = counters.delivered * wire
    assert wire_out <= p.burst_bytes + (last_arrival - p.delay_s - first_sent) * p.rate_bps / 8


def test_the_link_changes_while_running_through_its_control_socket() -> None:
    with LinkEmulator(LOCAL, LOCAL, control=LOCAL) as link:
        ctl = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        ctl.settimeout(30.0)  # bounds a hang only
        ctl.sendto(json.dumps({"rate_bps": 1e5, "delay_s": 0.5}).encode(),
                   link.addresses["control"])
        assert json.loads(ctl.recv(1000)) == {"ok": True}
        ctl.sendto(json.dumps({"rate": 1}).encode(), link.addresses["control"])
        reply = json.loads(ctl.recv(1000))
        assert not reply["ok"] and "rate_bps" in reply["error"]
        deadline = time.monotonic() + 30.0  # bounds a hang only
        while link.directions["b_to_a"].params.delay_s != 0.5 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert link.directions["a_to_b"].params.rate_bps == 1e5
        assert link.directions["b_to_a"].params.delay_s == 0.5
        ctl.close()


def test_the_cli_names_a_bad_band(capsys) -> None:
    assert main(["link", "--band", "1mbps", "--duration", "0"]) == 2
    assert "did you mean '1mbps-50ms'" in capsys.readouterr().err
