"""The committed LCM Python is what lcm-gen makes of the .lcm files, and it round-trips."""

from __future__ import annotations

import filecmp
import subprocess
import sys
from pathlib import Path

from costeer.comms import CHANNELS, decode
from costeer.comms.lcmgen import LCM_PACKAGE, LCMTYPES_DIR, generate
from costeer.comms.lcmtypes import costeer_lcm as t


def test_the_committed_python_is_what_lcm_gen_makes(tmp_path: Path) -> None:
    fresh = generate(tmp_path)
    committed = LCMTYPES_DIR / LCM_PACKAGE
    names = sorted(p.name for p in fresh.glob("*.py"))
    assert names == sorted(p.name for p in committed.glob("*.py"))
    _, mismatch, errors = filecmp.cmpfiles(fresh, committed, names, shallow=False)
    assert not mismatch and not errors, f"run python -m costeer.comms.lcmgen: {mismatch}"


def test_a_robot_state_round_trips_with_its_pose() -> None:
    msg = t.robot_state_t()
    msg.utime, msg.seq = 1_700_000_000_000_000, 7
    msg.joint_names = ["j1", "j2"]
    msg.num_joints = 2
    msg.q_rad, msg.qd_rad_s = [0.1, -0.2], [0.0, 0.5]
    msg.T_world_tool.position_m = [0.4, 0.0, 0.3]
    msg.T_world_tool.quat_wxyz = [1.0, 0.0, 0.0, 0.0]
    msg.holding, msg.hold_reason = True, "stop"
    back = decode("ROBOT_STATE", msg.encode())
    assert back.joint_names == ["j1", "j2"] and list(back.q_rad) == [0.1, -0.2]
    assert list(back.T_world_tool.position_m) == [0.4, 0.0, 0.3] and back.holding


def test_every_channel_has_a_side_and_a_decodable_type() -> None:
    for channel in CHANNELS.values():
        assert channel.source in ("robot", "station")
        assert type(decode(channel.name, channel.type().encode())) is channel.type


def test_the_message_types_do_not_import_the_bus() -> None:
    code = ("import sys, costeer.comms, costeer.comms.lcmtypes.costeer_lcm\n"
            "print('lcm' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
