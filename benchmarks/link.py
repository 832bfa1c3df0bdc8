"""``costeer bench link``: demo 1 run by the robot-side and station processes over the link.

Per DRC band, in the same run: the processes ``costeer robot`` and ``costeer station`` on
their own LCM networks, joined by two ``costeer shaper`` processes over the link emulator
(here, in this process, so that its counters are read), shaped and unshaped (``--unshaped``:
the same channels bridged as they come). A stand-in for the perception server publishes a
16 kB camera image at ``--camera-hz`` on the robot side. The station presses Stop
``--stop-at`` seconds after the start and resumes 2 s later. Mode: supervised autonomy (the
operator's approval is given up front) on both bands, and on the fast band shared control
(``shared``: a seeded simulated person at the station steers through the link).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
from typing import Any

import click

from _common import print_table, summary, write_json

LOCAL = "127.0.0.1"

MODES: dict[str, tuple[str, ...] | None] = {"supervised": None, "shared": ("1mbps-50ms",)}
"""The modes and the bands each runs on (None: every band)."""


def _runs_on(mode: str, band: str) -> bool:
    bands = MODES[mode]
    return bands is None or band in bands


def _costeer(*args: str, **kw: Any) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "costeer", *args], **kw)


def _camera(url: str, hz: float, stop: threading.Event) -> None:
    import lcm

    from costeer.comms.lcmtypes.costeer_lcm import image_t

    bus = lcm.LCM(url)
    while hz > 0 and not stop.wait(1.0 / hz):
        img = image_t()
        img.utime, img.camera, img.width, img.height = int(time.time() * 1e6), "head", 512, 272
        img.format, img.data = "jpeg", os.urandom(16_000)
        img.size = len(img.data)
        bus.publish("CAMERA", img.encode())


STAGES = ("publish_to_shaper", "shaper_queue", "fragments", "link", "reassembly")
"""Where a robot state's time goes, in order (``--trace``): from its ``utime`` to the robot
endpoint reading it off LCM; waiting there for a slot; between its first and last datagram;
from its last datagram sent to its first received (the link's delay, transmission and router
queue); to its publication on the station's network."""


def _read_trace(path: str) -> list[dict[str, Any]]:
    try:
        with open(path, encoding="utf-8") as f:
            return [json.loads(line) for line in f if line.strip()]
    except (OSError, ValueError):
        return []


def _breakdown(robot_trace: str, station_trace: str,
               channel: str = "ROBOT_STATE") -> dict[str, Any]:
    """Per stage, the median, p99 and max of a channel's messages (seconds), joined on the
    message number; ``total`` is utime to publication at the station."""
    sent = {r["no"]: r for r in _read_trace(robot_trace) if r["ch"] == channel}
    rows = []
    for r in _read_trace(station_trace):
        o = sent.get(r["no"]) if r["ch"] == channel else None
        if o is None or o.get("utime") is None:
            continue
        rows.append({"publish_to_shaper": o["offer"] - o["utime"],
                     "shaper_queue": o["first"] - o["offer"],
                     "fragments": o["last"] - o["first"], "link": r["first"] - o["last"],
                     "reassembly": r["done"] - r["first"], "total": r["done"] - o["utime"]})
    out: dict[str, Any] = {"messages": len(rows)}
    for key in (*STAGES, "total"):
        v = [row[key] for row in rows]
        out[key] = {k: summary(v)[k] for k in ("median", "p99", "max")} if v else None
    # the stages of the slowest messages: what made them slow
    worst = sorted(rows, key=lambda row: -row["total"])[:3]
    out["slowest"] = [{k: round(v, 4) for k, v in row.items()} for row in worst]
    return out


