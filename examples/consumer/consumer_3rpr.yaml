# The consumer example's own model: models/planar_3rpr.yaml renamed (consumer_3rpr) with a
# base circle of R_b = 0.4 m instead of 0.5 m. At the centred pose the three legs then have
# length sqrt(0.13) (e.g. leg 1: B1 = (0, 0.4), P1 = (0.05*sqrt(3), 0.05), 0.0075 + 0.1225).
name: consumer_3rpr
description: planar 3-RPR parallel manipulator in a vertical plane, actuated leg lengths, rigid platform
references:
  source: "a planar 3-RPR parallel manipulator (the textbook example of planar parallel robots); no paper"
  kernels:
    inverse_kinematics: L_i = |P_i − B_i|, the closure solved for the leg lengths

parameters:
  - {name: R_b,   value: 0.4,  unit: m,      doc: radius of the circle of the base pivots}
  - {name: r_p,   value: 0.1,  unit: m,      doc: circumradius of the platform's joints}
  - {name: m_p,   value: 1.5,  unit: kg,     doc: platform mass}
  - {name: I_p,   value: 0.004, unit: kg m^2, doc: platform moment of inertia about its centre and Z}
  - {name: m_leg, value: 0.4,  unit: kg,     doc: mass of one leg (lumped - half at each end)}
  - {name: g,     value: 9.81, unit: m/s^2,  doc: gravitational acceleration (along −Y)}

coordinates:
  actuated:   # sqrt(0.13) = 0.360555127546399: the leg length at the home pose
    - {name: L1, unit: m, home: 0.360555127546399, doc: length of leg 1 from B1 to P1}
    - {name: L2, unit: m, home: 0.360555127546399, doc: length of leg 2 from B2 to P2}
    - {name: L3, unit: m, home: 0.360555127546399, doc: length of leg 3 from B3 to P3}
  dependent:
    - {name: x,   unit: m,   home: 0, doc: platform centre along X}
    - {name: y,   unit: m,   home: 0, doc: platform centre along Y (up)}
    - {name: phi, unit: rad, home: 0, doc: platform rotation about Z}

definitions:
  c30: sqrt(3)/2   # cos 30°
  s30: 1/2         # sin 30°

frames:
  platform: {origin: [x, y, 0], rotation: {axis: [0, 0, 1], angle: phi}}

points:
  B1: [0, R_b, 0]
  B2: [-R_b*c30, -R_b*s30, 0]
  B3: [R_b*c30, -R_b*s30, 0]
  P1: {frame: platform, at: [r_p*c30, r_p*s30, 0]}
  P2: {frame: platform, at: [-r_p*c30, r_p*s30, 0]}
  P3: {frame: platform, at: [0, -r_p, 0]}

constraints:   # each leg's length is its actuated coordinate
  - {distance: [B1, P1], length: L1}
  - {distance: [B2, P2], length: L2}
  - {distance: [B3, P3], length: L3}

bodies:
  - {name: platform, rigid: platform, mass: m_p, inertia: [I_p/2, I_p/2, I_p], group: platform}
  - {name: leg1, link: [B1, P1], mass: m_leg, group: legs}
  - {name: leg2, link: [B2, P2], mass: m_leg, group: legs}
  - {name: leg3, link: [B3, P3], mass: m_leg, group: legs}
gravity: [0, -g, 0]

inverse_kinematics:
  branch: {L1: +, L2: +, L3: +}   # a length is positive

forward_kinematics:   # Newton from the home pose (or a warm start)
  max_iterations: 30
  tolerance: 1e-12
  tolerance_float: 1e-5
