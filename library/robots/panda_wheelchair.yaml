# Franka Emika Panda with its two-finger hand, on the right of a wheelchair (the EDAN set-up
# of the CATs paper, section V, with a Panda as the light-weight arm). Format:
# docs/robot-format.md. Values are the installation's, never tuned per scene.
name: panda_wheelchair
description: "Franka Emika Panda with the Franka hand, mounted on the wheelchair's right column"

urdf: {example_robot_data: panda_description/urdf/panda.urdf}

arm:
  base_link: panda_link0
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6,
           panda_joint7]
  # Hand ahead of the user's right knee at 0.95 m, pointing forward (hand Z along world +X),
  # elbow up and out, clear of the wheelchair and of the table edge.
  home_rad: [-0.49, -0.47, 1.2, -2.6, -2.21, 2.37, 0.56]
  kp: [1500, 1500, 1200, 1200, 400, 400, 200]     # position servos [N m/rad]
  kv: [60, 60, 45, 45, 12, 12, 6]                 # [N m s/rad]

hand:
  link: panda_hand             # world files' hand frames: {link: panda_hand}
  wrist_link: panda_hand       # the wrist F/T sensor sits at this link's origin
  # Fingertip centre: 0.105 m along hand Z (the pads span 0.095-0.113 m).
  tool_frame: {xyz: [0, 0, 0.105], rpy: [0, 0, 0]}
  approach_axis: z             # the hand moves along +Z towards what it grasps
  closing_axis: y              # the fingers close along hand Y

fingers:
  joints: [panda_finger_joint1, panda_finger_joint2]
  coupled: true                # one motor; the second finger mirrors the first
  open: [0.04, 0.04]           # [m] each finger 4 cm from the centre: an 8 cm opening
  closed: [0.0, 0.0]
  kp: 2000                     # [N/m]
  force: 70                    # [N] grasp force limit (the Franka hand's continuous force)

mount:
  base: wheelchair
  xyz: [0.10, -0.36, 0.62]     # top of the arm column, wheelchair frame [m]
  rpy: [0, 0, 0]

# The box the hand link's origin stays in, in the robot (wheelchair) frame [m]: ahead of the
# wheelchair (closer in, the arm folds into itself), above the seat, within the arm's reach.
workspace:
  lower_m: [0.30, -0.9, 0.45]
  upper_m: [1.3, 0.9, 1.6]