def _state_gaps(url: str, stop: threading.Event, gaps: list[float],
                latency_s: list[float] | None = None) -> None:
    """Record the gaps between consecutive ``ROBOT_STATE`` time stamps on a network (the
    robot's: how long the robot side published nothing), and with ``latency_s`` each one's
    arrival minus its time stamp (the station's: the latency before the station process)."""
    import select

    import lcm

    from costeer.comms.lcmtypes.costeer_lcm import robot_state_t

    bus, last = lcm.LCM(url), [None]

    def on_state(_channel: str, data: bytes) -> None:
        utime = robot_state_t.decode(data).utime / 1e6
        if latency_s is not None:
            latency_s.append(time.time() - utime)
        if last[0] is not None:
            gaps.append(utime - last[0])
        last[0] = utime

    bus.subscribe("^ROBOT_STATE$", on_state)
    while not stop.is_set():
        if select.select([bus.fileno()], [], [], 0.1)[0]:
            bus.handle_timeout(0)


EMULATOR_NICE = -10
"""The emulator's thread runs at this nice value where the process may raise its priority
(root): it stands for the network, which shares no processor with the two sides; on a loaded
machine a relay thread scheduled late adds its lag to every packet (measured: up to 0.8 s at
a load average of 20, the "link" stage of ``--trace``), which no link has."""


def _raise_emulator_priority() -> bool:
    """Give the emulator's relay thread (``costeer-link``) ``EMULATOR_NICE``; False if not
    permitted (the run then says so in its JSON)."""
    raised = False
    for thread in threading.enumerate():
        if thread.name == "costeer-link" and thread.native_id is not None:
            try:
                os.setpriority(os.PRIO_PROCESS, thread.native_id, EMULATOR_NICE)
                raised = True
            except OSError:
                return False
    return raised


