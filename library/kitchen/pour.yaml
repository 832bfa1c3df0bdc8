# Pouring (issue 4, "Beyond the paper"): the CATs paper's bottle example (section II-B). The
# robot takes a bottle from the table and pours into a cup: the bottle's tip is brought over
# the cup, then the person's stick (push down) tilts the bottle about its tip while an
# orientation limit keeps the tilt below `tilt_limit` of the pour set. See docs/pouring.md.
#
# Frames (docs/conventions.md): world origin on the floor under the wheelchair, +X ahead, +Z
# up. Hand frames (panda_hand): Z is the approach direction, X points down. The bottle's
# `tip` frame sits on its mouth with Z along the bottle's axis (body_height + neck_height of
# the model). The cup's pour frames are world-aligned: the pour turns about their -X, so the
# mouth tips towards +Y and the bottle's body swings towards the arm (-Y).
description: "Pouring: bottle and cup on the table -> (filled red_cup)"

classes:
  _object: null
  _manipulator: _object
  _surface: _object
  _table: _surface
  _container: _object
  _mug: _container
  _bottle: _container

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

  green_bottle:
    class: _bottle
    pose: {xyz: [0.72, -0.32, 0.72], rpy: [0, 0, 0]}
    properties: {radius: 0.032, body_height: 0.15, neck_height: 0.05, mass: 0.35}
    frames:
      tip: {xyz: [0.0, 0.0, 0.20], rpy: [0, 0, 0]}      # the mouth: body + neck height
    sets:
      grasp:
        edan_arm:
          open_hand: {fingers: [0.04, 0.04]}
          closed_hand: {fingers: [0.0, 0.0]}
          pre_grasp: {xyz: [-0.20, 0.0, 0.085], rpy: [0, 1.5708, 0]}
          grasp: {xyz: [-0.100, 0.0, 0.085], rpy: [0, 1.5708, 0]}
          lift_axis: {xyz: [0.0, 0.0, 0.0], rpy: [0, 0, 0]}

  red_cup:
    class: _mug
    pose: {xyz: [0.72, -0.08, 0.72], rpy: [0, 0, 0]}
    properties: {radius: 0.04, height: 0.09, mass: 0.20}
    sets:
      pour:
        edan_arm:
          # The upright bottle's bottom clears the rim by 3 cm with its tip at `above`.
          pre_pour: {xyz: [0.0, 0.0, 0.38], rpy: [0, 0, 0]}
          above: {xyz: [0.0, 0.0, 0.32], rpy: [0, 0, 0]}

init:
  - (free edan_arm)
  - (on green_bottle lab_table)
  - (on red_cup lab_table)

goal: (filled red_cup)
