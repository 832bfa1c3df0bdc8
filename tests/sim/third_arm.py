"""A third arm that the library does not ship: a UR5 (example-robot-data) with a parallel
gripper described in its spec, written to a temporary folder with the demo worlds on it.

The gripper follows the kitchen library's hand convention (palm +Z approaches, the fingers
close along Y, the grasp centre 0.105 m along Z), so the Panda demos' set frames serve as they
are: only the robot, the hand link and the fingertip link change. But for demo 2's mug and
table: the Panda's grasp there comes into the microwave 15 deg from above (its link 5 met
the table top), and the UR5's world keeps a level grasp of its own, as the Jaco's does
(library/kitchen/jaco/demo2.yaml): the world's own sets, the data a user writes for a new
arm (docs/robot-format.md, "A new arm's own grasps").
"""

from __future__ import annotations

from pathlib import Path

import yaml

from costeer.resources import library_dir

UR5_SPEC = """\
name: ur5_wheelchair
description: "UR5 with a parallel gripper given in this spec, on the wheelchair's column"
urdf: {example_robot_data: ur_description/urdf/ur5_robot.urdf}
arm:
  base_link: base_link
  joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint,
           wrist_2_joint, wrist_3_joint]
  # Palm 0.45 m ahead of the seat at 0.95 m, pointing forward, elbow up beside the user.
  home_rad: [-2.07, -1.51, -1.85, 3.35, -0.50, -1.56]
  kp: [1500, 1500, 1200, 400, 400, 200]
  kv: [60, 60, 45, 12, 12, 6]
hand:
  link: gripper_palm
  tool_frame: {xyz: [0, 0, 0.105]}
gripper:
  kind: parallel
  attach_link: tool0
  palm: {size: [0.06, 0.16, 0.065], mass: 0.6}
  finger: {size: [0.02, 0.012, 0.05], z: 0.09, mass: 0.03}
  stroke_m: 0.04
  force_n: 70
mount: {base: wheelchair, xyz: [0.10, -0.36, 0.62]}
workspace: {lower_m: [0.30, -0.9, 0.45], upper_m: [1.3, 0.9, 1.6]}
"""


# The UR5's demo-2 sets: the mug taken with the hand level (the Jaco's frames, the UR5's finger
# values), and the table's places with the hand as it pulled the mug out. They replace the
# sets of these instances in the Panda's demo2.yaml, as a user's world file for a new arm does.
UR5_DEMO2_SETS = """\
red_mug:
  grasp:
    edan_arm:
      open_hand: {fingers: [0.04, 0.04]}
      closed_hand: {fingers: [0.0, 0.0]}
      pre_grasp: {xyz: [-0.20, 0.0, 0.05], rpy: [0, 1.5708, 0]}
      grasp: {xyz: [-0.099, 0.0, 0.05], rpy: [0, 1.5708, 0]}
      lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
      alternatives: [grasp_by_handle, grasp_by_handle_left, grasp_by_handle_right]
  grasp_by_handle:
    edan_arm:
      open_hand: {fingers: [0.04, 0.04]}
      closed_hand: {fingers: [0.0, 0.0]}
      pre_grasp: {xyz: [0.272, 0.0, 0.05], rpy: [0, 1.5708, 3.1416]}
      grasp: {xyz: [0.172, 0.0, 0.05], rpy: [0, 1.5708, 3.1416]}
      lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
  grasp_by_handle_left:
    edan_arm:
      open_hand: {fingers: [0.04, 0.04]}
      closed_hand: {fingers: [0.0, 0.0]}
      pre_grasp: {xyz: [0.2441, 0.1040, 0.05], rpy: [0, 1.5708, 3.6652]}
      grasp: {xyz: [0.1575, 0.0540, 0.05], rpy: [0, 1.5708, 3.6652]}
      lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
  grasp_by_handle_right:
    edan_arm:
      open_hand: {fingers: [0.04, 0.04]}
      closed_hand: {fingers: [0.0, 0.0]}
      pre_grasp: {xyz: [0.2441, -0.1040, 0.05], rpy: [0, 1.5708, 2.6180]}
      grasp: {xyz: [0.1575, -0.0540, 0.05], rpy: [0, 1.5708, 2.6180]}
      lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
lab_table:
  place:
    edan_arm:
      pre_place: {xyz: [-0.375, 0.11, 0.87], rpy: [0, 1.5708, 0]}
      place: {xyz: [-0.375, 0.11, 0.765], rpy: [0, 1.5708, 0]}
      open_hand: {fingers: [0.04, 0.04]}
      touch_force: 2.0
      alternatives: [place_beside_microwave]
  place_beside_microwave:
    edan_arm:
      pre_place: {xyz: [0.199, 0.38, 0.15], rpy: [0, 1.5708, 3.1416], relative_to: lab_microwave}
      place: {xyz: [0.199, 0.38, 0.045], rpy: [0, 1.5708, 3.1416], relative_to: lab_microwave}
      open_hand: {fingers: [0.04, 0.04]}
      touch_force: 2.0
"""


def write_ur5(folder: Path) -> dict[str, Path]:
    """``folder/ur5.yaml`` and ``demo1-3.yaml`` whose ``robot:`` is ``ur5.yaml`` (relative);
    demo 2's mug and table take the UR5's own sets (``UR5_DEMO2_SETS``)."""
    (folder / "ur5.yaml").write_text(UR5_SPEC)
    out = {"spec": folder / "ur5.yaml"}
    for n in (1, 2, 3):
        text = (library_dir() / "kitchen" / f"demo{n}.yaml").read_text()
        for old, new in (("robot: panda_wheelchair", "robot: ur5.yaml"),
                         ("{link: panda_hand}", "{link: gripper_palm}"),
                         ("link: panda_hand,", "link: gripper_palm,")):
            assert old in text
            text = text.replace(old, new)
        if n == 2:
            world = yaml.safe_load(text)
            for name, sets in yaml.safe_load(UR5_DEMO2_SETS).items():
                # the UR5's own sets, named as the Panda's (which may have more spots)
                assert set(sets) <= set(world["instances"][name]["sets"])
                world["instances"][name]["sets"] = sets
            text = yaml.safe_dump(world, sort_keys=False)
        out[f"demo{n}"] = folder / f"demo{n}.yaml"
        out[f"demo{n}"].write_text(text)
    return out
