"""The shaper across two network namespaces joined by a veth pair with a real ``tc tbf`` limit.

Where ``ip netns`` and ``tc`` work (root on Linux), the robot side and the station side each
get a namespace of their own (their LCM networks on their own loopback), joined by a veth pair
whose two ends are rate-limited by the kernel's token bucket filter: 100 kbit/s with a queue
of 1 s at the rate (12,500 bytes), as the DRC's slow band. ``costeer shaper`` runs in each
namespace as a process; a robot-side process publishes its state and a 16 kB camera image
every tick (20 Hz). This kernel has no ``netem``, so the link has no propagation delay and the
band cannot be detected from the latency: the endpoints are given the slow band's sending rate
(``--rate-bps 95000``). Shaped, the kernel's queue never drops and the state stays at 4 Hz with
little latency; bridged plainly (``--unshaped``) the queue overflows and the state waits
behind it. Elsewhere the test is skipped, saying why.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterator

import pytest

RATE = "100kbit"
QUEUE_BYTES = 12_500  # 1 s at 100 kbit/s
SECONDS = 8.0

PUBLISH = """
import os, sys, time
import lcm
from costeer.comms.lcmtypes.costeer_lcm import robot_state_t
bus, k = lcm.LCM(sys.argv[1]), 0
t0 = time.time()
while time.time() - t0 < float(sys.argv[2]):
    m = robot_state_t()
    m.utime, m.seq, m.num_joints = int(time.time() * 1e6), k, 7
    m.joint_names = [f"panda_joint{i}" for i in range(1, 8)]
    m.q_rad, m.qd_rad_s = [0.1 * i for i in range(7)], [0.0] * 7
    bus.publish("ROBOT_STATE", m.encode())
    bus.publish("CAMERA", os.urandom(16_000))
    k += 1
    time.sleep(0.05)
"""

LISTEN = """
import json, sys, time
import lcm
from costeer.comms.lcmtypes.costeer_lcm import robot_state_t
bus, got = lcm.LCM(sys.argv[1]), {"state": [], "camera": 0}
def on_state(channel, data):
    got["state"].append([time.time(), robot_state_t.decode(data).utime / 1e6])
def on_camera(channel, data):
    got["camera"] += 1
ready = []
bus.subscribe("ROBOT_STATE", on_state)
bus.subscribe("CAMERA", on_camera)
bus.subscribe("SHAPER_STATS_ROBOT", lambda channel, data: ready.append(1))
t_wait = time.time()
while not ready and time.time() - t_wait < 60:  # both shapers up and carrying across
    bus.handle_timeout(100)
print("ready" if ready else "no shaper", flush=True)
t0 = time.time()
while time.time() - t0 < float(sys.argv[2]):
    bus.handle_timeout(50)
