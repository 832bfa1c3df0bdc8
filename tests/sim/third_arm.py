"""A third arm that the library does not ship: a UR5 (example-robot-data) with a parallel
gripper described in its spec, written to a temporary folder with the demo worlds on it.

The gripper follows the kitchen library's hand convention (palm +Z approaches, the fingers
close along Y, the grasp centre 0.105 m along Z), so the Panda demos' set frames serve as they
are: only the robot, the hand link and the fingertip link change.
"""

from __future__ import annotations

from pathlib import Path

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


def write_ur5(folder: Path) -> dict[str, Path]:
    """``folder/ur5.yaml`` and ``demo1-3.yaml`` whose ``robot:`` is ``ur5.yaml`` (relative)."""
    (folder / "ur5.yaml").write_text(UR5_SPEC)
    out = {"spec": folder / "ur5.yaml"}
    for n in (1, 2, 3):
        text = (library_dir() / "kitchen" / f"demo{n}.yaml").read_text()
        for old, new in (("robot: panda_wheelchair", "robot: ur5.yaml"),
                         ("{link: panda_hand}", "{link: gripper_palm}"),
                         ("link: panda_hand,", "link: gripper_palm,")):
            assert old in text
            text = text.replace(old, new)
        out[f"demo{n}"] = folder / f"demo{n}.yaml"
        out[f"demo{n}"].write_text(text)
    return out
