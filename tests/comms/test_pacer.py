"""The shaper's pacer: no window of 1 s carries more than the rate, and the rate is used."""

from __future__ import annotations

import random

import pytest

from costeer.comms.shaper.pacer import Pacer

MAX_BYTES = 1050


def _drive(rate_bps: float, seconds: float, seed: int, late_s: float) -> list[tuple[float, int]]:
    """Send as fast as the pacer allows; wake-ups late by up to ``late_s``, and sends that
    return later than decided (a preempted sender). Returns (time at the link, wire bytes)."""
    rng = random.Random(seed)
    pacer = Pacer(MAX_BYTES)
    now, out = 0.0, []
    while now < seconds:
        now = max(now, pacer.earliest_s(now, rate_bps)) + rng.uniform(0.0, late_s)
        if now < pacer.earliest_s(now, rate_bps):
            continue
        wire = rng.choice([MAX_BYTES, MAX_BYTES, 200, 78, 600])
        at_link = now + rng.uniform(0.0, late_s)  # between deciding and the send returning
        out.append((at_link, wire))
        pacer.sent(wire, now, at_link + rng.uniform(0.0, late_s), rate_bps)
    return out


def _max_window_bytes(sends: list[tuple[float, int]], window_s: float = 1.0) -> int:
    sends = sorted(sends)
    best, lo, total = 0, 0, 0
    for t, wire in sends:
        total += wire
        while sends[lo][0] + window_s <= t:
            total -= sends[lo][1]
            lo += 1
        best = max(best, total)
    return best


@pytest.mark.parametrize("rate_bps", [95_000, 950_000])
@pytest.mark.parametrize("late_s", [0.0, 0.03])
def test_no_second_at_the_link_carries_more_than_the_rate(rate_bps: float, late_s: float):
    sends = _drive(rate_bps, 10.0, seed=7, late_s=late_s)
    assert _max_window_bytes(sends) * 8 <= rate_bps
    if late_s == 0.0:  # (a late wake-up loses its time, by design: never above the rate)
        total = sum(w for _, w in sends) * 8 / (sends[-1][0] - sends[0][0])
        assert total >= 0.9 * rate_bps  # the budget costs about one datagram a second


def test_slots_alone_would_overfill_a_window():
    """Without the window budget (slots only) a 1 s window holds one datagram too many."""
    pacer = Pacer(MAX_BYTES, window_s=1e-9)  # a window too short to bind: slots only
    now, sends = 0.0, []
    while now < 10.0:
        now = max(now, pacer.earliest_s(now, 95_000))
        sends.append((now, MAX_BYTES))
        pacer.sent(MAX_BYTES, now, now, 95_000)
    assert _max_window_bytes(sends) * 8 > 95_000
