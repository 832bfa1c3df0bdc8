# The Unitree G1 humanoid (29 DoF, 33 kg) from example-robot-data, standing on its own feet.
# Format: docs/robot-format.md (a humanoid: floating_base, feet, hands). Values are the
# robot's, never tuned per scene; costeer.humanoid compiles this file for MuJoCo and Drake.
name: g1
description: "Unitree G1, 29 DoF (no fingers), a free-floating pelvis and two soled feet"

urdf: {example_robot_data: g1_description/urdf/g1_29dof_rev_1_0.urdf}

floating_base:
  link: pelvis                 # a free joint in MuJoCo, a free body in Drake

feet:
  left: left_ankle_roll_link   # the foot frames are the ankle-roll joints
  right: right_ankle_roll_link
  # The sole in the foot frame: the URDF's four contact spheres' corners [m],
  # counter-clockwise, and the sole plane 0.035 m below the ankle. MuJoCo gets one box
  # through them; the walking controller puts the contact forces at these corners.
  sole:
    corners_m: [[-0.05, -0.03], [0.125, -0.03], [0.125, 0.03], [-0.05, 0.03]]
    depth_m: 0.035
  stance_width_m: 0.24         # nominal side-to-side distance of the foot frames [m]

hands:
  # No fingers on this model: the palm point 0.1 m along the wrist-yaw link's X is what a
  # reach puts on its target.
  left: {link: left_wrist_yaw_link, palm_point_m: [0.1, 0.0, 0.0]}
  right: {link: right_wrist_yaw_link, palm_point_m: [0.1, 0.0, 0.0]}

# The standing posture [rad] (every other joint 0): knees bent, soles flat, arms clear.
standing_rad:
  left_hip_pitch_joint: -0.35
  left_knee_joint: 0.7
  left_ankle_pitch_joint: -0.35
  right_hip_pitch_joint: -0.35
  right_knee_joint: 0.7
  right_ankle_pitch_joint: -0.35
  left_shoulder_roll_joint: 0.2
  right_shoulder_roll_joint: -0.2
  left_elbow_joint: 0.6
  right_elbow_joint: 0.6

joints: {armature: 0.01, damping: 0.1}   # MuJoCo [kg m^2], [N m s/rad] per joint