def _run(band: dict[str, float], shaped: bool, port: int, stop_at_s: float,
         camera_hz: float, timeout_s: float, level: str = "supervised",
         seed: int = 0, trace_dir: str | None = None) -> dict[str, Any]:
    from costeer.comms.link import WINDOW_S, LinkEmulator, LinkParams
    from costeer.remote.local import end_processes, free_udp_port

    urls = (f"udpm://239.255.76.67:{port}?ttl=0&recv_buf_size=4194304",
            f"udpm://239.255.76.68:{port + 1}?ttl=0&recv_buf_size=4194304")
    params = LinkParams(rate_bps=band["rate_bps"], delay_s=band["delay_s"])
    pr, ps = free_udp_port(LOCAL), free_udp_port(LOCAL)
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    extra = [] if shaped else ["--unshaped"]
    traces = {}
    if trace_dir is not None:
        os.makedirs(trace_dir, exist_ok=True)
        stem = os.path.join(trace_dir, f"{'shaped' if shaped else 'unshaped'}-{port}")
        traces = {side: f"{stem}-{side}.jsonl" for side in ("robot", "station")}
    procs: list[subprocess.Popen] = []
    per_second: list[float] = []
    stop = threading.Event()
    with LinkEmulator((LOCAL, 0), (LOCAL, 0), a_peer=(LOCAL, pr), b_peer=(LOCAL, ps),
                      a_to_b=params, b_to_a=params, seed=port) as emu:
        a, b = emu.addresses["a"], emu.addresses["b"]
        emulator_raised = _raise_emulator_priority()
        try:
            procs.append(_costeer("shaper", "--side", "robot", "--lcm", urls[0], "--listen",
                                  f"{LOCAL}:{pr}", "--peer", f"{a[0]}:{a[1]}", "--quiet",
                                  *extra, *_trace_arg(traces, "robot"), **quiet))
            procs.append(_costeer("shaper", "--side", "station", "--lcm", urls[1], "--listen",
                                  f"{LOCAL}:{ps}", "--peer", f"{b[0]}:{b[1]}", "--quiet",
                                  *extra, *_trace_arg(traces, "station"), **quiet))
            procs.append(_costeer("robot", "--lcm", urls[0], "--once", "--wait",
                                  str(timeout_s), **quiet))
            station = _costeer("station", "--lcm", urls[1], "--stop-at", str(stop_at_s),
                               "--timeout", str(timeout_s), "--quiet", "--level", level,
                               "--seed", str(seed), stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True)
            procs.append(station)
            cam = threading.Thread(target=_camera, args=(urls[0], camera_hz, stop), daemon=True)
            cam.start()
            gaps: list[float] = []
            threading.Thread(target=_state_gaps, args=(urls[0], stop, gaps), daemon=True).start()
            at_station: list[float] = []
            threading.Thread(target=_state_gaps, args=(urls[1], stop, [], at_station),
                             daemon=True).start()
            last = None
            while station.poll() is None:
                time.sleep(1.0)
                c = emu.counters()["a_to_b"]
                now, wire = time.monotonic(), c.delivered_bytes + 28 * c.delivered
                if last is not None:
                    per_second.append((wire - last[1]) * 8.0 / (now - last[0]))
                last = (now, wire)
            out = station.stdout.read() if station.stdout else ""
        finally:
            stop.set()
            end_processes(*procs)
        counters = emu.counters()
    try:
        report = json.loads(out.strip().splitlines()[-1])
    except (IndexError, ValueError):
        report = {"success": False, "reason": "the station printed no report"}
    up = counters["a_to_b"]
    return {"success": bool(report.get("success")), "task_time_s": report.get("task_time_s"),
            # the largest 1 s of wire bytes leaving the bottleneck (exact, sliding window)
            "link_bps_max": up.max_window_bytes * 8.0 / WINDOW_S,
            # the same counted when the relay handed packets on, in ~1 s samples
            "link_bps_max_sampled": max(per_second) if per_second else None,
            "link_bps_mean": sum(per_second) / len(per_second) if per_second else None,
            "state_rate_hz": report.get("state_rate_hz"),
            "state_latency_p99_s": report.get("state_latency_p99_s"),
            # the same on the station's network, read by this process (not the station's)
            "state_latency_p99_network_s": summary(at_station)["p99"] if at_station else None,
            "stop_latency_s": (report.get("stop_latency_s") or [None])[0],
            "stop_ack_s": (report.get("stop_ack_s") or [None])[0],
            "router_queue_drops": up.queue_drops,
            "emulator_priority_raised": emulator_raised,
            # the robot side's longest silence on ROBOT_STATE (it publishes at 20 Hz)
            "robot_state_max_gap_s": max(gaps) if gaps else None,
            "router_queue_max_bytes": {k: c.max_queue_bytes for k, c in counters.items()},
            "holds": report.get("holds"),
            "reason": report.get("reason", ""),
            **({"state_latency_breakdown": _breakdown(traces["robot"], traces["station"])}
               if traces else {})}


def _trace_arg(traces: dict[str, str], side: str) -> list[str]:
    return ["--trace", traces[side]] if side in traces else []


def _cell(runs: list[dict[str, Any]]) -> dict[str, Any]:
    def vals(key: str) -> list[float]:
        return [r[key] for r in runs if r[key] is not None]

    def p99(key: str) -> float | None:
        v = vals(key)
        return summary(v)["p99"] if v else None

    return {"runs": len(runs), "success_rate": sum(r["success"] for r in runs) / len(runs),
            "task_time_s": summary(vals("task_time_s"))["median"] if vals("task_time_s")
            else None,
            "link_bps_max": max(vals("link_bps_max")) if vals("link_bps_max") else None,
            "link_bps_max_sampled": max(vals("link_bps_max_sampled"))
            if vals("link_bps_max_sampled") else None,
            "link_bps_mean": summary(vals("link_bps_mean"))["mean"] if vals("link_bps_mean")
            else None,
            "state_rate_hz": min(vals("state_rate_hz")) if vals("state_rate_hz") else None,
            "state_latency_p99_s": max(vals("state_latency_p99_s"))
            if vals("state_latency_p99_s") else None,
            "stop_latency_p99_s": p99("stop_latency_s"),
            "stop_latency_max_s": max(vals("stop_latency_s")) if vals("stop_latency_s")
            else None,
            "state_latency_p99_network_s": max(vals("state_latency_p99_network_s"))
            if vals("state_latency_p99_network_s") else None,
            "robot_state_max_gap_s": max(vals("robot_state_max_gap_s"))
            if vals("robot_state_max_gap_s") else None,
            "router_queue_drops": sum(vals("router_queue_drops")), "details": runs}


