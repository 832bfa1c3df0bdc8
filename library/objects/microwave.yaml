# The microwave of the kitchen demos: a cavity behind a hinged door held shut by a latch that
# a spring-loaded push button releases. Format: docs/object-templates.md.
#
# Frame: origin at the bottom centre, +X out through the door, the control panel (with the
# button) on +Y, the hinge on the door's -Y edge, +Z up.
class: _microwave
description: >
  A countertop microwave. The door hangs on a hinge with a torsion spring that opens it to
  its stop at door_open_angle and holds it there; pushed shut, it latches. The latch lets go
  when the button has travelled 95% of its stroke and catches a door that had opened past
  10 degrees when it comes back within 1.5 degrees with the button released. The button's
  spring is preloaded to 30% of open_button_force and reaches all of it at full stroke.

parameters:
  width:             {default: 0.50, min: 0.30, max: 0.90, unit: m, doc: along Y}
  depth:             {default: 0.36, min: 0.20, max: 0.70, unit: m, doc: along X}
  height:            {default: 0.30, min: 0.15, max: 0.60, unit: m}
  wall:              {default: 0.015, min: 0.004, max: 0.04, unit: m, doc: wall thickness}
  panel_width:       {default: 0.13, min: 0.06, max: 0.25, unit: m, doc: control panel on +Y}
  door_thickness:    {default: 0.02, min: 0.008, max: 0.05, unit: m}
  door_mass:         {default: 0.8, min: 0.1, max: 5.0, unit: kg}
  door_open_angle:   {default: 1.6580627893946132, min: 0.5, max: 2.8, unit: rad,
                      doc: the stop of the open door (95 degrees)}
  door_torque_shut:  {default: 0.35, min: 0.0, max: 5.0, unit: N m, doc: "spring torque, door shut"}
  door_torque_open:  {default: 0.12, min: 0.0, max: 5.0, unit: N m, doc: spring torque at the stop}
  open_button_force: {default: 4.0, min: 0.5, max: 40.0, unit: N,
                      doc: force that presses the button home (the latch lets go at ~97%)}
  button_stroke:     {default: 0.006, min: 0.001, max: 0.03, unit: m, doc: travel of the button}
  button_radius:     {default: 0.012, min: 0.004, max: 0.04, unit: m}
  button_protrusion: {default: 0.010, min: 0.002, max: 0.04, unit: m,
                      doc: the face in front of the panel at rest}

derived:
  y_panel: width / 2 - panel_width           # the divider's +Y face
  panel_y: (y_panel + width / 2) / 2         # centre line of the panel
  door_length: y_panel + width / 2
  door_k: (door_torque_shut - door_torque_open) / door_open_angle   # N m / rad
  button_k: 0.7 * open_button_force / button_stroke                 # N / m
  button_depth: button_protrusion + button_stroke
  cavity_x0: -depth / 2 + wall
  cavity_x1: depth / 2
  cavity_y0: -width / 2 + wall
  cavity_y1: y_panel - wall
  cavity_z0: wall
  cavity_z1: height - wall

colors:
  shell: [0.86, 0.86, 0.84]
  panel: [0.20, 0.20, 0.22]
  door: [0.30, 0.30, 0.32]
  glass: [0.08, 0.10, 0.12]
  button: [0.10, 0.65, 0.25]

frames:
  # The button's face at rest, +Z out of the panel. A world file's button_contact (in the
  # microwave's own frame) moves the button there.
  button_contact: {xyz: [depth / 2 + button_protrusion, panel_y, height / 3], rpy: [0, pi / 2, 0]}
  cavity: {xyz: [0, (cavity_y0 + cavity_y1) / 2, cavity_z0]}

links:
  body:
    shapes:
      bottom:  {box: [depth, width, wall], xyz: [0, 0, wall / 2], color: shell}
      top:     {box: [depth, width, wall], xyz: [0, 0, height - wall / 2], color: shell}
      back:    {box: [wall, width, height], xyz: [-depth / 2 + wall / 2, 0, height / 2], color: shell}
      left:    {box: [depth, wall, height], xyz: [0, -width / 2 + wall / 2, height / 2], color: shell}
      divider: {box: [depth, wall, height], xyz: [0, y_panel - wall / 2, height / 2], color: shell}
      panel:   {box: [depth, panel_width, height - 2 * wall], xyz: [0, panel_y, height / 2],
                color: panel}
  door:
    parent: body
    xyz: [depth / 2 + door_thickness, -width / 2, 0]
    joint:
      name: door_hinge
      type: hinge
      axis: [0, 0, -1]                 # a positive angle opens the door
      range: [0, door_open_angle]
      stiffness: door_k
      preload: door_torque_shut        # the spring's torque with the door shut (opens it)
      damping: 0.08
      armature: 0.002
      stop_time_constant_s: 0.005      # a stiff stop (2.5 physics steps)
    shapes:
      door_panel: {box: [door_thickness, door_length, height - 0.004],
                   xyz: [-door_thickness / 2, door_length / 2, height / 2],
                   color: door, mass_kg: door_mass}
      window:     {box: [0.002, door_length - 0.08, height - 0.1],
                   xyz: [0.0005, door_length / 2, height / 2], color: glass, role: visual}
  button:
    parent: body
    frame: button_contact              # the face at rest; pressed along the frame's -Z
    align: z
    joint:
      name: button_slide
      type: slide
      axis: [0, 0, -1]
      range: [0, button_stroke]
      stiffness: button_k
      preload: -0.3 * open_button_force    # pushes the button out, 30% of the force at rest
      damping: 0.5
      armature: 0.05
      stop_time_constant_s: 0.005
    shapes:
      button_cap: {cylinder: [button_radius, button_depth], xyz: [0, 0, -button_depth / 2],
                   color: button, mass_kg: 0.01, friction: [0.8, 0.005, 0.0001]}

mechanisms:
  latch:
    type: latch
    joint: door_hinge
    release: button_slide
    release_at: 0.95 * button_stroke
    rearm_below: 0.5 * button_stroke
    arm_above: radians(10)
    catch_below: radians(1.5)

facts:
  enclosed:
    holds: latch or door_hinge < 0.1
    if_true: {joints: {door_hinge: 0}, latched: {latch: true}}
    if_false: {joints: {door_hinge: door_open_angle}, latched: {latch: false}}

supports:
  cavity_floor: {link: body, x_m: [cavity_x0, cavity_x1], y_m: [cavity_y0, cavity_y1],
                 z_m: cavity_z0}

regions:
  cavity: {link: body, min_m: [cavity_x0, cavity_y0, cavity_z0 - 0.01],
           max_m: [cavity_x1, cavity_y1, cavity_z1]}

symmetry: {}       # none: the door and the panel fix every axis
