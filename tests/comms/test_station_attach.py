"""A station's session started while the robot side executes (the operator's machine restarted
mid-task) attaches to the running SCT: real processes launched under supervisord (link, both
shapers, ``costeer robot``, a recorder) and a ``costeer station``; the first station is
killed mid-task, then
:class:`~costeer.ui.remote_session.RemoteSession` (what ``costeer station --ui`` serves) is
started and its view is checked: the robot's plan and SCT, the state it holds in and why,
the robot held until the operator's Resume, and the run followed to its end.
(``tests/ui/test_browser_station_restart.py`` does the same with the ``--ui`` process.)"""

from __future__ import annotations

import json
import signal
from pathlib import Path

import numpy as np
import pytest

from costeer.errors import InputError

from .conftest import _PORTS
from .rig import Watch, launched
from .test_remote_station import _until


@pytest.mark.slow
def test_a_restarted_station_session_shows_the_held_sct_and_follows_it_to_the_end(
        kitchen: Path, cats_dir: Path, tmp_path) -> None:
    with launched(tmp_path, next(_PORTS) + 200) as rig:
        _attach(rig, kitchen, cats_dir)
    records = [json.loads(line) for line in (rig.logs / "robot.jsonl").read_text().splitlines()]
    assert records[-1]["event"] == "finished" and records[-1]["success"]


def _attach(rig, kitchen: Path, cats_dir: Path) -> None:
    from costeer.pipeline import load_inputs
    from costeer.ui.remote_session import RemoteSession

    url = rig.station_url  # the station's network: everything crosses the shapers and link
    first, _err = rig.station("--quiet", "--timeout", "200", name="first")
    watch = Watch(url)
    session = None
    try:
        assert watch.until(lambda: watch.running_at(1), 120), "the task never started"
        first.send_signal(signal.SIGKILL)  # the operator's machine dies mid-task
        first.wait()
        assert watch.until(lambda: watch.holding("heartbeat_lost"), 10), \
            "the robot did not hold when the station went silent"
        held_at = watch.status.state_index
        moved: list[str] = []  # every robot state not holding, until the operator's resume
        watch.bus.on("ROBOT_STATE", lambda m: moved.append(m.hold_reason)
                     if not m.holding else None)

        world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
        session = RemoteSession(world, library, url, check_motions=False)
        _until(lambda: (watch.bus.poll(0.0), session.running)[1],
               "the restarted station attaches to the executing SCT", 30)
        view = session.view()
        assert view.running and len(view.rows) == 12  # the robot's SCT, not a plan of its own
        assert view.plan_status.startswith("executing (and (not (enclosed lab_microwave))")
        assert view.current == held_at and view.state is not None
        assert view.state.index == held_at
        assert view.remote is not None and view.remote.approved
        assert f"holding · state {held_at + 1}/12" in view.remote.robot
        assert "HOLDING (heartbeat_lost)" in view.remote.robot
        assert any("attached to the robot's executing plan" in m for m in view.messages)
        with pytest.raises(InputError, match="already executing"):
            session.execute()  # the attached SCT is the one running: nothing else is sent
        watch.until(lambda: False, 2.0)  # the robot held meanwhile, and holds on
        assert not moved and watch.status.state_index == held_at and \
            watch.holding("heartbeat_lost")

        session.command("resume")  # the operator's Resume
        _until(lambda: (watch.bus.poll(0.0), (session.current_index() or -1) > held_at)[1],
               "the robot goes on, and the station shows it", 60)
        _until(lambda: (watch.bus.poll(0.0), not session.running)[1], "the run ends", 120)
        assert any("robot: done, the goal reached" in m for m in session.messages)
        assert "(grasped red_mug edan_arm)" in session.view().facts
        assert watch.status.phase == "done"
        # the 3-D view: the mug, grasped after the attach, lifted in the hand (by 6 cm)
        with session.sim_lock:
            p_mug = session.sim.body_pose("red_mug").translation_m
            p_hand = session.sim.frame_pose(session.relay.info.hand_frame).translation_m
        assert p_mug[2] > world.instance("red_mug").pose.translation_m[2] + 0.03
        assert np.linalg.norm(p_mug - p_hand) < 0.2
    finally:
        if session is not None:
            session.close()
        first.kill()
        first.wait()
