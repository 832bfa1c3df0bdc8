# The cupboard demo: a cupboard on the kitchen table, its door shut; the mug on the table.
# Goal: the mug on the cupboard's shelf. Open the door by its handle (swing it about the
# hinge), take the mug, put it on the shelf.
#
# Frames (docs/conventions.md): world origin on the floor under the wheelchair, +X ahead of
# the user, +Z up. Hand frames (panda_hand): Z is the hand's approach direction, X points
# down. Cupboard frame (library/objects/cupboard.yaml): origin at the bottom centre, +X out
# of the door (towards the user, so its yaw is pi); the hinge on the user's left, away from
# the arm, so the open door stands clear of the way in. Set frames are in their instance's
# frame unless they name a link.
description: "Cupboard: the mug on the table, the door shut -> the mug on the shelf"

classes:
  _object: null
  _manipulator: _object
  _surface: _object
  _table: _surface
  _cupboard: _surface
  _container: _object
  _mug: _container

instances:
  edan_arm:
    class: _manipulator
    robot: panda_wheelchair
    pose: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
    frames:
      hand: {link: panda_hand}

  lab_table:
    class: _table
    pose: {xyz: [0.80, 0.0, 0.0], rpy: [0, 0, 0]}
    properties: {height: 0.72, depth: 0.60, width: 1.20}

  cupboard:
    class: _cupboard
    pose: {xyz: [0.88, -0.05, 0.72], rpy: [0, 0, 3.1416]}
    properties: {width: 0.36, depth: 0.32, height: 0.45, shelf_height: 0.17,
                 handle_height: 0.25, catch_torque: 0.5}
    sets:
      open:
        edan_arm:
          # The vertical bar (0.213 m out, 0.14 m towards the free edge, 0.25 m up) pinched
          # from the front, hand X down; the bar 0.102 m along hand Z, on the finger pads.
          open_hand: {fingers: [0.04, 0.04]}
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [0.39, 0.14, 0.25], rpy: [0, 1.5708, 3.1416]}
          grasp: {xyz: [0.315, 0.14, 0.25], rpy: [0, 1.5708, 3.1416]}
          # A frame fixed to the hand that lies on the hinge axis while the hand holds the
          # handle (the hinge is 0.32 m along hand Y and 0.137 m along hand Z from the hand's
          # origin at the grasp): turning it about the hinge swings the hand along the
          # handle's arc.
          on_hinge: {link: panda_hand, xyz: [0, 0.32, 0.137]}
      place:
        edan_arm:
          # The mug's centre 3 cm right of the middle of the shelf, 8 mm above it.
          pre_place: {xyz: [0.36, 0.03, 0.228], rpy: [0, 1.5708, 3.1416]}
          place: {xyz: [0.099, 0.03, 0.228], rpy: [0, 1.5708, 3.1416]}
          open_hand: {fingers: [0.04, 0.04]}

  red_mug:
    class: _mug
    pose: {xyz: [0.62, -0.40, 0.72], rpy: [0, 0, 0]}
    properties: {radius: 0.035, height: 0.10, mass: 0.25}
    sets:
      grasp:
        edan_arm:
          open_hand: {fingers: [0.04, 0.04]}
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [-0.20, 0.0, 0.05], rpy: [0, 1.5708, 0]}
          grasp: {xyz: [-0.099, 0.0, 0.05], rpy: [0, 1.5708, 0]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}

init:
  - (free edan_arm)
  - (on red_mug lab_table)

goal: (on red_mug cupboard)
