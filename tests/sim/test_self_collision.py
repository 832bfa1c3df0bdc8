"""The controller steers the arm around its own links (no self-contact on a folding motion)."""

from __future__ import annotations

from costeer.geometry import Pose
from costeer.sim import Simulation, build_scene
from costeer.sim.ik_model import build_ik_model, self_collision_pairs

from .motions import HAND, go_to_frame


def _self_contacts(sim: Simulation) -> list[tuple[str, str]]:
    return [(c.body1, c.body2) for c in sim.truth.contacts()
            if c.body1.startswith("edan_arm/") and c.body2.startswith("edan_arm/")
            and "finger" not in c.body1 + c.body2]


def test_pairs_follow_the_contact_filter(demo1):
    model = build_ik_model(build_scene(demo1), "edan_arm")
    bodies = {tuple(sorted((model.geom(a).bodyid[0], model.geom(b).bodyid[0])))
              for a, b in self_collision_pairs(model)}
    names = {tuple(sorted(model.body(i).name.split("/")[-1] for i in pair)) for pair in bodies}
    assert ("panda_link2", "panda_link5") in names  # they touch in some configurations
    assert ("panda_link3", "panda_link4") not in names  # parent and child
    assert all(a != b for a, b in names)


def test_the_fold_from_the_button_to_the_mug_keeps_link5_off_link2(demo1):
    # The hand's path of demo 1's state 8 (as ``path_start_stop`` shapes it): from the button
    # pose back 0.2 m along the hand's approach axis, then to the pre-grasp pose. Without
    # self-collision avoidance link 5 ran into link 2 at 12-25 N on this fold.
    sim = Simulation(build_scene(demo1))
    go_to_frame(sim, HAND, "lab_microwave/open/edan_arm/start_button")
    here = sim.robot().frame_pose(HAND)
    back = Pose(here.rotation, here.translation_m - 0.2 * here.axis("z"))
    touching: list[tuple[str, str]] = []
    robot = sim.robot()
    for target in (back, sim.frame_pose("red_mug/grasp/edan_arm/pre_grasp")):
        robot.command_pose(HAND, target)
        for _ in range(120):
            robot.step(0.05)
            touching += _self_contacts(sim)
    assert not touching, sorted(set(touching))
    error = robot.frame_pose(HAND).distance_to(sim.frame_pose("red_mug/grasp/edan_arm/pre_grasp"))
    assert error[0] < 0.005 and error[1] < 0.05  # and it still got there
