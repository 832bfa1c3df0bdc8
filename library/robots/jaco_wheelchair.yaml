# Kinova Jaco2 (j2s6s200: 6 joints, spherical wrist, 2 fingers) on the right of a wheelchair,
# as it is sold for wheelchair users (Kinova's assistive arm). Format: docs/robot-format.md.
name: jaco_wheelchair
description: "Kinova Jaco2 j2s6s200 with its two-finger hand, mounted on the wheelchair's right column"

urdf: {example_robot_data: kinova_description/robots/kinova.urdf}

arm:
  base_link: base
  joints: [j2s6s200_joint_1, j2s6s200_joint_2, j2s6s200_joint_3, j2s6s200_joint_4,
           j2s6s200_joint_5, j2s6s200_joint_6]
  # Hand 0.5 m ahead of the seat at 1.0 m, pointing forward (end-effector axes along the
  # world's), elbow up beside the user's right shoulder: clear of the wheelchair, the
  # user and the table edge, inside the workspace box.
  home_rad: [-2.63, 3.52, 0.86, -1.12, 1.81, 0.44]
  kp: [600, 800, 600, 150, 150, 150]
  kv: [30, 40, 30, 6, 6, 6]

hand:
  # The end-effector frame sits between the fingertips: +X is the approach direction (from
  # the wrist towards the fingertips), the fingers close along Y, Z is normal to the plane in
  # which the fingers curl. docs/robot-format.md draws it.
  link: j2s6s200_end_effector
  wrist_link: j2s6s200_link_6  # the fingers hang from link 6: the F/T sensor sits there
  tool_frame: {xyz: [0.01, 0, 0], rpy: [0, 0, 0]}
  approach_axis: x
  closing_axis: y

fingers:
  joints: [j2s6s200_joint_finger_1, j2s6s200_joint_finger_2]
  coupled: false               # one motor per finger
  open: [0.0, 0.0]             # [rad] fingers spread: 12 cm between the pads
  closed: [1.3, 1.3]           # the pads meet (about 1 cm apart)
  kp: 20                       # [N m/rad]
  force: 2                     # [N m] per finger
  # example-robot-data declares the finger joints fixed; the real hand moves them.
  make_revolute: [j2s6s200_joint_finger_1, j2s6s200_joint_finger_2]
  revolute_upper_rad: 1.51

mount:
  base: wheelchair
  xyz: [0.10, -0.36, 0.62]
  rpy: [0, 0, 0]

workspace:
  lower_m: [0.30, -0.9, 0.45]
  upper_m: [1.3, 0.9, 1.6]
