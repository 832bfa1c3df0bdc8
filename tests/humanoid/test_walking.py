"""Walking: the pendulum plan, swing paths, the gait, and the G1 walking in MuJoCo."""

from __future__ import annotations

import json

import numpy as np
import pytest

from costeer.cli import main
from costeer.humanoid import G1, terrain
from costeer.humanoid.footsteps import FootPose, FootstepPlanner, FootstepProblem, Stance
from costeer.humanoid.walking import GaitOptions, SwingPath, plan_gait, zmp_preview


def test_preview_control_tracks_the_zmp_and_comes_to_rest() -> None:
    dt = 0.01
    ref = np.zeros((500, 2))
    ref[100:, 0] = 0.2
    ref[100:250, 1] = 0.1
    plan = zmp_preview(ref, dt, 0.64, np.zeros(2))
    # the pendulum's ZMP follows the reference away from its jumps, the CoM ends over it
    assert np.abs(plan.zmp_m[180:240] - ref[180:240]).max() < 0.01
    assert np.allclose(plan.com_m[-1], ref[-1], atol=2e-3)
    assert np.abs(plan.com_vel_m_s[-1]).max() < 1e-2
    # and it moves ahead of a change (preview): the CoM starts moving before t = 1 s
    assert plan.com_m[95, 0] > 0.005


def test_swing_path_lifts_clears_and_lands() -> None:
    start = FootPose("left", 0.0, 0.1, 0.0, 0.0)
    end = FootPose("left", 0.3, 0.12, 0.1, 0.2)
    path = SwingPath("left", start, end, 0.06, 0.7)
    p0, v0, _, _ = path.at(0.0)
    p1, v1, _, yaw = path.at(1.0)
    assert np.allclose(p0, [0, 0.1, 0]) and np.allclose(p1, [0.3, 0.12, 0.1])
    assert np.allclose(v0, 0) and np.allclose(v1, 0) and yaw == pytest.approx(0.2)
    zs = [path.at(s)[0][2] for s in np.linspace(0, 1, 101)]
    assert max(zs) == pytest.approx(0.16, abs=1e-6)
    # while the sole is still below the step's top it has barely moved forward
    for s in np.linspace(0, 1, 101):
        p = path.at(s)[0]
        if p[0] > 0.02 and s < 0.5:
            assert p[2] > 0.1
    # velocity is the derivative of position
    s, ds = 0.4, 1e-5
    numeric = (path.at(s + ds)[0] - path.at(s - ds)[0]) / (2 * ds * 0.7)
    assert np.allclose(numeric, path.at(s)[1], atol=1e-4)


def test_gait_phases_alternate_and_the_zmp_stays_under_the_stance_foot() -> None:
    ground = terrain("flat")
    start = Stance.at(0.0, 0.0, 0.0, G1.stance_width_m)
    plan = FootstepPlanner().plan(FootstepProblem(ground, start,
                                                  Stance.at(0.6, 0.0, 0.0, G1.stance_width_m)))
    options = GaitOptions()
    gait = plan_gait(plan, np.zeros(2), options)
    singles = [p for p in gait.phases if p.swing is not None]
    assert [p.swing.foot for p in singles] == [s.foot for s in plan.steps]
    for phase in singles:
        assert phase.stance == (("right",) if phase.swing.foot == "left" else ("left",))
        mid = round(0.5 * (phase.t0_s + phase.t1_s) / options.dt_s)
        ref = gait.com.zmp_ref_m[mid]
        foothold = gait.reference(0.5 * (phase.t0_s + phase.t1_s)).feet[phase.stance[0]]
        assert np.linalg.norm(ref - foothold.xy) < 0.06


def _walk(name: str, x: float, y: float = 0.0, yaw: float = 0.0):
    from costeer.humanoid.walking import Walker

    ground = terrain(name)
    walker = Walker(ground)
    goal = Stance.at(x, y, yaw, G1.stance_width_m, z_m=ground.height_at(np.array([x, y])))
    plan = FootstepPlanner().plan(FootstepProblem(ground, walker.stance(), goal))
    assert plan.reached
    return plan, walker.walk(plan)


@pytest.mark.slow  # about 5 s of simulation at 500 Hz with a QP per tick
def test_a_short_flat_walk_does_not_fall() -> None:
    plan, result = _walk("flat", 0.35)
    assert plan.n_steps >= 2
    assert not result.fell, result.reason
    assert result.qp_failures == 0
    assert len(result.landing_errors_m) == plan.n_steps
    assert max(result.landing_errors_m) < 0.02
    assert result.final_error_m < 0.02


def test_a_shove_is_reported_as_a_fall() -> None:
    from costeer.humanoid.walking import Walker

    ground = terrain("flat")
    walker = Walker(ground)
    start = walker.stance()
    plan = FootstepPlanner().plan(FootstepProblem(ground, start, start))
    walker.data.qvel[1] = 2.5  # a hard sideways shove of the pelvis
    result = walker.walk(plan, GaitOptions(first_shift_s=0.2, final_rest_s=1.5))
    assert result.fell and result.reason
    assert result.duration_s < 1.7


def test_costeer_walk_plan_only_json_and_exit_codes(capsys) -> None:
    code = main(["walk", "--terrain", "step", "--goal", "1.4", "0", "0", "--plan-only", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    assert data["reached"] and data["n_steps"] == len(data["steps"]) and "walk" not in data
    assert data["steps"][-1]["patch"] == "step"
    code = main(["walk", "--goal", "3", "0", "0", "--plan-only", "--max-steps", "2"])
    _, err = capsys.readouterr()
    assert code == 3 and "no plan of at most 2 steps" in err
    code = main(["walk", "--goal", "40", "0", "0"])
    _, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1 and "off the terrain" in err
