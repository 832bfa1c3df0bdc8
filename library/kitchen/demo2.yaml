# Demo 2 of the CATs paper (Table II): the microwave is closed with the mug inside;
# goal: the mug on the table. Executed in shared control.
#
# Frames: as in demo1.yaml (the three demo files share every instance; only the mug's pose,
# init and goal differ).
description: "Demo 2: closed microwave with the mug inside -> (on red_mug lab_table)"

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
          # In front of the microwave's opening, 4 cm to the right of the line the mug
          # slides out on: the door stands open at the left, and with the scene perturbed
          # by a few cm (bench execute) the hand at y = 0.15 touched it (1 seed in 30).
          # Where a moved or turned microwave stands on this spot, beside it (below), and
          # where neither is free or in reach, in front further right (place_front_right).
          # The hand turned 15 deg about its Y as in the grasp (red_mug below): the mug
          # upright, its axis where the level hand put it; pre_place 0.105 m back along
          # the hand's X, the line the place lowers the mug on.
          pre_place: {xyz: [-0.3444, 0.11, 0.892], rpy: [0, 1.8326, 0]}
          place: {xyz: [-0.3716, 0.11, 0.7906], rpy: [0, 1.8326, 0]}
          open_hand: {fingers: [0.04, 0.04]}
          touch_force: 2.0
          alternatives: [place_beside_microwave, place_front_right]
      place_beside_microwave:
        edan_arm:
          # Beside the microwave, on the side of its control panel (the door hinges on the
          # other side), in the microwave's frame, so the place follows the microwave: on
          # the table's free top in every pose of the wide scenes (+-10 cm, +-25 deg; bench
          # execute --spread wide), also where the microwave stands on the spot in front
          # (a spot in front in the microwave's frame would be past the table's edge when
          # the microwave stands forward). The hand as it pulled the mug out (Z along the
          # microwave's -X and 15 deg down, X down and 15 deg towards the microwave, as in
          # the grasp), the mug's axis 0.10 m in front of the microwave's mid-depth and
          # 0.38 m out from its centre: 9.5 cm clear of its side, the hand (0.2 m wide) in
          # front of the panel's face and 3 cm out from its side. The table's top is the
          # microwave's base (z = 0): the mug's axis 4.5 cm up puts it 5 mm into the
          # table, and the place ends on the touch.
          pre_place: {xyz: [0.1684, 0.38, 0.172], rpy: [0, 1.8326, 3.1416], relative_to: lab_microwave}
          place: {xyz: [0.1956, 0.38, 0.0706], rpy: [0, 1.8326, 3.1416], relative_to: lab_microwave}
          open_hand: {fingers: [0.04, 0.04]}
          touch_force: 2.0
      place_front_right:
        edan_arm:
          # In front of the microwave like `place`, 16 cm further right (the panel's side),
          # in the table's frame: where a microwave standing right of its nominal pose puts
          # its open door over `place` and the spot beside it asks the arm for more than its
          # stretch (wide seed 26: the hand 2 mm into the door at `place`; beside, joint 5 at
          # its limit, 3.7 deg beyond the line's tolerance). Tried last: where the microwave
          # stands forward, over this spot, the check rejects it (`place` shares that: each
          # is within 6 cm of the microwave's footprint in about a quarter of the wide
          # scenes). The hand, the mug and the line as in `place`.
          pre_place: {xyz: [-0.3444, -0.05, 0.892], rpy: [0, 1.8326, 0]}
          place: {xyz: [-0.3716, -0.05, 0.7906], rpy: [0, 1.8326, 0]}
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
          # When the hand square to the panel is beyond the arm (docs/motion.md): with the
          # microwave further away or turned towards the arm, the approach along the
          # button's normal folds the elbow and puts joint 5 at its limit. The two turns
          # face opposite sides: each reaches scenes the other does not (wide seeds 16 and 26
          # of demo 1 take open_turned, seed 16 of demo 2 open_from_arm_side).
          alternatives: [open_turned, open_from_arm_side]
      open_turned:
        edan_arm:
          # `open` with the hand turned +20 deg about the vertical through the fingertip
          # (0.255, 0.19, 0.20), from the panel's outer side (the hand's body beyond the
          # button, clear of the door's swing): the fingertip starts where the authored one
          # does, on the button's normal (the press's cone axis), and the push and the
          # back-off keep the hand's turn (a translation holds the entry rotation).
          open_hand: {fingers: [0.04, 0.04]}
          microwave_pinch: {fingers: [0.0, 0.0]}
          start_button: {xyz: [0.3537, 0.2259, 0.20], rpy: [1.5708, 0, -1.2217], relative_to: lab_microwave}
          fingertip: {link: panda_hand, xyz: [0, 0, 0.105]}
      open_from_arm_side:
        edan_arm:
          # `open` with the hand's approach turned 10 deg about the vertical (its Y), from the
          # side the arm stands on (the microwave's -Y): the fingertip starts at the same
          # point on the button's axis and presses along it, the two pinched fingertips at
          # the same depth. Where the microwave stands close and turned, the straight
          # approach asks the wrist (joint 5) past its limit (bench execute --spread wide).
          open_hand: {fingers: [0.04, 0.04]}
          microwave_pinch: {fingers: [0.0, 0.0]}
          start_button: {xyz: [0.3584, 0.1718, 0.20], rpy: [1.5708, 0, -1.7453], relative_to: lab_microwave}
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
          # When the straight insertion is beyond the arm (docs/motion.md): with the
          # microwave's door turned away from the arm, the line lowers link 5 onto the
          # table top or flips joint 3 before its stop.
          alternatives: [place_from_panel_side]
      place_from_panel_side:
        edan_arm:
          # `place` with the approach turned +25 deg about the vertical through the place
          # point, from the panel's side (+Y), where the arm is: the wrist nearer the
          # shoulder, the mug's centre (0.030, -0.142) clear of the left wall and the door.
          pre_place: {xyz: [0.3466, 0.0057, 0.075], rpy: [0, 1.5708, 3.5779]}
          place: {xyz: [0.12, -0.10, 0.075], rpy: [0, 1.5708, 3.5779]}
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
    pose: {xyz: [0.785, 0.15, 0.735], rpy: [0, 0, 0]}
    properties: {radius: 0.035, height: 0.10, mass: 0.25}
    sets:
      grasp:
        edan_arm:
          open_hand: {fingers: [0.04, 0.04]}
          closed_hand: {fingers: [0.0, 0.0]}
          # The hand comes in 15 deg from above (pitch 90 + 15 deg: turned about its closing
          # axis, Y, so the pads still close on the mug's upright side): level, the wrist
          # and link 5 met the table top under the microwave's opening when the microwave
          # stood turned or forward (bench execute --spread wide); 15 deg raises the wrist
          # 2.6 cm at the grasp and the forearm about 5 cm. The pads meet the mug's axis at
          # 0.05 m as before, 0.099 m along hand Z; pre_grasp 0.20 m back along Z. Every
          # place and handle grasp below is turned alike, so the mug stays upright.
          pre_grasp: {xyz: [-0.1932, 0.0, 0.1018], rpy: [0, 1.8326, 0]}
          # The mug's axis 0.099 m along hand Z, 6 mm inside the fingertip centre (0.105): the
          # 18 mm pads (0.095-0.113) still hold it on the axis when a person stops 10 mm short
          # (the grasp's tolerance); at 0.105 that put the axis past the pads' ends: it slipped.
          grasp: {xyz: [-0.0956, 0.0, 0.0756], rpy: [0, 1.8326, 0]}
          # The lift goes up and out of the opening at 45 deg (back along the hand's
          # approach): straight up, the raised wrist met the cavity's top (link 6) in wide
          # scenes; 4.2 cm up clears the floor, 4.2 cm out stays inside. The handle grasps'
          # lifts likewise go back along their approach.
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, -0.7854, 0]}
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
          pre_grasp: {xyz: [0.2649, 0.0, 0.1038], rpy: [0, 1.8326, 3.1416]}
          grasp: {xyz: [0.1683, 0.0, 0.078], rpy: [0, 1.8326, 3.1416]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0.7854, 0]}
      grasp_by_handle_left:
        edan_arm:
          # grasp_by_handle with the approach turned +30 deg about the handle's upright bar
          # (through its centre, 0.064 m out on +X): where the straight approach meets the
          # microwave or leaves the arm's reach.
          open_hand: {fingers: [0.04, 0.04]}
          # The fingers stop on the 1 cm bar 5 mm short of 0 m, the end of their travel:
          # commanded there, they squeeze with the hand's grasp force (docs/robot-format.md).
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [0.2380, 0.1005, 0.1038], rpy: [0, 1.8326, 3.6652]}
          grasp: {xyz: [0.1543, 0.0522, 0.078], rpy: [0, 1.8326, 3.6652]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0.7854, 0.5236]}
      grasp_by_handle_right:
        edan_arm:
          # grasp_by_handle with the approach turned -30 deg about the handle's upright bar
          # (through its centre, 0.064 m out on +X): where the straight approach meets the
          # microwave or leaves the arm's reach.
          open_hand: {fingers: [0.04, 0.04]}
          # The fingers stop on the 1 cm bar 5 mm short of 0 m, the end of their travel:
          # commanded there, they squeeze with the hand's grasp force (docs/robot-format.md).
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [0.2380, -0.1005, 0.1038], rpy: [0, 1.8326, 2.6180]}
          grasp: {xyz: [0.1543, -0.0522, 0.078], rpy: [0, 1.8326, 2.6180]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0.7854, -0.5236]}

init:
  - (free edan_arm)
  - (enclosed lab_microwave)
  - (on red_mug lab_microwave)

goal: (on red_mug lab_table)