@click.command(name="link")
@click.option("--runs", type=int, default=1, show_default=True,
              help="Runs per band and mode (each is one real-time demo 1, about a minute).")
@click.option("--band", "bands", multiple=True,
              help="Only these bands (1mbps-50ms, 100kbps-500ms); default both.")
@click.option("--stop-at", "stop_at_s", type=float, default=8.0, show_default=True,
              help="The station presses Stop this long after the start [s].")
@click.option("--camera-hz", type=float, default=2.0, show_default=True,
              help="Camera images (16 kB) per second on the robot side.")
@click.option("--timeout", "timeout_s", type=float, default=240.0, show_default=True,
              help="Give a run up after this long [s].")
@click.option("--mode", "modes_", multiple=True, type=click.Choice(sorted(MODES)),
              help="Only these modes (shared runs on the 1mbps-50ms band only); default both.")
@click.option("--trace", "trace_dir", type=click.Path(file_okay=False), default=None,
              help="Keep each shaper's message trace here and report where a robot state's "
                   "latency goes (state_latency_breakdown per run).")
@click.option("--json", "json_out", type=click.Path(dir_okay=False), default=None,
              help="Write the results here.")
def command(runs: int, bands: tuple[str, ...], stop_at_s: float, camera_hz: float,
            timeout_s: float, modes_: tuple[str, ...], trace_dir: str | None,
            json_out: str | None) -> int:
    """Demo 1 through the two processes over the emulated link, shaped and unshaped."""
    from rich.progress import Progress

    from costeer.comms.link import DRC_BANDS
    from costeer.errors import InputError, format_choices

    for b in bands:
        if b not in DRC_BANDS:
            raise InputError(f"--band: unknown band {b!r}; " + format_choices(b, DRC_BANDS,
                                                                              "bands"))
    chosen = {k: v for k, v in DRC_BANDS.items() if not bands or k in bands}
    levels = [m for m in MODES if not modes_ or m in modes_]
    port = 24000 + (os.getpid() % 300) * 10
    results: list[dict[str, Any]] = []
    with Progress(transient=True) as progress:
        cells = [(n, m) for n in chosen for m in levels if _runs_on(m, n)]
        task = progress.add_task("demo 1 over the link", total=len(cells) * 2 * runs)
        for name, band in chosen.items():
            modes: dict[str, Any] = {}
            for level in [m for n, m in cells if n == name]:
                modes[level] = {}
                for shaped in (True, False):
                    cell = []
                    for i in range(runs):
                        cell.append(_run(band, shaped, port, stop_at_s, camera_hz, timeout_s,
                                         level, seed=i, trace_dir=trace_dir))
                        port += 2
                        progress.advance(task)
                    modes[level]["shaped" if shaped else "unshaped"] = _cell(cell)
            results.append({"name": name, "rate_bps": band["rate_bps"],
                            "delay_s": band["delay_s"], "modes": modes})
    keys = ["success_rate", "task_time_s", "link_bps_max", "link_bps_max_sampled",
            "link_bps_mean", "state_rate_hz", "state_latency_p99_s", "stop_latency_p99_s",
            "stop_latency_max_s", "state_latency_p99_network_s", "robot_state_max_gap_s",
            "router_queue_drops"]
    print_table(["band", "mode", "bridge", *keys],
                [[b["name"], lv, m, *[b["modes"][lv][m][k] for k in keys]]
                 for b in results for lv in b["modes"] for m in ("shaped", "unshaped")],
                "demo 1 over the emulated link")
    write_json(json_out, {"bands": results, "runs": runs, "camera_hz": camera_hz,
                          "stop_at_s": stop_at_s})
    return 0
