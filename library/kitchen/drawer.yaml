# The drawer demo: a drawer unit on the kitchen table, shut; the mug on the table beside it.
# Goal: the mug in the drawer and the drawer shut. Open it by its handle, put the mug in,
# push it shut.
#
# Frames (docs/conventions.md): world origin on the floor under the wheelchair, +X ahead of
# the user, +Z up. Hand frames (panda_hand): Z is the hand's approach direction. Drawer unit
# frame (library/objects/drawer_unit.yaml): origin at the carcass's bottom centre, +X out of
# the drawer (towards the user, so its yaw is pi). Set frames are in their instance's frame.
description: "Drawer: the mug on the table, the drawer shut -> the mug in the drawer, shut"

classes:
  _object: null
  _manipulator: _object
  _surface: _object
  _table: _surface
  _drawer_unit: _surface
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

  drawers:
    class: _drawer_unit
    pose: {xyz: [0.90, -0.10, 0.72], rpy: [0, 0, 3.1416]}
    properties: {width: 0.40, depth: 0.36, height: 0.16, plinth: 0.08, travel: 0.22, catch_force: 2.0}
    sets:
      open:
        edan_arm:
          # The bar handle (0.233 m out, 0.16 m up) pinched top and bottom: hand Z into the
          # drawer face, hand Y up; the bar 0.102 m along hand Z, on the finger pads.
          open_hand: {fingers: [0.04, 0.04]}
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [0.40, 0.0, 0.16], rpy: [1.5708, 0, -1.5708]}
          grasp: {xyz: [0.335, 0.0, 0.16], rpy: [1.5708, 0, -1.5708]}
      place:
        edan_arm:
          # Hand pointing down over the pulled-out drawer (0.17 m out): the mug's centre
          # 0.26 m in front of the carcass centre, its handle towards the carcass.
          pre_place: {xyz: [0.26, 0.0, 0.41], rpy: [3.1416, 0, 3.1416]}
          place: {xyz: [0.26, 0.0, 0.294], rpy: [3.1416, 0, 3.1416]}
          open_hand: {fingers: [0.04, 0.04]}
          touch_force: 2.0
      close:
        edan_arm:
          # The closed fingertips (0.113 m along hand Z) against the drawer's face 0.12 m
          # beside the handle, hand Y up (the hand's 0.2 m width vertical, clear of the mug
          # that rides in with the drawer); pushed along the slide to 3 mm short of shut,
          # where the catch pulls the drawer home.
          closed_hand: {fingers: [0.0, 0.0]}
          pre_push: {xyz: [0.515, -0.12, 0.16], rpy: [1.5708, 0, -1.5708]}
          shut: {xyz: [0.314, -0.12, 0.16], rpy: [1.5708, 0, -1.5708]}

  red_mug:
    class: _mug
    pose: {xyz: [0.70, -0.42, 0.72], rpy: [0, 0, 0]}
    properties: {radius: 0.035, height: 0.10, mass: 0.25}
    sets:
      grasp:
        edan_arm:
          # From above: the fingers close across the mug (along its Y) 0.08 m up, the
          # handle (its +X) between them and the wrist; the pads' centre 0.104 m along hand Z.
          open_hand: {fingers: [0.04, 0.04]}
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [0.0, 0.0, 0.30], rpy: [3.1416, 0, 0]}
          grasp: {xyz: [0.0, 0.0, 0.184], rpy: [3.1416, 0, 0]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}

init:
  - (free edan_arm)
  - (on red_mug lab_table)

goal: (and (on red_mug drawers) (not (open drawers)))
