# Demo 3 of the CATs paper (Table II): the microwave is closed; goal: open it.
# Executed in full supervised autonomy.
#
# Frames: as in demo1.yaml (the three demo files share every instance; only init and goal
# differ).
description: "Demo 3: closed microwave -> (not (enclosed lab_microwave))"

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
    robot: panda_wheelchair
    pose: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
    frames:
      hand: {link: panda_hand}

  lab_table:
    class: _table
    pose: {xyz: [0.80, 0.0, 0.0], rpy: [0, 0, 0]}
    properties: {height: 0.72, depth: 0.60, width: 1.20}
    sets:
      place:
        edan_arm:
          # The mug straight in front of the microwave's opening (it slides out in a line).
          pre_place: {xyz: [-0.375, 0.15, 0.87], rpy: [0, 1.5708, 0]}
          place: {xyz: [-0.375, 0.15, 0.765], rpy: [0, 1.5708, 0]}
          open_hand: {fingers: [0.04, 0.04]}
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
          open_hand: {fingers: [0.04, 0.04]}
          microwave_pinch: {fingers: [0.0, 0.0]}
          start_button: {xyz: [0.36, 0.19, 0.20], rpy: [1.5708, 0, -1.5708], relative_to: lab_microwave}
          fingertip: {link: panda_hand, xyz: [0, 0, 0.105]}
      place:
        edan_arm:
          pre_place: {xyz: [0.37, -0.10, 0.075], rpy: [0, 1.5708, 3.1416]}
          place: {xyz: [0.12, -0.10, 0.075], rpy: [0, 1.5708, 3.1416]}
          # The mug may stop up to 6 cm short of `place` on the line from pre_place when the
          # arm cannot reach that deep (a microwave further away or turned): its centre
          # 8 cm inside the opening at most, clear of the door (docs/motion.md).
          place_shortfall: 0.06
          open_hand: {fingers: [0.04, 0.04]}
      close:
        edan_arm:
          # Hand pointing down, fingertips at mid-door height; the sweep stays in the
          # horizontal plane through the targets (the plane's normal is hand Z).
          closed_hand: {fingers: [0.0, 0.0]}
          open_hand: {fingers: [0.04, 0.04]}
          door_outside: {xyz: [0.48, -0.33, 0.255], rpy: [3.1416, 0, 0]}
          door_swept: {xyz: [0.40, -0.05, 0.255], rpy: [3.1416, 0, 0]}
          door_shut: {xyz: [0.21, 0.0, 0.255], rpy: [3.1416, 0, 0]}
          retreat: {xyz: [0.40, -0.05, 0.35], rpy: [3.1416, 0, 0]}

  red_mug:
    class: _mug
    pose: {xyz: [0.72, -0.40, 0.72], rpy: [0, 0, 0]}  # as in demo 1
    properties: {radius: 0.035, height: 0.10, mass: 0.25}
    sets:
      grasp:
        edan_arm:
          open_hand: {fingers: [0.04, 0.04]}
          closed_hand: {fingers: [0.0, 0.0]}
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
          open_hand: {fingers: [0.04, 0.04]}
          # The fingers stop on the 1 cm bar 5 mm short of 0 m, the end of their travel:
          # commanded there, they squeeze with the hand's grasp force (docs/robot-format.md).
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [0.272, 0.0, 0.05], rpy: [0, 1.5708, 3.1416]}
          grasp: {xyz: [0.172, 0.0, 0.05], rpy: [0, 1.5708, 3.1416]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
      grasp_by_handle_left:
        edan_arm:
          # grasp_by_handle with the approach turned +30 deg about the handle's upright bar
          # (through its centre, 0.064 m out on +X): where the straight approach meets the
          # microwave or leaves the arm's reach.
          open_hand: {fingers: [0.04, 0.04]}
          # The fingers stop on the 1 cm bar 5 mm short of 0 m, the end of their travel:
          # commanded there, they squeeze with the hand's grasp force (docs/robot-format.md).
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [0.2441, 0.1040, 0.05], rpy: [0, 1.5708, 3.6652]}
          grasp: {xyz: [0.1575, 0.0540, 0.05], rpy: [0, 1.5708, 3.6652]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}
      grasp_by_handle_right:
        edan_arm:
          # grasp_by_handle with the approach turned -30 deg about the handle's upright bar
          # (through its centre, 0.064 m out on +X): where the straight approach meets the
          # microwave or leaves the arm's reach.
          open_hand: {fingers: [0.04, 0.04]}
          # The fingers stop on the 1 cm bar 5 mm short of 0 m, the end of their travel:
          # commanded there, they squeeze with the hand's grasp force (docs/robot-format.md).
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [0.2441, -0.1040, 0.05], rpy: [0, 1.5708, 2.6180]}
          grasp: {xyz: [0.1575, -0.0540, 0.05], rpy: [0, 1.5708, 2.6180]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}

init:
  - (free edan_arm)
  - (enclosed lab_microwave)
  - (on red_mug lab_table)

goal: (not (enclosed lab_microwave))