print(json.dumps(got))
"""


def _sh(*args: str) -> str:
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


@pytest.fixture
def namespaces() -> Iterator[dict[str, str]]:
    """Two namespaces (robot, station) joined by a tbf-limited veth pair, or a skip."""
    with contextlib.contextmanager(_namespaces)() as names:
        yield names


def _namespaces() -> Iterator[dict[str, str]]:
    if not sys.platform.startswith("linux"):
        pytest.skip("network namespaces are Linux's")
    if os.geteuid() != 0:
        pytest.skip("ip netns and tc need root")
    if not (shutil.which("ip") and shutil.which("tc")):
        pytest.skip("iproute2 (ip, tc) is not installed")
    tag = f"cst{os.getpid() % 100000}"
    net = f"10.77.{os.getpid() % 250}"
    ns = {"robot": f"{tag}r", "station": f"{tag}s"}
    dev = {"robot": f"{tag}r0", "station": f"{tag}s0"}
    addr = {"robot": f"{net}.1", "station": f"{net}.2"}
    made: list[str] = []
    try:
        for side in ns:
            _sh("ip", "netns", "add", ns[side])
            made.append(ns[side])
        _sh("ip", "link", "add", dev["robot"], "type", "veth", "peer", "name", dev["station"])
        for side in ns:
            n = ns[side]
            _sh("ip", "link", "set", dev[side], "netns", n)
            _sh("ip", "-n", n, "addr", "add", f"{addr[side]}/24", "dev", dev[side])
            _sh("ip", "-n", n, "link", "set", "lo", "up")
            _sh("ip", "-n", n, "link", "set", "lo", "multicast", "on")
            _sh("ip", "-n", n, "link", "set", dev[side], "up")
            _sh("ip", "-n", n, "route", "add", "224.0.0.0/4", "dev", "lo")  # LCM stays here
            _sh("ip", "netns", "exec", n, "tc", "qdisc", "add", "dev", dev[side], "root",
                "tbf", "rate", RATE, "burst", "1600", "limit", str(QUEUE_BYTES))
    except (subprocess.CalledProcessError, OSError) as exc:
        for n in made:
            subprocess.run(["ip", "netns", "del", n], capture_output=True)
        why = getattr(exc, "stderr", "") or str(exc)
        pytest.skip(f"cannot set up namespaces with a tbf limit here: {why.strip()}")
    try:
        yield {**{f"ns_{k}": v for k, v in ns.items()}, **{f"dev_{k}": v for k, v in dev.items()},
               **{f"addr_{k}": v for k, v in addr.items()}}
    finally:
        for n in made:
            subprocess.run(["ip", "netns", "del", n], capture_output=True)


def _in(ns: str, *args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen(["ip", "netns", "exec", ns, sys.executable, *args], **kw)


def _run(n: dict[str, str], shaped: bool) -> tuple[dict, int, int]:
    """(what the station saw, the robot side's tbf drops, its bytes sent)."""
    url = "udpm://239.255.76.67:7667?ttl=0"  # the same URL: the namespaces keep them apart
    extra = ["--rate-bps", "95000"] if shaped else ["--unshaped"]
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    procs = [
        _in(n["ns_robot"], "-m", "costeer", "shaper", "--side", "robot", "--lcm", url,
            "--listen", f"{n['addr_robot']}:17001", "--peer", f"{n['addr_station']}:17002",
            "--quiet", *extra, **quiet),
        _in(n["ns_station"], "-m", "costeer", "shaper", "--side", "station", "--lcm", url,
            "--listen", f"{n['addr_station']}:17002", "--peer", f"{n['addr_robot']}:17001",
            "--quiet", *extra, **quiet)]
    try:
        listener = _in(n["ns_station"], "-c", LISTEN, url, str(SECONDS + 3),
                       stdout=subprocess.PIPE, text=True)
        procs.append(listener)
        assert listener.stdout is not None
        assert listener.stdout.readline().strip() == "ready"
        publisher = _in(n["ns_robot"], "-c", PUBLISH, url, str(SECONDS))
        procs.append(publisher)
        out, _ = listener.communicate(timeout=SECONDS + 60)
        publisher.wait(timeout=30)
    finally:
        for p in procs:
            if p.poll() is None:
                p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    stats = _sh("ip", "netns", "exec", n["ns_robot"], "tc", "-s", "qdisc", "show", "dev",
                n["dev_robot"])
    m = re.search(r"Sent (\d+) bytes \d+ pkt \(dropped (\d+)", stats)
    assert m, stats
    return json.loads(out), int(m.group(2)), int(m.group(1))


def _state_figures(seen: dict) -> tuple[float, float]:
    """(state rate after the first 2 s [Hz], p99 latency [s]); the namespaces share a clock."""
    states = seen["state"]
    t0 = min(t for t, _ in states)
    late = sorted(t - sent for t, sent in states if t - t0 > 2.0)
    span = max(t for t, _ in states) - t0 - 2.0
    return len(late) / max(span, 1e-9), late[int(0.99 * (len(late) - 1))]


@pytest.mark.slow
def test_the_shaper_keeps_a_real_tbf_queue_empty_across_namespaces(namespaces):
    seen, drops, sent = _run(namespaces, shaped=True)
    rate_hz, p99 = _state_figures(seen)
    assert drops == 0  # the kernel's token bucket never had to drop
    assert rate_hz >= 3.5, rate_hz  # the 4 Hz decimation, under a camera image every tick
    assert p99 <= 0.5, p99  # no propagation delay here: a datagram or two, not a queue
    assert seen["camera"] > 0  # the images get what is left
    assert sent > 0

    plain, plain_drops, _ = _run(namespaces, shaped=False)
    assert plain_drops > 0  # unshaped, the same traffic overflows the kernel's queue
    assert _state_figures(plain)[1] > p99
