# A bottle to pour from: a loose object of three coaxial cylinders. Format:
# docs/object-templates.md. Frame: origin at the bottom centre, +Z along the axis to the mouth.
#
# Pouring is not simulated as liquid: a pour is measured geometrically from the ground truth,
# by the tilt of the bottle's axis while its mouth (the `tip` frame) is over the cup (see
# docs/pouring.md). The body is solid, so a side grasp closes on its wall as on the mug.
class: _bottle
description: >
  A half-litre glass bottle with about 0.3 l left in it: the body (85% of the mass), a short
  shoulder half-way between body and neck radius, and the neck. Glass on wood slides at a
  friction coefficient of about 0.5.

parameters:
  radius:      {default: 0.032, min: 0.015, max: 0.06, unit: m,
                doc: "body radius (fits the Panda's 0.08 m opening)"}
  body_height: {default: 0.15, min: 0.05, max: 0.35, unit: m, doc: including the shoulder}
  neck_radius: {default: 0.012, min: 0.005, max: 0.03, unit: m}
  neck_height: {default: 0.05, min: 0.01, max: 0.15, unit: m}
  mass:        {default: 0.45, min: 0.05, max: 2.5, unit: kg}
  friction:    {default: 0.5, min: 0.05, max: 2.0, doc: sliding friction of the glass}

derived:
  shoulder: min(0.02, 0.25 * body_height)
  main: body_height - shoulder
  tip_height: body_height + neck_height

colors:
  green: [0.10, 0.45, 0.20, 0.9]
  cap: [0.85, 0.85, 0.80]

frames:
  tip: {xyz: [0, 0, tip_height]}            # the mouth, Z along the axis

links:
  body:
    joint: {name: free, type: free}
    shapes:
      body:     {cylinder: [radius, main], xyz: [0, 0, main / 2], color: green,
                 mass_kg: 0.85 * mass, friction: friction, condim: 4}
      shoulder: {cylinder: [(radius + neck_radius) / 2, shoulder], xyz: [0, 0, main + shoulder / 2],
                 color: green, mass_kg: 0.08 * mass, friction: friction, condim: 4}
      neck:     {cylinder: [neck_radius, neck_height], xyz: [0, 0, body_height + neck_height / 2],
                 color: green, mass_kg: 0.07 * mass, friction: friction, condim: 4}
      mouth:    {cylinder: [neck_radius * 1.05, 0.004], xyz: [0, 0, tip_height - 0.002],
                 color: cap, role: visual}

symmetry: {axis: z}
