"""A line the pose state's posture cannot follow is checked from one that can (issue 10).

The pose state before a straight line (the pre-grasp before the grasp line) ends in the IK
answer nearest the previous configuration. In demo 2's wide scene of the Panda's seed 14
that posture turns the wrist (joint 7) past its limit part way along the grasp line into the
microwave, and the check rejected the scene; other postures at the same pre-grasp follow the
whole line. :func:`seed_line_posture` seeds the pre-grasp with one (``goal_posture``, which
the check and execution's planner both seed the state's goal with), and ``check_and_repair``
checks the plan again so before it gives the grounding up.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from costeer.motion.feasibility import check_sct
from costeer.motion.shortfall import goal_posture, seed_line_posture
from costeer.pipeline import load_inputs, plan_task
from costeer.sim import sample_wide_scene

KITCHEN = Path(__file__).resolve().parents[2] / "library" / "kitchen"


@pytest.mark.slow
def test_the_pre_grasp_is_seeded_with_a_posture_that_follows_the_grasp_line():
    world, library, _ = load_inputs(KITCHEN / "demo2.yaml", KITCHEN / "cats")
    world = sample_wide_scene(world, 14).world  # the wide benchmark's Panda seed 14
    sct = plan_task(world, library).sct
    assert sct is not None
    pre, line = sct.states[8], sct.states[9]
    assert pre.operation == "reach_full_pose" and not goal_posture(pre)
    assert line.operation == "reach_position" and line.constraint.kind == "line"
    upto = replace(sct, states=sct.states[:10])  # the opening, the pre-grasp, the line
    failure = check_sct(upto, world).failure
    assert failure is not None and failure.index == 9, failure
    assert "straight path" in failure.reason
    seeded = seed_line_posture(sct, world, 9)
    assert seeded is not None and goal_posture(seeded.states[8])
    report = check_sct(replace(seeded, states=seeded.states[:10]), world)
    assert report.ok, report.failure
    # only for a line after a pose state, and only once
    assert seed_line_posture(sct, world, 8) is None
    assert seed_line_posture(seeded, world, 9) is None
