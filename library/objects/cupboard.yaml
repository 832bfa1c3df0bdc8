# A table-top cupboard: a carcass with one shelf behind a hinged door with a bar handle and a
# magnetic catch. Format: docs/object-templates.md.
#
# Frame: origin at the bottom centre, +X out through the door, the hinge on the door's -Y
# edge (like the microwave's), the handle near its +Y edge, +Z up.
class: _cupboard
description: >
  A small wall cupboard standing on a table. The door swings on a hinge along its -Y edge
  (damped, with a stop at door_max_angle and no spring: it stays where it is left); a
  magnetic catch (a detent at the shut position) holds it shut until pulled with about
  catch_torque. Objects stand on the shelf; (on OBJ CUPBOARD) means on the shelf.

parameters:
  width:          {default: 0.36, min: 0.20, max: 0.90, unit: m, doc: along Y}
  depth:          {default: 0.32, min: 0.15, max: 0.60, unit: m, doc: along X}
  height:         {default: 0.45, min: 0.20, max: 1.20, unit: m}
  wall:           {default: 0.015, min: 0.006, max: 0.04, unit: m}
  shelf_height:   {default: 0.17, min: 0.05, max: 1.00, unit: m, doc: top face of the shelf}
  door_thickness: {default: 0.018, min: 0.008, max: 0.04, unit: m}
  door_mass:      {default: 1.0, min: 0.1, max: 8.0, unit: kg}
  door_max_angle: {default: 1.9198621771937625, min: 1.0, max: 3.0, unit: rad,
                   doc: the hinge's stop (110 degrees)}
  door_damping:   {default: 0.4, min: 0.0, max: 10.0, unit: N m s/rad}
  catch_torque:   {default: 0.5, min: 0.0, max: 5.0, unit: N m, doc: peak torque of the catch}
  handle_inset:   {default: 0.04, min: 0.02, max: 0.15, unit: m, doc: bar centre from the door's free edge}
  handle_standoff: {default: 0.035, min: 0.02, max: 0.06, unit: m, doc: bar centre in front of the door}
  handle_length:  {default: 0.14, min: 0.06, max: 0.40, unit: m}
  handle_height:  {default: 0.25, min: 0.05, max: 1.10, unit: m, doc: bar centre above the bottom}

derived:
  door_length: width
  hinge_x: depth / 2 + door_thickness          # the hinge line: the door's outer front edge
  handle_x: hinge_x + handle_standoff
  handle_y: width / 2 - handle_inset
  inner_x0: -depth / 2 + wall
  inner_y0: -width / 2 + wall
  inner_y1: width / 2 - wall

colors:
  carcass: [0.93, 0.92, 0.88]
  door: [0.55, 0.70, 0.78]
  metal: [0.55, 0.56, 0.58]

frames:
  # The hinge axis at the handle's height; +Z along the opening rotation (a positive turn
  # about it opens the door), +X towards the user.
  hinge: {xyz: [hinge_x, -width / 2, handle_height], rpy: [pi, 0, 0]}
  # The handle bar's centre with the door shut.
  handle: {xyz: [handle_x, handle_y, handle_height]}
  # The middle of the shelf's top face.
  shelf: {xyz: [0, 0, shelf_height]}

links:
  body:
    shapes:
      bottom: {box: [depth, width, wall], xyz: [0, 0, wall / 2], color: carcass}
      top:    {box: [depth, width, wall], xyz: [0, 0, height - wall / 2], color: carcass}
      back:   {box: [wall, width, height], xyz: [-depth / 2 + wall / 2, 0, height / 2], color: carcass}
      left:   {box: [depth, wall, height], xyz: [0, -width / 2 + wall / 2, height / 2], color: carcass}
      right:  {box: [depth, wall, height], xyz: [0, width / 2 - wall / 2, height / 2], color: carcass}
      shelf:  {box: [depth - wall, width - 2 * wall, wall],
               xyz: [wall / 2, 0, shelf_height - wall / 2], color: carcass, friction: 0.6}
  door:
    parent: body
    xyz: [hinge_x, -width / 2, 0]
    joint:
      name: door_hinge
      type: hinge
      axis: [0, 0, -1]                      # a positive angle opens the door
      range: [0, door_max_angle]
      damping: door_damping
      armature: 0.01
      stop_time_constant_s: 0.01
    shapes:
      panel:  {box: [door_thickness, door_length - 0.002, height - 0.004],
               xyz: [-door_thickness / 2, door_length / 2, height / 2], color: door,
               mass_kg: door_mass}
      bar:    {box: [0.012, 0.012, handle_length],
               xyz: [handle_standoff, width - handle_inset, handle_height], color: metal,
               mass_kg: 0.05, friction: [1.0, 0.005, 0.0001]}
      post_lo: {box: [handle_standoff, 0.012, 0.012],
                xyz: [handle_standoff / 2, width - handle_inset, handle_height - handle_length / 2 + 0.006],
                color: metal, mass_kg: 0.02}
      post_hi: {box: [handle_standoff, 0.012, 0.012],
                xyz: [handle_standoff / 2, width - handle_inset, handle_height + handle_length / 2 - 0.006],
                color: metal, mass_kg: 0.02}

mechanisms:
  magnet:
    type: detent
    joint: door_hinge
    at: 0
    width: radians(3)
    force: catch_torque

facts:
  open:
    holds: door_hinge > radians(60)
    # Where the shipped _cupboard.open leaves the door (its swing's threshold, 1.35 rad): a world
    # that starts with it open, or an effect that opens it without a hand on it, puts it here
    # (the plan check carries a held handle's motion into the joint: docs/motion.md).
    if_true: {joints: {door_hinge: 1.35}}
    if_false: {joints: {door_hinge: 0}}

supports:
  shelf: {link: body, x_m: [inner_x0, depth / 2], y_m: [inner_y0, inner_y1], z_m: shelf_height,
          max_tilt_rad: radians(15)}

regions:
  upper: {link: body, min_m: [inner_x0, inner_y0, shelf_height - 0.01],
          max_m: [depth / 2, inner_y1, height - wall]}

symmetry: {}
