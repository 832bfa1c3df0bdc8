# A table-top drawer unit: a carcass open at the front and one drawer on a slide, with a bar
# handle and a catch that holds the drawer shut. Format: docs/object-templates.md.
#
# Frame: origin at the bottom centre (of the plinth), +X out through the drawer's front (the
# pull direction), +Z up.
class: _drawer_unit
description: >
  A drawer unit that stands on a table. The drawer runs on a slide (a prismatic joint with
  limit stops at shut and at full extension, and viscous damping for the runners); a catch
  (a detent at the shut position) holds it closed until pulled with about catch_force. The
  drawer does not touch its carcass (the slide carries it), so a mug in the drawer rides in
  and out with it.

parameters:
  width:        {default: 0.40, min: 0.25, max: 0.80, unit: m, doc: along Y}
  depth:        {default: 0.36, min: 0.25, max: 0.60, unit: m, doc: along X}
  height:       {default: 0.16, min: 0.12, max: 0.40, unit: m, doc: "the carcass, above the plinth"}
  plinth:       {default: 0.08, min: 0.01, max: 0.40, unit: m,
                 doc: the base the carcass stands on (puts the handle above a table's reach limit)}
  wall:         {default: 0.015, min: 0.006, max: 0.03, unit: m, doc: carcass walls}
  side_height:  {default: 0.06, min: 0.03, max: 0.20, unit: m, doc: the drawer's walls above its floor}
  travel:       {default: 0.24, min: 0.10, max: 0.50, unit: m, doc: the slide's stroke (full extension)}
  drawer_mass:  {default: 0.8, min: 0.1, max: 5.0, unit: kg}
  slide_damping: {default: 4.0, min: 0.0, max: 50.0, unit: N s/m, doc: the runners' viscous drag}
  catch_force:  {default: 2.0, min: 0.0, max: 20.0, unit: N, doc: peak force of the catch at shut}
  handle_length: {default: 0.14, min: 0.06, max: 0.40, unit: m}
  handle_standoff: {default: 0.035, min: 0.02, max: 0.06, unit: m, doc: bar centre in front of the drawer face}

derived:
  front_t: 0.018                          # the drawer's front panel
  floor_t: 0.01
  gap: 0.005                              # clearance between drawer and carcass
  floor_z: plinth + wall + gap                   # underside of the drawer's floor
  inner_z: floor_z + floor_t              # the drawer's floor surface (where objects rest)
  box_y: width / 2 - wall - gap           # half width of the drawer box
  box_x0: -depth / 2 + wall + gap         # the drawer's back wall (drawer shut)
  box_x1: depth / 2                       # inner face of the front panel
  handle_x: depth / 2 + front_t + handle_standoff
  handle_z: plinth + height / 2

colors:
  carcass: [0.90, 0.88, 0.82]
  drawer: [0.72, 0.60, 0.42]
  metal: [0.55, 0.56, 0.58]

frames:
  # The handle bar's centre with the drawer shut; +X is the pull direction.
  handle: {xyz: [handle_x, 0, handle_z]}
  # The drawer face's centre with the drawer shut (where a push closes it).
  front: {xyz: [depth / 2 + front_t, 0, handle_z]}
  # The middle of the drawer's floor with the drawer fully out.
  drawer_floor_open: {xyz: [(box_x0 + box_x1) / 2 + travel, 0, inner_z]}

links:
  body:
    shapes:
      base:   {box: [depth - 0.04, width - 0.04, plinth], xyz: [-0.02, 0, plinth / 2],
               color: carcass}
      bottom: {box: [depth, width, wall], xyz: [0, 0, plinth + wall / 2], color: carcass}
      top:    {box: [depth, width, wall], xyz: [0, 0, plinth + height - wall / 2], color: carcass}
      back:   {box: [wall, width, height], xyz: [-depth / 2 + wall / 2, 0, plinth + height / 2],
               color: carcass}
      left:   {box: [depth, wall, height], xyz: [0, -width / 2 + wall / 2, plinth + height / 2],
               color: carcass}
      right:  {box: [depth, wall, height], xyz: [0, width / 2 - wall / 2, plinth + height / 2],
               color: carcass}
  drawer:
    parent: body
    xyz: [0, 0, 0]
    joint:
      name: drawer_slide
      type: slide
      axis: [1, 0, 0]                     # a positive travel pulls the drawer out
      range: [0, travel]
      damping: slide_damping
      armature: 0.05
      stop_time_constant_s: 0.01
    shapes:
      floor:   {box: [box_x1 - box_x0, 2 * box_y, floor_t],
                xyz: [(box_x0 + box_x1) / 2, 0, floor_z + floor_t / 2], color: drawer,
                mass_kg: 0.5 * drawer_mass, friction: 0.7}
      rear:    {box: [0.01, 2 * box_y, side_height], xyz: [box_x0 + 0.005, 0, inner_z + side_height / 2],
                color: drawer, mass_kg: 0.1 * drawer_mass}
      side_l:  {box: [box_x1 - box_x0, 0.01, side_height],
                xyz: [(box_x0 + box_x1) / 2, -box_y + 0.005, inner_z + side_height / 2],
                color: drawer, mass_kg: 0.1 * drawer_mass}
      side_r:  {box: [box_x1 - box_x0, 0.01, side_height],
                xyz: [(box_x0 + box_x1) / 2, box_y - 0.005, inner_z + side_height / 2],
                color: drawer, mass_kg: 0.1 * drawer_mass}
      face:    {box: [front_t, width - 0.004, height - 0.006], xyz: [depth / 2 + front_t / 2, 0, handle_z],
                color: drawer, mass_kg: 0.2 * drawer_mass}
      bar:     {box: [0.012, handle_length, 0.012], xyz: [handle_x, 0, handle_z], color: metal,
                mass_kg: 0.05, friction: [1.0, 0.005, 0.0001]}
      post_l:  {box: [handle_standoff, 0.012, 0.012],
                xyz: [depth / 2 + front_t + handle_standoff / 2, -handle_length / 2 + 0.006, handle_z],
                color: metal, mass_kg: 0.02}
      post_r:  {box: [handle_standoff, 0.012, 0.012],
                xyz: [depth / 2 + front_t + handle_standoff / 2, handle_length / 2 - 0.006, handle_z],
                color: metal, mass_kg: 0.02}

mechanisms:
  catch:
    type: detent
    joint: drawer_slide
    at: 0
    width: 0.008
    force: catch_force

facts:
  open:
    holds: drawer_slide > 0.05
    # Where the shipped _drawer_unit.open leaves the drawer (its pull's threshold, 0.17 m): a world
    # that starts with it open, or an effect that opens it without a hand on it, puts it here
    # (the plan check carries a held handle's motion into the joint: docs/motion.md).
    if_true: {joints: {drawer_slide: "min(travel, 0.17)"}}
    if_false: {joints: {drawer_slide: 0}}

supports:
  # The drawer's floor, wherever the slide has it: (on OBJ UNIT) means "in the drawer".
  drawer_floor: {link: drawer, x_m: [box_x0, box_x1], y_m: [-box_y, box_y], z_m: inner_z,
                 max_tilt_rad: radians(15)}

regions:
  drawer: {link: drawer, min_m: [box_x0, -box_y, inner_z - 0.01],
           max_m: [box_x1, box_y, plinth + height - wall]}

symmetry: {}
