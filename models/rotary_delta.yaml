# Rotary (Clavel) delta robot: three motors on the base turn upper arms in vertical planes at
# φ_i = 0°, 120°, 240°; each elbow drives the platform through a parallelogram of two forearm
# rods of length L_b, which keeps the platform parallel to the base (it only translates).
# Frame: origin at the centre of the base, Z up, leg 1's plane the XZ plane; u_i = (cos φ_i,
# sin φ_i, 0) points from the centre to shoulder i, t_i = (−sin φ_i, cos φ_i, 0) = Z × u_i is
# shoulder i's axis. Shoulder angle θ_i = 0: the upper arm horizontal, pointing outwards; θ_i > 0:
# the arm turned down (rotation by θ_i about t_i takes u_i to cos θ_i u_i − sin θ_i Z).
# Geometry of a mid-size pick-and-place delta; masses assumed. SI units throughout.
name: rotary_delta
description: Rotary (Clavel) delta, three revolute actuators, forearm parallelograms, translating platform.
references:
  source: "the classic rotary delta of R. Clavel (parallelogram forearms, a translating platform)"
  kernels:
    inverse_kinematics: per leg the elbow's circle (radius L_a about the shoulder axis) meets the sphere of radius L_b about the platform joint
    forward_kinematics: the three spheres of radius L_b about the elbows, intersected

parameters:
  - {name: R_b, value: 0.2,   unit: m,      doc: base radius (centre of the base to each shoulder axis)}
  - {name: r_p, value: 0.05,  unit: m,      doc: platform radius (platform centre to each forearm pair's platform joint)}
  - {name: L_a, value: 0.3,   unit: m,      doc: upper arm length (shoulder axis to elbow)}
  - {name: L_b, value: 0.8,   unit: m,      doc: forearm length (elbow to platform joint; the parallelogram's long side)}
  - {name: m_a, value: 0.4,   unit: kg,     doc: mass of one upper arm}
  - {name: d_a, value: 0.15,  unit: m,      doc: distance of an upper arm's mass centre from its shoulder axis along the arm}
  - {name: I_a, value: 0.012, unit: kg m^2, doc: moment of inertia of one upper arm about its shoulder axis (a uniform rod m_a L_a²/3)}
  - {name: m_f, value: 0.05,  unit: kg,     doc: mass of one forearm rod (two per parallelogram; six in all)}
  - {name: m_p, value: 0.3,   unit: kg,     doc: mass of the platform (with its payload)}
  - {name: g,   value: 9.81,  unit: m/s^2,  doc: gravitational acceleration}

coordinates:
  actuated:   # shoulder angles, down from the horizontal
    - {name: th1, unit: rad, home: 0.41779625358437866, doc: shoulder angle of leg 1 (home puts the platform centre at z = -0.8 on the axis)}
    - {name: th2, unit: rad, home: 0.41779625358437866, doc: shoulder angle of leg 2}
    - {name: th3, unit: rad, home: 0.41779625358437866, doc: shoulder angle of leg 3}
  dependent:  # platform centre P
    - {name: x, unit: m, home: 0,    doc: platform centre P along X}
    - {name: y, unit: m, home: 0,    doc: platform centre P along Y}
    - {name: z, unit: m, home: -0.8, doc: platform centre P along Z (below the base)}

definitions:
  # cos φ_i, sin φ_i of the legs' planes
  c1: 1
  s1: 0
  c2: -1/2
  s2: sqrt(3)/2
  c3: -1/2
  s3: -sqrt(3)/2
  # an upper arm's inertia about its mass centre, from the one about the shoulder (Steiner)
  I_c: I_a - m_a*d_a^2

frames:
  # the upper arms: about shoulder i's axis t_i by θ_i (body axes = world axes at θ_i = 0)
  arm1: {origin: [R_b*c1, R_b*s1, 0], rotation: {axis: [-s1, c1, 0], angle: th1}}
  arm2: {origin: [R_b*c2, R_b*s2, 0], rotation: {axis: [-s2, c2, 0], angle: th2}}
  arm3: {origin: [R_b*c3, R_b*s3, 0], rotation: {axis: [-s3, c3, 0], angle: th3}}

points:
  # elbows: L_a along the arm from the shoulder
  E1: {frame: arm1, at: [L_a*c1, L_a*s1, 0]}
  E2: {frame: arm2, at: [L_a*c2, L_a*s2, 0]}
  E3: {frame: arm3, at: [L_a*c3, L_a*s3, 0]}
  # the forearm pairs' joints on the platform: r_p along u_i from P
  P:  [x, y, z]
  P1: [x + r_p*c1, y + r_p*s1, z]
  P2: [x + r_p*c2, y + r_p*s2, z]
  P3: [x + r_p*c3, y + r_p*s3, z]

constraints:   # each parallelogram keeps |P_i − E_i| = L_b
  - {distance: [E1, P1], length: L_b}
  - {distance: [E2, P2], length: L_b}
  - {distance: [E3, P3], length: L_b}

# Upper arms: rigid bodies turning about their shoulder axes, mass centre d_a along the arm, a
# slender rod's inertia I_c (t_i t_iᵀ + Z Zᵀ) about it (none about the arm's own axis). Forearm
# pairs: links of two rods, half of their mass at each end (lumped). The platform: a point mass.
link_model: lumped
bodies:
  - {name: arm1, rigid: arm1, centre: [d_a*c1, d_a*s1, 0], mass: m_a,
     inertia: [[I_c*s1^2, -I_c*s1*c1, 0], [-I_c*s1*c1, I_c*c1^2, 0], [0, 0, I_c]]}
  - {name: arm2, rigid: arm2, centre: [d_a*c2, d_a*s2, 0], mass: m_a,
     inertia: [[I_c*s2^2, -I_c*s2*c2, 0], [-I_c*s2*c2, I_c*c2^2, 0], [0, 0, I_c]]}
  - {name: arm3, rigid: arm3, centre: [d_a*c3, d_a*s3, 0], mass: m_a,
     inertia: [[I_c*s3^2, -I_c*s3*c3, 0], [-I_c*s3*c3, I_c*c3^2, 0], [0, 0, I_c]]}
  - {name: forearms1, link: [E1, P1], mass: 2*m_f}
  - {name: forearms2, link: [E2, P2], mass: 2*m_f}
  - {name: forearms3, link: [E3, P3], mass: 2*m_f}
  - {name: platform, point_mass: P, mass: m_p}
gravity: [0, 0, -g]

inverse_kinematics:
  # Γ_i = A_i cos θ_i + B_i sin θ_i + C_i: θ_i = atan2(B_i, A_i) + acos(−C_i/√(A_i² + B_i²)),
  # the elbow outside the line from the shoulder to the platform joint (the usual assembly)
  branch: {th1: +, th2: +, th3: +}

forward_kinematics:
  max_iterations: 20
  tolerance: 1e-10        # m, on the Newton step (double)
  tolerance_float: 1e-5   # m, the same for float
  # Without a warm start: the three spheres about the elbows intersected in closed form (their
  # differences are affine in x, y, z); the platform hangs below the elbows (the smaller root).
  closed_form: {free: z, branch: -}
