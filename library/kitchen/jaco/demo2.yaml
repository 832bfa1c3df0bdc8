# Demo 2 of the CATs paper (Table II): the microwave is closed with the mug inside;
# goal: the mug on the table. Executed in shared control.
#
# Here with the Kinova Jaco2 (library/robots/jaco_wheelchair.yaml).
# The scene is ../demo2.yaml's: the same instances at the same poses and the same set frames
# but the mug's grasps and the table's places: the Panda's come into the microwave 15 deg
# from above (its link 5 met the table top under the opening); the Jaco's hand comes in level,
# as its fingertips pass the microwave's divider on the way to a tilted pre-grasp only where
# the level one is free (1 wide scene of 1 tried). Only the robot, its hand frames and the
# finger values differ otherwise.
#
# Jaco hand frames (docs/robot-format.md): the Jaco's end-effector frame
# (j2s6s200_end_effector) has +X along the approach (wrist -> fingertips), the fingers close
# along Y, and its origin lies between the fingertips. The world's `hand` frame is fixed to
# it in the kitchen library's hand convention (docs/conventions.md: +Z approaches, +X points
# down in the side grasps, the grasp centre 0.105 m along +Z), so the set frames of the
# Panda's demos hold for the Jaco as they are. Fingers: 0 rad open (12 cm between the pads),
# 1.3 rad closed (the pads meet; a 7 cm mug stops them at about 1.1 rad).
description: "Demo 2 (Jaco): closed microwave with the mug inside -> (on red_mug lab_table)"

classes:
  _object: null
  _manipulator: _object
  _surface: _object
  _table: _surface
  _microwave: _surface
  _container: _object
  _mug: _container

