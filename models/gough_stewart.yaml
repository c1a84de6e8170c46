# A Gough–Stewart platform, 6-UPS: six prismatic legs of actuated length L_i from universal joints
# B_i on the base to spherical joints P_i on a rigid platform, written with
# `distance: [B_i, P_i], length: L_i`. Z up, gravity along −Z. The classic geometry: the base
# joints in three pairs on a circle of radius R_b, at 120° k ∓ 15° (k = 0, 1, 2), the platform
# joints in three pairs on a circle of radius r_p of the platform's frame, at 60° + 120° k ∓ 15°,
# each leg crossing to the platform pair beside its base pair (leg 2k+1 from 120° k − 15° to
# 120° k − 45°, leg 2k+2 from 120° k + 15° to 120° k + 45°). The pose (x, y, z, yaw, pitch,
# roll) of the platform, R = Rz(yaw) Ry(pitch) Rx(roll), is dependent; home is the platform
# level and centred at height h_0 (a definition of no kernel: the home values below).
# Masses: the platform a rigid body (a thin disc of radius r_p: I_xx = I_yy = m r²/4,
# I_zz = m r²/2); each leg a lumped link of mass m_leg — half of it at the base joint, which
# does not move, and half riding with the platform joint (the moving part of the actuator).
name: gough_stewart
description: Gough–Stewart platform (6-UPS), actuated leg lengths, rigid platform
references:
  source: "the Gough–Stewart platform (6-UPS), the textbook spatial parallel manipulator; no paper"
  kernels:
    inverse_kinematics: L_i = |P_i − B_i|, the closure solved for the leg lengths

parameters:
  - {name: R_b,   value: 0.5,   unit: m,      doc: radius of the circle of the base joints}
  - {name: r_p,   value: 0.3,   unit: m,      doc: radius of the circle of the platform joints}
  - {name: m_p,   value: 10,    unit: kg,     doc: platform mass}
  - {name: I_pxy, value: 0.225, unit: kg m^2, doc: platform moment of inertia about its X and Y axes (m_p r_p²/4)}
  - {name: I_pz,  value: 0.45,  unit: kg m^2, doc: platform moment of inertia about its Z axis (m_p r_p²/2)}
  - {name: m_leg, value: 1,     unit: kg,     doc: mass of one leg (lumped - half at each end)}
  - {name: g,     value: 9.81,  unit: m/s^2,  doc: gravitational acceleration (along −Z)}

coordinates:
  actuated:   # sqrt(0.98 − 0.15 sqrt(3)) = 0.8486414901857371: every leg's length at home
    - {name: L1, unit: m, home: 0.8486414901857371, doc: length of leg 1 from B1 to P1}
    - {name: L2, unit: m, home: 0.8486414901857371, doc: length of leg 2 from B2 to P2}
    - {name: L3, unit: m, home: 0.8486414901857371, doc: length of leg 3 from B3 to P3}
    - {name: L4, unit: m, home: 0.8486414901857371, doc: length of leg 4 from B4 to P4}
    - {name: L5, unit: m, home: 0.8486414901857371, doc: length of leg 5 from B5 to P5}
    - {name: L6, unit: m, home: 0.8486414901857371, doc: length of leg 6 from B6 to P6}
  dependent:
    - {name: x,     unit: m,   home: 0,   doc: platform centre along X}
    - {name: y,     unit: m,   home: 0,   doc: platform centre along Y}
    - {name: z,     unit: m,   home: 0.8, doc: platform centre along Z (up)}
    - {name: yaw,   unit: rad, home: 0,   doc: platform rotation R = Rz(yaw) Ry(pitch) Rx(roll)}
    - {name: pitch, unit: rad, home: 0,   doc: second Z-Y-X angle}
    - {name: roll,  unit: rad, home: 0,   doc: third Z-Y-X angle}

definitions:   # cos and sin of the joints' angles on their circles
  cb1: cos(-pi/12)
  sb1: sin(-pi/12)
  cb2: cos(pi/12)
  sb2: sin(pi/12)
  cb3: cos(7*pi/12)
  sb3: sin(7*pi/12)
  cb4: cos(3*pi/4)
  sb4: sin(3*pi/4)
  cb5: cos(5*pi/4)
  sb5: sin(5*pi/4)
  cb6: cos(17*pi/12)
  sb6: sin(17*pi/12)
  cp1: cos(-pi/4)
  sp1: sin(-pi/4)
  cp2: cos(pi/4)
  sp2: sin(pi/4)
  cp3: cos(5*pi/12)
  sp3: sin(5*pi/12)
  cp4: cos(11*pi/12)
  sp4: sin(11*pi/12)
  cp5: cos(13*pi/12)
  sp5: sin(13*pi/12)
  cp6: cos(19*pi/12)
  sp6: sin(19*pi/12)

frames:
  platform: {origin: [x, y, z], rotation: {zyx: [yaw, pitch, roll]}}

points:
  B1: [R_b*cb1, R_b*sb1, 0]
  B2: [R_b*cb2, R_b*sb2, 0]
  B3: [R_b*cb3, R_b*sb3, 0]
  B4: [R_b*cb4, R_b*sb4, 0]
  B5: [R_b*cb5, R_b*sb5, 0]
  B6: [R_b*cb6, R_b*sb6, 0]
  P1: {frame: platform, at: [r_p*cp1, r_p*sp1, 0]}
  P2: {frame: platform, at: [r_p*cp2, r_p*sp2, 0]}
  P3: {frame: platform, at: [r_p*cp3, r_p*sp3, 0]}
  P4: {frame: platform, at: [r_p*cp4, r_p*sp4, 0]}
  P5: {frame: platform, at: [r_p*cp5, r_p*sp5, 0]}
  P6: {frame: platform, at: [r_p*cp6, r_p*sp6, 0]}

constraints:   # each leg's length is its actuated coordinate
  - {distance: [B1, P1], length: L1}
  - {distance: [B2, P2], length: L2}
  - {distance: [B3, P3], length: L3}
  - {distance: [B4, P4], length: L4}
  - {distance: [B5, P5], length: L5}
  - {distance: [B6, P6], length: L6}

bodies:
  - {name: platform, rigid: platform, mass: m_p, inertia: [I_pxy, I_pxy, I_pz], group: platform}
  - {name: leg1, link: [B1, P1], mass: m_leg, group: legs}
  - {name: leg2, link: [B2, P2], mass: m_leg, group: legs}
  - {name: leg3, link: [B3, P3], mass: m_leg, group: legs}
  - {name: leg4, link: [B4, P4], mass: m_leg, group: legs}
  - {name: leg5, link: [B5, P5], mass: m_leg, group: legs}
  - {name: leg6, link: [B6, P6], mass: m_leg, group: legs}
gravity: [0, 0, -g]

inverse_kinematics:
  branch: {L1: +, L2: +, L3: +, L4: +, L5: +, L6: +}   # a length is positive

forward_kinematics:   # Newton from the home pose (or a warm start)
  max_iterations: 30
  tolerance: 1e-12
  tolerance_float: 1e-5
