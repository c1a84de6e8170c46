# The prismatic (linear) delta of models/prismatic_delta.yaml with the geometry errors delta
# printer firmware calibrates (issue 16): per-tower angle and radius offsets, per-tower rod
# length trims, endstop offsets and a bed tilt. At zero trims every kernel equals the symmetric
# model's (tests/prismatic_delta_calibrated/test_zero_trims.cpp). SI units (angles in radians).
#
# Conventions (docs/calibration.md):
# - Tower i stands at angle θ_i + da_i (θ = 210°, 330°, 90°: the symmetric model's B1 B2 B3) at
#   radius s_B/√3 + dr_i from the origin; its rods are l + dl_i long.
# - The actuated coordinates q_i are the firmware's carriage positions: the height above the
#   origin the firmware believes carriage i is at, counted from its endstop (homed height minus
#   the travel since homing). The carriage really is at q_i + e_i: e_i is the endstop's error.
# - Bed tilt: the bed is the plane Z = tilt_x X + tilt_y Y of the tower frame. The dependent
#   coordinate z is the platform centre's height above that plane, measured along Z, so the
#   platform centre is at Z = z + tilt_x x + tilt_y y, and the nozzle's height above the bed is
#   z − PQ (the nozzle hangs PQ below the platform centre; the effector stays parallel to the
#   towers' base, not to the bed).
name: prismatic_delta_calibrated
description: Linear delta with per-tower angle, radius, rod-length and endstop trims and a tilted bed (issue 16).
references:
  source: "paper 001: Colombo & Lentini, Prismatic Delta Robot: A Lagrangian Approach; trims as delta firmware (RepRapFirmware, Marlin) calibrates them"
  kernels:
    closure: paper 001, eq. 2, with per-tower positions, rod lengths, endstops and a tilted bed
    inverse_kinematics: paper 001, eq. 6, likewise
    forward_kinematics: paper 001, eq. 2, likewise

parameters:
  - {name: s_B,    value: 0.218, unit: m,     doc: side of the nominal base triangle B1 B2 B3}
  - {name: s_P,    value: 0.050, unit: m,     doc: side of the platform triangle P1 P2 P3}
  - {name: l,      value: 0.218, unit: m,     doc: nominal rod length}
  - {name: PQ,     value: 0.030, unit: m,     doc: nozzle Q below the platform centre P}
  - {name: m_cart, value: 0.25,  unit: kg,    doc: mass of one cart}
  - {name: m_link, value: 0.02,  unit: kg,    doc: mass of one rod (six in all)}
  - {name: m_plat, value: 0.5,   unit: kg,    doc: mass of the platform}
  - {name: g,      value: 9.81,  unit: m/s^2, doc: gravitational acceleration}
  - {name: da1,    value: 0, unit: rad, doc: angle offset of tower 1 (counter-clockwise seen from above)}
  - {name: da2,    value: 0, unit: rad, doc: angle offset of tower 2}
  - {name: da3,    value: 0, unit: rad, doc: angle offset of tower 3}
  - {name: dr1,    value: 0, unit: m,   doc: radius offset of tower 1 (outwards)}
  - {name: dr2,    value: 0, unit: m,   doc: radius offset of tower 2}
  - {name: dr3,    value: 0, unit: m,   doc: radius offset of tower 3}
  - {name: dl1,    value: 0, unit: m,   doc: rod length trim of leg 1 (its rods are l + dl1)}
  - {name: dl2,    value: 0, unit: m,   doc: rod length trim of leg 2}
  - {name: dl3,    value: 0, unit: m,   doc: rod length trim of leg 3}
  - {name: e1,     value: 0, unit: m,   doc: endstop offset of tower 1 (carriage 1 is at q1 + e1)}
  - {name: e2,     value: 0, unit: m,   doc: endstop offset of tower 2}
  - {name: e3,     value: 0, unit: m,   doc: endstop offset of tower 3}
  - {name: tilt_x, value: 0, unit: 1,   doc: bed slope along X (the bed is Z = tilt_x X + tilt_y Y)}
  - {name: tilt_y, value: 0, unit: 1,   doc: bed slope along Y}

coordinates:
  actuated:   # the firmware's carriage positions (see the conventions above)
    - {name: q1, unit: m, home: 0.22523, doc: firmware position of carriage 1}
    - {name: q2, unit: m, home: 0.22523, doc: firmware position of carriage 2}
    - {name: q3, unit: m, home: 0.22523, doc: firmware position of carriage 3}
  dependent:  # platform centre P: x, y in the tower frame, z above the tilted bed
    - {name: x, unit: m, home: 0, doc: platform centre P along X}
    - {name: y, unit: m, home: 0, doc: platform centre P along Y}
    - {name: z, unit: m, home: 0.03, doc: platform centre P above the bed along Z (z = PQ puts the nozzle on the bed)}

definitions:
  h: sqrt(3)/6          # the inradius of an equilateral triangle per unit side
  R1: 2*h*s_B + dr1     # tower i's distance from the origin (2 h s_B is the circumradius)
  R2: 2*h*s_B + dr2
  R3: 2*h*s_B + dr3
  ZP: z + tilt_x*x + tilt_y*y   # the platform centre's Z in the tower frame

points:
  A1: [R1*cos(7*pi/6 + da1),  R1*sin(7*pi/6 + da1),  q1 + e1]
  A2: [R2*cos(11*pi/6 + da2), R2*sin(11*pi/6 + da2), q2 + e2]
  A3: [R3*cos(pi/2 + da3),    R3*sin(pi/2 + da3),    q3 + e3]
  P:  [x, y, ZP]
  P1: [x - s_P/2, y - h*s_P,   ZP]
  P2: [x + s_P/2, y - h*s_P,   ZP]
  P3: [x,         y + 2*h*s_P, ZP]

constraints:
  - {distance: [A1, P1], length: l + dl1}
  - {distance: [A2, P2], length: l + dl2}
  - {distance: [A3, P3], length: l + dl3}

link_model: lumped
bodies:
  - {name: cart1, point_mass: A1, mass: m_cart}
  - {name: cart2, point_mass: A2, mass: m_cart}
  - {name: cart3, point_mass: A3, mass: m_cart}
  - {name: leg1, link: [A1, P1], mass: 2*m_link}
  - {name: leg2, link: [A2, P2], mass: 2*m_link}
  - {name: leg3, link: [A3, P3], mass: 2*m_link}
  - {name: platform, point_mass: P, mass: m_plat}
gravity: [0, 0, -g]

jacobians:
  dependent: {name: J_x, scale: 1/2}
  actuated:  {name: J_q, scale: -1/2}

inverse_kinematics:
  branch: {q1: +, q2: +, q3: +}

# The forward kinematics' exact derivatives in every parameter firmware calibrates (and the
# nozzle offset), for `mechgen calibrate` (docs/calibration.md).
sensitivities:
  forward_kinematics: [s_B, s_P, l, PQ, da1, da2, da3, dr1, dr2, dr3, dl1, dl2, dl3, e1, e2, e3, tilt_x, tilt_y]

forward_kinematics:
  max_iterations: 20
  tolerance: 1e-10
  tolerance_float: 1e-5
  closed_form: {free: z, branch: -}
