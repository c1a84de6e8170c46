# A planar five-bar linkage in a vertical plane (X right, Y up, gravity along −Y, all in z = 0):
# two base pivots B_1 = (−d, 0), B_2 = (d, 0) on the X axis, two actuated cranks (proximal
# links) of length L_p at angles th1, th2 from +X (counter-clockwise), their elbows
# E_i = B_i + L_p (cos th_i, sin th_i), and two distal links of equal length L_d meeting at the
# end-effector P = (x, y) (2 DOF). Closures |P − E_i| = L_d.
# Working mode "elbows out": the left elbow left of the line B_1 P, the right elbow right of
# B_2 P (th1 = 129.5°, th2 = 50.5° at home, P = (0, 0.35) m).
# Masses: each crank a rigid body turning about its pivot (mass centre d_c along it, inertia
# I_c about the pivot); each distal link lumped (half its mass at the elbow, half at P); the
# end-effector a point mass. Geometry of a small desktop five-bar; masses assumed. SI units.
name: planar_five_bar
description: planar five-bar linkage in a vertical plane, two actuated cranks, end-effector point mass
references:
  source: "the planar five-bar (2-RRR) parallel manipulator, a textbook example; no paper"
  kernels:
    inverse_kinematics: per leg the elbow on the circle of radius L_p about its base pivot and on the circle of radius L_d about P
    forward_kinematics: the two circles of radius L_d about the elbows, intersected

parameters:
  - {name: d,   value: 0.1,   unit: m,      doc: "half the distance between the base pivots (B_1 = (−d, 0) and B_2 = (d, 0))"}
  - {name: L_p, value: 0.2,   unit: m,      doc: "proximal link (crank) length, base pivot to elbow"}
  - {name: L_d, value: 0.3,   unit: m,      doc: "distal link length, elbow to end-effector (both legs)"}
  - {name: m_c, value: 0.3,   unit: kg,     doc: mass of one crank}
  - {name: d_c, value: 0.1,   unit: m,      doc: "distance of a crank's mass centre from its pivot, along the crank"}
  - {name: I_c, value: 0.004, unit: kg m^2, doc: "moment of inertia of one crank about its pivot (Z axis; a uniform rod m_c L_p²/3)"}
  - {name: m_d, value: 0.1,   unit: kg,     doc: mass of one distal link (lumped - half at each end)}
  - {name: m_e, value: 0.2,   unit: kg,     doc: end-effector mass (with its payload)}
  - {name: g,   value: 9.81,  unit: m/s^2,  doc: gravitational acceleration (along −Y)}

coordinates:
  actuated:   # crank angles from +X, counter-clockwise; home puts P at (0, 0.35)
    - {name: th1, unit: rad, home: 2.2609043109960165, doc: "angle of the left crank (inverse_kinematics returns it minus 2π, see below)"}
    - {name: th2, unit: rad, home: 0.880688342593777,  doc: angle of the right crank}
  dependent:  # the end-effector P
    - {name: x, unit: m, home: 0,    doc: end-effector P along X}
    - {name: y, unit: m, home: 0.35, doc: end-effector P along Y (up)}

definitions:
  # a crank's inertia about its mass centre, from the one about the pivot (Steiner)
  I_g: I_c - m_c*d_c^2

frames:
  # the cranks: about Z through their pivots by th_i (body X along the crank)
  crank1: {origin: [-d, 0, 0], rotation: {axis: [0, 0, 1], angle: th1}}
  crank2: {origin: [d, 0, 0],  rotation: {axis: [0, 0, 1], angle: th2}}

points:
  E1: [-d + L_p*cos(th1), L_p*sin(th1), 0]
  E2: [d + L_p*cos(th2),  L_p*sin(th2), 0]
  P:  [x, y, 0]

constraints:   # the distal links
  - {distance: [E1, P], length: L_d}
  - {distance: [E2, P], length: L_d}

# Cranks: rigid bodies, mass centre d_c along body X, a slender rod's inertia I_g about it (about
# body Y and Z; the planar motion uses only Z). Distal links: lumped. End-effector: a point mass.
link_model: lumped
bodies:
  - {name: crank1, rigid: crank1, centre: [d_c, 0, 0], mass: m_c, inertia: [[0, 0, 0], [0, I_g, 0], [0, 0, I_g]]}
  - {name: crank2, rigid: crank2, centre: [d_c, 0, 0], mass: m_c, inertia: [[0, 0, 0], [0, I_g, 0], [0, 0, I_g]]}
  - {name: distal1, link: [E1, P], mass: m_d}
  - {name: distal2, link: [E2, P], mass: m_d}
  - {name: effector, point_mass: P, mass: m_e}
gravity: [0, -g, 0]

inverse_kinematics:
  # Γ_i = A_i cos th_i + B_i sin th_i + C_i with A_1 = −2 L_p (x + d), A_2 = −2 L_p (x − d),
  # B_i = −2 L_p y:
  # th_i = atan2(B_i, A_i) ± acos(−C_i/√(A_i² + B_i²)); elbows out is − for the left crank, + for
  # the right. atan2(B_i, A_i) is the direction from P to B_i, in (−π, 0) for P above the base,
  # so th1 comes out in (−2π, −π): the home th1 minus 2π. Continuous while P stays above the
  # base (y > 0; atan2's cut is y = 0, P right of the pivot).
  branch: {th1: -, th2: +}

forward_kinematics:
  max_iterations: 20
  tolerance: 1e-10        # m, on the Newton step (double)
  tolerance_float: 1e-5   # m, the same for float
  # The two circles about the elbows intersected in closed form (their difference is affine in
  # x, y): x as an affine function of y, then a quadratic in y; P above the elbows' line (the
  # larger root).
  closed_form: {free: y, branch: +}
