"""``costeer bench shaper``: the network shaper over the emulated DRC bands, against a plain bridge.

In the same run, per band (``1mbps-50ms``, ``100kbps-500ms``):

- ``shaped``: the shipped shaper configuration (its ``CAMERA`` channel: lowest priority, latest
  only) paced to the detected band;
- ``unshaped``: the same LCM traffic bridged by the same endpoints with every channel sent as
  it comes (no decimation, no coding, no FEC, no pacing) -- the baseline.

Traffic: robot state at 50 Hz, a camera image (16 kB, incompressible as a JPEG) at 5 Hz and
SCT events at 2 Hz from the robot; Stop at 2 Hz and shared input at 20 Hz from the station.
Reported: robot state rate and latency at the station, Stop latency at the robot, camera
images delivered, the largest 1 s of link use, router queue drops. Then the link emulator's own
accuracy, and the FEC overhead and delivery under loss. All of it runs in real time.
"""

from __future__ import annotations

import os
import socket
import threading
import time
from typing import Any

import click

from _common import print_table, summary, write_json

LOCAL = "127.0.0.1"


class _Listener:
    def __init__(self, url: str, channels: list[str]):
        import lcm

        self.lc = lcm.LCM(url)
        self.got: dict[str, list[tuple[float, bytes]]] = {c: [] for c in channels}
        for c in channels:
            self.lc.subscribe(f"^{c}$", lambda ch, d: self.got[ch].append((time.time(), d)))
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while not self._stop.is_set():
            self.lc.handle_timeout(20)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)


def _configs() -> tuple[Any, Any]:
    from costeer.comms.shaper import default_shaper_config, load_shaper_config

    shaped = load_shaper_config(default_shaper_config())
    return shaped, shaped.unshaped()


def _traffic(urls: tuple[str, str], seconds: float, stop: threading.Event) -> None:
    import lcm

    from costeer.comms.lcmtypes.costeer_lcm import (
        image_t,
        robot_state_t,
        sct_event_t,
        shared_input_t,
        stop_t,
    )

    robot, station = lcm.LCM(urls[0]), lcm.LCM(urls[1])
    t0, k = time.time(), 0
    while time.time() - t0 < seconds and not stop.is_set():
        now_us = int(time.time() * 1e6)
        m = robot_state_t()
        m.utime, m.seq, m.num_joints = now_us, k, 7
        m.joint_names = [f"panda_joint{i}" for i in range(1, 8)]
        m.q_rad, m.qd_rad_s = [0.01 * k + i for i in range(7)], [0.1] * 7
        robot.publish("ROBOT_STATE", m.encode())
        if k % 10 == 0:
            robot.publish("CAMERA", _image(image_t, now_us).encode())
        if k % 25 == 0:
            e = sct_event_t()
            e.utime, e.seq, e.kind, e.detail_json = now_us, k, "tick", '{"state": "grasp"}'
            robot.publish("SCT_EVENT", e.encode())
            s = stop_t()
            s.utime, s.stop_id = now_us, k
            station.publish("STOP", s.encode())
        if k % 2 == 0:
            u = shared_input_t()
            u.utime, u.num_axes, u.axes = now_us, 3, [0.1, 0.0, -0.2]
            station.publish("SHARED_INPUT", u.encode())
        k += 1
        time.sleep(max(0.0, t0 + k * 0.02 - time.time()))


def _image(image_t: type, utime: int) -> object:
    """A 16 kB image, as incompressible as a JPEG (the DRC's 512x272 q50 was 16.2 kB)."""
    img = image_t()
    img.utime, img.camera, img.width, img.height, img.format = utime, "head", 512, 272, "jpeg"
    img.data = os.urandom(16_000)
    img.size = len(img.data)
    return img


