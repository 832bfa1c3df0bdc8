# The humanoid kitchen: the G1 stands 2.2 m from a kitchen table with a mug on it; goal: a
# hand at the mug. Fast Downward plans walk to the table (its stance_front frame, from the
# table template), then reach the mug with the right hand (standing whole-body reach).
# The G1 model has no fingers: the task ends with the palm at the mug, not a grasp.
#
# Frames (docs/conventions.md): world origin on the floor under the robot's pelvis at the
# start, +X ahead of the robot, +Z up. The mug's reach frames are in the mug's frame (origin
# at the bottom centre): the palm point (g1.frames.right_palm) goes to them.
description: "Humanoid kitchen: walk to the table, right palm to the mug -> (hand_at red_mug g1)"

classes:
  _object: null
  _humanoid: _object
  _surface: _object
  _table: _surface
  _container: _object
  _mug: _container

instances:
  g1:
    class: _humanoid
    robot: g1                   # library/robots/g1.yaml (a humanoid spec)
    pose: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
    frames:
      right_palm: {link: right_wrist_yaw_link, xyz: [0.1, 0, 0]}
      left_palm: {link: left_wrist_yaw_link, xyz: [0.1, 0, 0]}

  kitchen_table:
    class: _table
    # Front edge 1.9 m ahead: the stance frame (0.3 m before the edge) is at x = 1.6 m.
    pose: {xyz: [2.2, 0.0, 0.0], rpy: [0, 0, 0]}
    properties: {height: 0.75, depth: 0.60, width: 1.20}

  red_mug:
    class: _mug
    # 0.15 m in from the front edge, right of the robot's path: in reach of the right hand
    # from the stance.
    pose: {xyz: [2.05, -0.15, 0.75], rpy: [0, 0, 0]}
    properties: {radius: 0.035, height: 0.10, mass: 0.25}
    sets:
      reach:
        g1:
          # The palm comes from above and behind, then stops 5 cm short of the mug's axis at
          # its mid-height (the mug's side, 1.5 cm off its wall).
          pre_reach: {xyz: [-0.12, 0.0, 0.15], rpy: [0, 0, 0]}
          at_mug: {xyz: [-0.05, 0.0, 0.05], rpy: [0, 0, 0]}

init:
  - (hands_free g1)
  - (on red_mug kitchen_table)

goal: (hand_at red_mug g1)
