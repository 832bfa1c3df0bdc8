# A table: a top at `height` on four legs, fixed to the world. Format: docs/object-templates.md.
# Frame: origin on the floor at the centre of the top's footprint, +Z up.
class: _table
description: A kitchen table (varnished wood top on four legs).

parameters:
  height:    {default: 0.72, min: 0.30, max: 1.20, unit: m, doc: top surface above the floor}
  depth:     {default: 0.60, min: 0.20, max: 2.00, unit: m, doc: extent along the table's X}
  width:     {default: 1.20, min: 0.20, max: 3.00, unit: m, doc: extent along the table's Y}
  thickness: {default: 0.03, min: 0.01, max: 0.10, unit: m, doc: the top slab}
  friction:  {default: 0.6, min: 0.05, max: 2.0, doc: sliding friction of the top}
  stance_clearance: {default: 0.30, min: 0.05, max: 1.00, unit: m,
                     doc: "distance of a standing robot's feet from the front edge"}

derived:
  leg_x: depth / 2 - 0.05
  leg_y: width / 2 - 0.05
  leg_length: height - thickness

colors:
  wood: [0.62, 0.45, 0.30]
  leg: [0.35, 0.28, 0.22]

links:
  body:
    shapes:
      top:  {box: [depth, width, thickness], xyz: [0, 0, height - thickness / 2], color: wood,
             friction: friction}
      leg0: {box: [0.05, 0.05, leg_length], xyz: [leg_x, leg_y, leg_length / 2], color: leg}
      leg1: {box: [0.05, 0.05, leg_length], xyz: [leg_x, -leg_y, leg_length / 2], color: leg}
      leg2: {box: [0.05, 0.05, leg_length], xyz: [-leg_x, leg_y, leg_length / 2], color: leg}
      leg3: {box: [0.05, 0.05, leg_length], xyz: [-leg_x, -leg_y, leg_length / 2], color: leg}

supports:
  top: {link: body, x_m: [-depth / 2, depth / 2], y_m: [-width / 2, width / 2], z_m: height,
        max_tilt_rad: radians(10)}

# Where a standing robot (a humanoid's feet midpoint) stands to work at the table: on the
# floor, `stance_clearance` in front of the edge at the table's -X side, +X facing the table.
# A walk_to operation's target (docs/cat-format.md).
frames:
  stance_front: {xyz: [-depth / 2 - stance_clearance, 0, 0]}

symmetry: {}