def _cell(band: dict[str, float], config: Any, shaped: bool, seconds: float, port: int,
          warmup_s: float = 2.0) -> dict[str, Any]:
    from costeer.comms.lcmtypes.costeer_lcm import robot_state_t, stop_t
    from costeer.comms.link import LinkEmulator, LinkParams
    from costeer.comms.shaper import ShaperEndpoint
    from costeer.remote.local import free_udp_port

    urls = (f"udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=4194304",
            f"udpm://239.255.76.68:{port + 1}?ttl=0&recv_buf_size=4194304")
    params = LinkParams(rate_bps=band["rate_bps"], delay_s=band["delay_s"])
    at_station = _Listener(urls[1], ["ROBOT_STATE", "CAMERA"])
    at_robot = _Listener(urls[0], ["STOP"])
    pr, ps = free_udp_port(LOCAL), free_udp_port(LOCAL)
    per_second: list[float] = []
    fixed = None if shaped else 1e9
    with LinkEmulator((LOCAL, 0), (LOCAL, 0), a_peer=(LOCAL, pr), b_peer=(LOCAL, ps),
                      a_to_b=params, b_to_a=params, seed=1) as emu, \
            ShaperEndpoint(config, "robot", urls[0], (LOCAL, pr), emu.addresses["a"],
                           rate_bps=fixed), \
            ShaperEndpoint(config, "station", urls[1], (LOCAL, ps), emu.addresses["b"],
                           rate_bps=fixed):
        stop = threading.Event()
        gen = threading.Thread(target=_traffic, args=(urls, warmup_s + seconds, stop))
        t0 = time.time()
        gen.start()
        last: tuple[float, int] | None = None
        while gen.is_alive():
            time.sleep(1.0)
            c = emu.counters()["a_to_b"]
            now, wire = time.monotonic(), c.delivered_bytes + 28 * c.delivered
            if last is not None and time.time() - t0 > warmup_s:
                per_second.append((wire - last[1]) * 8.0 / (now - last[0]))
            last = (now, wire)
        time.sleep(params.delay_s + 1.5)
        drops = emu.counters()["a_to_b"].queue_drops
    at_station.close()
    at_robot.close()
    t_measure = t0 + warmup_s
    states = [(t, robot_state_t.decode(d)) for t, d in at_station.got["ROBOT_STATE"]]
    states = [(t, m) for t, m in states if m.utime / 1e6 >= t_measure]
    stops = [(t, stop_t.decode(d)) for t, d in at_robot.got["STOP"]]
    stops = [(t, m) for t, m in stops if m.utime / 1e6 >= t_measure]
    state_lat = summary([t - m.utime / 1e6 for t, m in states])
    stop_lat = summary([t - m.utime / 1e6 for t, m in stops])
    sent_stops = int(seconds * 2)
    return {
        "state_rate_hz": len(states) / seconds,
        "state_latency_p50_s": state_lat["median"],
        "state_latency_p99_s": state_lat.get("p99", float("nan")),
        "stop_delivered": len(stops) / max(1, sent_stops),
        "stop_latency_p99_s": stop_lat.get("p99", float("nan")),
        "camera_hz": len([1 for t, _ in at_station.got["CAMERA"] if t >= t_measure]) / seconds,
        "link_bps_max": max(per_second) if per_second else float("nan"),
        "link_use_max": (max(per_second) / band["rate_bps"]) if per_second else float("nan"),
        "router_queue_drops": drops,
    }


def _emulator_accuracy(band_name: str, band: dict[str, float]) -> dict[str, Any]:
    from costeer.comms.link import LinkEmulator, LinkParams

    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind((LOCAL, 0))
    rx.settimeout(band["delay_s"] + 1.5)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    got: list[tuple[float, float]] = []

    def receive() -> None:
        try:
            while True:
                d = rx.recv(2048)
                got.append((float(d[:20].decode()), time.time()))
        except TimeoutError:
            pass

    out = {}
    for phase, loss, offered, size in (("overload", 0.0, 2.0, 1000), ("light", 0.05, 0.5, 200)):
        got.clear()
        thread = threading.Thread(target=receive)
        thread.start()
        params = LinkParams(rate_bps=band["rate_bps"], delay_s=band["delay_s"], loss=loss)
        with LinkEmulator((LOCAL, 0), (LOCAL, 0), b_peer=rx.getsockname(), a_to_b=params,
                          seed=2) as emu:
            t0, k = time.time(), 0
            while time.time() - t0 < 4.0:
                tx.sendto(f"{time.time():20.6f}".encode() + bytes(size - 48),
                          emu.addresses["a"])
                k += 1
                time.sleep(max(0.0, t0 + k * size * 8 / (offered * band["rate_bps"])
                               - time.time()))
            thread.join()
            c = emu.counters()["a_to_b"]
        arrive = sorted(a for _, a in got)[3:]
        lat = summary([a - s for s, a in got])
        if phase == "overload":
            out["rate_bps"] = (len(arrive) - 1) * 1000 * 8 / (arrive[-1] - arrive[0])
            out["latency_max_s"] = lat["max"]
        else:
            out["delay_median_s"] = lat["median"]
            out["loss"] = c.lost / max(1, c.received)
    rx.close()
    tx.close()
    return {"band": band_name, "configured_rate_bps": band["rate_bps"],
            "configured_delay_s": band["delay_s"], **out}


