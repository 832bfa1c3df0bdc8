# A mug: a loose object, a cylinder with a U-shaped handle. Format: docs/object-templates.md.
# Frame: origin at the bottom centre, the handle on +X, +Z up.
class: _mug
description: >
  An empty ceramic mug. The body is a solid cylinder for contact (a grasp closes on its wall;
  nothing is poured), 90% of the mass; the handle (a U of three bars) carries the rest.
  Ceramic on wood slides at a friction coefficient of about 0.5-0.7; the gripper's rubber
  pads set their own.

parameters:
  radius:   {default: 0.035, min: 0.015, max: 0.07, unit: m, doc: outer radius}
  height:   {default: 0.10, min: 0.03, max: 0.25, unit: m}
  mass:     {default: 0.25, min: 0.02, max: 2.0, unit: kg}
  friction: {default: 0.6, min: 0.05, max: 2.0, doc: sliding friction of the glaze}

derived:
  bar: 0.005                # half thickness of the handle's bars
  reach: 0.032              # how far the handle stands out
  handle_lo: 0.25 * height
  handle_hi: 0.8 * height

colors:
  red: [0.75, 0.08, 0.08]
  inside: [0.25, 0.03, 0.03]

links:
  body:
    joint: {name: free, type: free}
    shapes:
      wall:    {cylinder: [radius, height], xyz: [0, 0, height / 2], color: red,
                mass_kg: 0.9 * mass, friction: friction, condim: 4}
      inside:  {cylinder: [0.85 * radius, 0.002], xyz: [0, 0, height - 0.0005], color: inside,
                role: visual}
      handle0: {box: [reach, 2 * bar, 2 * bar], xyz: [radius + reach / 2 - 0.003, 0, handle_lo],
                color: red, mass_kg: 0.03 * mass, friction: friction}
      handle1: {box: [reach, 2 * bar, 2 * bar], xyz: [radius + reach / 2 - 0.003, 0, handle_hi],
                color: red, mass_kg: 0.03 * mass, friction: friction}
      handle2: {box: [2 * bar, 2 * bar, handle_hi - handle_lo + 2 * bar],
                xyz: [radius + reach - 0.003, 0, (handle_lo + handle_hi) / 2], color: red,
                mass_kg: 0.04 * mass, friction: friction}

symmetry: {axis: z, except: [handle0, handle1, handle2]}
