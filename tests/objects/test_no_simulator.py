"""Motion without the simulator: the check plans with ``costeer.sim`` and MuJoCo unimportable,
and a world whose placed object has no template stops ``plan`` and ``run`` with exit 2."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
KITCHEN = ROOT / "library" / "kitchen"

BLOCKER = """
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] == "mujoco" or name == "costeer.sim" or \\
                name.startswith("costeer.sim."):
            raise ImportError(f"blocked for this test: {name}")
        return None
sys.meta_path.insert(0, Block())
"""


def _python(code: str, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    return subprocess.run([sys.executable, "-c", BLOCKER + code, *args], capture_output=True,
                          text=True, env=env, timeout=300)


def test_the_check_plans_every_state_without_the_simulator() -> None:
    proc = _python("from costeer.cli import main; sys.exit(main(sys.argv[1:]))", "plan",
                   "--world", str(KITCHEN / "demo1.yaml"), "--check")
    assert proc.returncode == 0, proc.stderr
    assert "check: feasible (16 states" in proc.stdout
    assert "blocked" not in proc.stderr


def test_the_scene_comes_from_templates_and_measurements_only() -> None:
    code = """
from costeer.geometry import Pose
from costeer.motion.scene import live_shapes, scene_shapes
from costeer.objects import object_models
from costeer.objects.state import ObjectState
from costeer.world import load_world
world = load_world(sys.argv[1])
static, free = scene_shapes(world)
names = sorted(o.name for o in static)
assert "lab_microwave/door_panel" not in names and "lab_microwave/bottom" in names, names
assert sorted(free) == ["red_mug"], free
models = object_models(world)

class Measured:  # what a real robot's perception and encoders would report
    def object_models(self):
        return models
    def object_states(self):
        return {n: ObjectState(world.instances[n].pose, {"door_hinge": 0.5, "button_slide": 0.0},
                               {"door_hinge": 1.0}) for n in models}

live = live_shapes(Measured())
door = [o for o in live.moving["lab_microwave"] if o.name.startswith("lab_microwave/door_panel")]
assert len(door) > 3, [o.name for o in door]  # swinging: copies to its open stop
print("ok", len(static), len(door))
"""
    proc = _python(code, str(KITCHEN / "demo1.yaml"))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("ok ")


def test_a_placed_object_without_template_stops_plan_and_run_with_exit_2(tmp_path) -> None:
    text = (KITCHEN / "demo3.yaml").read_text()
    text = text.replace("classes:\n", "classes:\n  _toaster: _object\n", 1)
    text = text.replace("instances:\n", "instances:\n  toaster:\n    class: _toaster\n"
                        "    pose: {xyz: [0.8, 0.3, 0.72]}\n", 1)
    world = tmp_path / "toaster.yaml"
    world.write_text(text)
    line = text.splitlines().index("  toaster:") + 1
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    for command in (["plan"], ["plan", "--check"], ["run", "--autonomy", "auto"]):
        proc = subprocess.run([sys.executable, "-m", "costeer", *command, "--world", str(world)],
                              capture_output=True, text=True, env=env, timeout=300)
        assert proc.returncode == 2, (command, proc.stderr)
        err = proc.stderr.strip()
        assert len(err.splitlines()) == 1 and "Traceback" not in err
        assert f"{world}:{line}: instance 'toaster' of class '_toaster'" in err
        assert "valid templates: _bottle, _microwave, _mug, _table" in err