def _fec(loss: float, fec: bool, seconds: float, port: int) -> dict[str, Any]:
    import lcm

    from costeer.comms.link import LinkEmulator, LinkParams
    from costeer.comms.shaper import ShaperEndpoint, parse_shaper_config
    from costeer.remote.local import free_udp_port

    cfg = parse_shaper_config("expected_loss: 0.05\nchannels:\n  DATA: {from: robot, "
                              f"mode: always, queue: 64, fec: {str(fec).lower()}}}\n")
    urls = (f"udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=4194304",
            f"udpm://239.255.76.68:{port + 1}?ttl=0&recv_buf_size=4194304")
    params = LinkParams(rate_bps=1e6, delay_s=0.05, loss=loss)
    at_station = _Listener(urls[1], ["DATA"])
    bus = lcm.LCM(urls[0])
    pr, ps = free_udp_port(LOCAL), free_udp_port(LOCAL)
    n = int(seconds * 10)
    with LinkEmulator((LOCAL, 0), (LOCAL, 0), a_peer=(LOCAL, pr), b_peer=(LOCAL, ps),
                      a_to_b=params, b_to_a=params, seed=3) as emu, \
            ShaperEndpoint(cfg, "robot", urls[0], (LOCAL, pr), emu.addresses["a"],
                           rate_bps=900_000), \
            ShaperEndpoint(cfg, "station", urls[1], (LOCAL, ps), emu.addresses["b"],
                           rate_bps=900_000):
        for _ in range(n):
            bus.publish("DATA", os.urandom(4_800))
            time.sleep(0.1)
        time.sleep(0.5)
        c = emu.counters()["a_to_b"]
    at_station.close()
    return {"loss": loss, "fec": fec, "messages": n,
            "delivered": len(at_station.got["DATA"]) / n,
            "overhead": (c.received_bytes + 28 * c.received) / (n * 4_800)}


@click.command(name="shaper")
@click.option("--seconds", type=float, default=15.0, show_default=True,
              help="Measured seconds per band and mode (after a 2 s warm-up).")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), default=None,
              help="Write the results here.")
def command(seconds: float, json_out: str | None) -> int:
    """Shaped vs unshaped over both DRC bands; link emulator accuracy; FEC overhead."""
    from costeer.comms.link import DRC_BANDS

    shaped_cfg, plain_cfg = _configs()
    port = 23000 + (os.getpid() % 400) * 10
    bands = []
    for name, band in DRC_BANDS.items():
        row: dict[str, Any] = {"name": name, **band}
        for mode, cfg in (("shaped", shaped_cfg), ("unshaped", plain_cfg)):
            click.echo(f"{name}: {mode} ({seconds:g} s) ...", err=True)
            row[mode] = _cell(band, cfg, mode == "shaped", seconds, port)
            port += 2
        bands.append(row)
    keys = ["state_rate_hz", "state_latency_p99_s", "stop_latency_p99_s", "stop_delivered",
            "camera_hz", "link_use_max", "router_queue_drops"]
    print_table(["band", "mode", *keys],
                [[b["name"], m, *[b[m][k] for k in keys]] for b in bands
                 for m in ("shaped", "unshaped")], "shaper vs a plain bridge")
    click.echo(err=True)
    emulator = [_emulator_accuracy(n, b) for n, b in DRC_BANDS.items()]
    print_table(["band", "rate_bps", "configured", "delay_median_s", "configured_delay_s",
                 "latency_max_s", "loss (5 % set)"],
                [[e["band"], e["rate_bps"], e["configured_rate_bps"], e["delay_median_s"],
                  e["configured_delay_s"], e["latency_max_s"], e["loss"]] for e in emulator],
                "\nlink emulator")
    fec = []
    for loss in (0.0, 0.05, 0.10):
        for on in (True, False):
            fec.append(_fec(loss, on, max(3.0, seconds / 3), port))
            port += 2
    print_table(["link loss", "fec", "delivered", "link bytes / message bytes"],
                [[f["loss"], f["fec"], f["delivered"], f["overhead"]] for f in fec],
                "\nFEC (4,800-byte messages: k = 5, n = 6)")
    write_json(json_out, {"bands": bands, "emulator": emulator, "fec": fec,
                          "seconds": seconds})
    return 0