instances:
  edan_arm:
    class: _manipulator
    robot: jaco_wheelchair
    pose: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
    frames:
      hand: {link: j2s6s200_end_effector, xyz: [-0.095, 0, 0], rpy: [0, 1.5708, 0]}

  lab_table:
    class: _table
    pose: {xyz: [0.80, 0.0, 0.0], rpy: [0, 0, 0]}
    properties: {height: 0.72, depth: 0.60, width: 1.20}
    sets:
      place:
        edan_arm:
          # In front of the microwave's opening, 4 cm to the right of the line the mug
          # slides out on: the door stands open at the left, and with the scene perturbed
          # by a few cm (bench execute) the hand at y = 0.15 touched it (1 seed in 30).
          # Where a moved or turned microwave stands on this spot, beside it (below).
          pre_place: {xyz: [-0.375, 0.11, 0.87], rpy: [0, 1.5708, 0]}
          place: {xyz: [-0.375, 0.11, 0.765], rpy: [0, 1.5708, 0]}
          open_hand: {fingers: [0.0, 0.0]}
          touch_force: 2.0
          alternatives: [place_beside_microwave]
      place_beside_microwave:
        edan_arm:
          # Beside the microwave, on the side of its control panel (the door hinges on the
          # other side), in the microwave's frame, so the place follows the microwave: on
          # the table's free top in every pose of the wide scenes (+-10 cm, +-25 deg; bench
          # execute --spread wide), also where the microwave stands on the spot in front
          # (a spot in front in the microwave's frame would be past the table's edge when
          # the microwave stands forward). The hand as it pulled the mug out (Z along the
          # microwave's -X, X down), the mug's axis 0.10 m in front of the microwave's
          # mid-depth and 0.38 m out from its centre: 9.5 cm clear of its side, the hand
          # (0.2 m wide) in front of the panel's face and 3 cm out from its side. The
          # table's top is the microwave's base (z = 0): the hand 4.5 cm up puts the mug
          # 5 mm into the table, and the place ends on the touch.
          pre_place: {xyz: [0.199, 0.38, 0.15], rpy: [0, 1.5708, 3.1416], relative_to: lab_microwave}
          place: {xyz: [0.199, 0.38, 0.045], rpy: [0, 1.5708, 3.1416], relative_to: lab_microwave}
          open_hand: {fingers: [0.0, 0.0]}
          touch_force: 2.0

  lab_microwave:
    class: _microwave
    pose: {xyz: [0.80, 0.05, 0.72], rpy: [0, 0, 3.1416]}
    properties:
      open_button_force: 4.0
      width: 0.50
      depth: 0.36
      height: 0.30
      button_stroke: 0.006
    frames:
      # The button's face at rest (the model puts the button here), Z out of the panel.
      button_approach: {xyz: [0.235, 0.19, 0.20], rpy: [0, 1.5708, 0]}
      button_contact: {xyz: [0.19, 0.19, 0.20], rpy: [0, 1.5708, 0]}
      cavity: {xyz: [0.0, -0.065, 0.015], rpy: [0, 0, 0]}
    sets:
      open:
        edan_arm:
          # Hand X horizontal here: the hand's 0.2 m width stays clear of the door's swing.
          open_hand: {fingers: [0.0, 0.0]}
          microwave_pinch: {fingers: [1.3, 1.3]}
          start_button: {xyz: [0.36, 0.19, 0.20], rpy: [1.5708, 0, -1.5708], relative_to: lab_microwave}
          fingertip: {link: j2s6s200_end_effector, xyz: [0.035, 0, 0], rpy: [0, 1.5708, 0]}
      place:
        edan_arm:
          pre_place: {xyz: [0.37, -0.10, 0.075], rpy: [0, 1.5708, 3.1416]}
          place: {xyz: [0.12, -0.10, 0.075], rpy: [0, 1.5708, 3.1416]}
          # The mug may stop up to 6 cm short of `place` on the line from pre_place when the
          # arm cannot reach that deep (a microwave further away or turned): its centre
          # 8 cm inside the opening at most, clear of the door (docs/motion.md).
          place_shortfall: 0.06
          open_hand: {fingers: [0.0, 0.0]}
      close:
        edan_arm:
          # Hand pointing down, fingertips at mid-door height; the sweep stays in the
          # horizontal plane through the targets (the plane's normal is hand Z).
          closed_hand: {fingers: [1.3, 1.3]}
          open_hand: {fingers: [0.0, 0.0]}
          door_outside: {xyz: [0.48, -0.33, 0.255], rpy: [3.1416, 0, 0]}
          door_swept: {xyz: [0.40, -0.05, 0.255], rpy: [3.1416, 0, 0]}
          door_shut: {xyz: [0.21, 0.0, 0.255], rpy: [3.1416, 0, 0]}
          retreat: {xyz: [0.40, -0.05, 0.35], rpy: [3.1416, 0, 0]}

  red_mug:
    class: _mug
    pose: {xyz: [0.785, 0.15, 0.735], rpy: [0, 0, 0]}
    properties: {radius: 0.035, height: 0.10, mass: 0.25}
    sets:
      grasp:
        edan_arm:
          open_hand: {fingers: [0.0, 0.0]}
          closed_hand: {fingers: [1.3, 1.3]}
          pre_grasp: {xyz: [-0.20, 0.0, 0.05], rpy: [0, 1.5708, 0]}
          # The mug's axis 0.099 m along hand Z, 6 mm inside the fingertip centre (0.105): the
          # 18 mm pads (0.095-0.113) still hold it on the axis when a person stops 10 mm short
          # (the grasp's tolerance); at 0.105 that put the axis past the pads' ends: it slipped.
          grasp: {xyz: [-0.099, 0.0, 0.05], rpy: [0, 1.5708, 0]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
          # When neither this grasp nor a symmetric copy is in reach (the handle towards
          # the arm: every copy asks the hand to come from behind the mug), take it by the
          # handle (docs/world-format.md, "alternatives").
          alternatives: [grasp_by_handle, grasp_by_handle_left, grasp_by_handle_right]
      grasp_by_handle:
        edan_arm:
          # The hand comes along the mug's -X onto the handle's upright bar (its centre 0.064
          # m out on +X), the mug's body ahead of the hand; the fingers close across the bar
          # (mug Y) at the height of the body grasp, so a place that targets the hand puts
          # the mug at the same height, 0.073 m further along the hand's approach. The bar's
          # centre 0.108 m along hand Z: the pads (0.095-0.113) still hold it when a person
          # stops 10 mm short, and the fingertips stay 2 cm clear of the body.
          open_hand: {fingers: [0.0, 0.0]}
          # The pads meet at 1.3 rad about 1 cm apart, on the 1 cm bar: 1.5 rad (the
          # joints stop at 1.51) squeezes it at the finger servos' 2 N m.
          closed_hand: {fingers: [1.5, 1.5]}
          pre_grasp: {xyz: [0.272, 0.0, 0.05], rpy: [0, 1.5708, 3.1416]}
          grasp: {xyz: [0.172, 0.0, 0.05], rpy: [0, 1.5708, 3.1416]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
      grasp_by_handle_left:
        edan_arm:
          # grasp_by_handle with the approach turned +30 deg about the handle's upright bar
          # (through its centre, 0.064 m out on +X): where the straight approach meets the
          # microwave or leaves the arm's reach.
          open_hand: {fingers: [0.0, 0.0]}
          # The pads meet at 1.3 rad about 1 cm apart, on the 1 cm bar: 1.5 rad (the
          # joints stop at 1.51) squeezes it at the finger servos' 2 N m.
          closed_hand: {fingers: [1.5, 1.5]}
          pre_grasp: {xyz: [0.2441, 0.1040, 0.05], rpy: [0, 1.5708, 3.6652]}
          grasp: {xyz: [0.1575, 0.0540, 0.05], rpy: [0, 1.5708, 3.6652]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
      grasp_by_handle_right:
        edan_arm:
          # grasp_by_handle with the approach turned -30 deg about the handle's upright bar
          # (through its centre, 0.064 m out on +X): where the straight approach meets the
          # microwave or leaves the arm's reach.
          open_hand: {fingers: [0.0, 0.0]}
          # The pads meet at 1.3 rad about 1 cm apart, on the 1 cm bar: 1.5 rad (the
          # joints stop at 1.51) squeezes it at the finger servos' 2 N m.
          closed_hand: {fingers: [1.5, 1.5]}
          pre_grasp: {xyz: [0.2441, -0.1040, 0.05], rpy: [0, 1.5708, 2.6180]}
          grasp: {xyz: [0.1575, -0.0540, 0.05], rpy: [0, 1.5708, 2.6180]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}

init:
  - (free edan_arm)
  - (enclosed lab_microwave)
  - (on red_mug lab_microwave)

goal: (on red_mug lab_table)
