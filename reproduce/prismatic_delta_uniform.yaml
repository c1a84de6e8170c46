# models/prismatic_delta.yaml with uniform rods (link_model: uniform), for reproduce/prismatic_delta.cpp.
# Prismatic (linear) delta robot — Colombo & Lentini, "Prismatic Delta Robot: A Lagrangian
# Approach" (paper 001). Three carts slide on vertical rails at the corners B1 B2 B3 of the
# base triangle; each drives the platform through a parallelogram of two rods of length l.
# Frame: origin at the centre of the base, X from B1 to B2, Y towards B3, Z up (paper, §2).
# Default geometry: Anycubic Kossel (rod 218 mm, delta radius (s_B − s_P)/√3 = 97 mm); the
# paper gives none. SI units throughout.
name: prismatic_delta_uniform
description: Linear delta (delta 3D printer), paper 001 (Colombo & Lentini).
references:   # printed in the generated headers: where each kernel's equations are in the paper
  source: "paper 001: Colombo & Lentini, Prismatic Delta Robot: A Lagrangian Approach"
  kernels:
    closure: paper 001, eq. 2
    jacobians: paper 001, eq. 3
    inverse_kinematics: paper 001, eq. 6
    forward_kinematics: paper 001, eq. 2
    inverse_velocity: paper 001, eq. 7
    forward_velocity: paper 001, eq. 4
    inverse_acceleration: paper 001, eq. 8, its sign of w corrected
    forward_acceleration: paper 001, eq. 5
    inverse_dynamics: paper 001, eqs. 9–12
    inverse_dynamics_task: paper 001, eqs. 6–8 and 13–14
    static_forces: paper 001, eq. 15
    power: paper 001, eq. 20
    rod_tension: paper 001, eq. 13

parameters:
  - {name: s_B,    value: 0.218, unit: m,     doc: side of the base triangle B1 B2 B3}
  - {name: s_P,    value: 0.050, unit: m,     doc: side of the platform triangle P1 P2 P3}
  - {name: l,      value: 0.218, unit: m,     doc: rod length (long side of each parallelogram)}
  - {name: PQ,     value: 0.030, unit: m,     doc: nozzle Q below the platform centre P}
  - {name: m_cart, value: 0.25,  unit: kg,    doc: mass of one cart}
  - {name: m_link, value: 0.02,  unit: kg,    doc: mass of one rod (six in all)}
  - {name: m_plat, value: 0.5,   unit: kg,    doc: mass of the platform}
  - {name: g,      value: 9.81,  unit: m/s^2, doc: gravitational acceleration}

coordinates:
  actuated:   # cart heights along Z (paper: q1 q2 q3)
    - {name: q1, unit: m, home: 0.22523, doc: height of cart 1 (point A1)}
    - {name: q2, unit: m, home: 0.22523, doc: height of cart 2 (point A2)}
    - {name: q3, unit: m, home: 0.22523, doc: height of cart 3 (point A3)}
  dependent:  # platform centre P
    - {name: x, unit: m, home: 0, doc: platform centre P along X}
    - {name: y, unit: m, home: 0, doc: platform centre P along Y}
    - {name: z, unit: m, home: 0.03, doc: platform centre P along Z (z = PQ puts the nozzle on the bed)}

definitions:
  h: sqrt(3)/6   # the inradius of an equilateral triangle per unit side

points:
  # carts: above the base corners B_i, at height q_i
  A1: [-s_B/2, -h*s_B,   q1]
  A2: [ s_B/2, -h*s_B,   q2]
  A3: [ 0,      2*h*s_B, q3]
  # platform joints: the same pattern with side s_P around P
  P:  [x, y, z]
  P1: [x - s_P/2, y - h*s_P,   z]
  P2: [x + s_P/2, y - h*s_P,   z]
  P3: [x,         y + 2*h*s_P, z]

constraints:   # paper 001, eq. 2: each parallelogram keeps |P_i − A_i| = l
  - {distance: [A1, P1], length: l}
  - {distance: [A2, P2], length: l}
  - {distance: [A3, P3], length: l}

# Lumped masses of the paper's Fig. 2: each rod's mass split in halves at its ends. Each leg
# is one link of two rods. Write `link_model: uniform` for slender uniform rods instead.
link_model: uniform
bodies:
  - {name: cart1, point_mass: A1, mass: m_cart}
  - {name: cart2, point_mass: A2, mass: m_cart}
  - {name: cart3, point_mass: A3, mass: m_cart}
  - {name: leg1, link: [A1, P1], mass: 2*m_link}
  - {name: leg2, link: [A2, P2], mass: 2*m_link}
  - {name: leg3, link: [A3, P3], mass: 2*m_link}
  - {name: platform, point_mass: P, mass: m_plat}
gravity: [0, 0, -g]

# The paper's Jacobians (eq. 3): J_x = ½ ∂Γ/∂(x,y,z), J_q = −½ ∂Γ/∂(q1,q2,q3).
jacobians:
  dependent: {name: J_x, scale: 1/2}
  actuated:  {name: J_q, scale: -1/2}

inverse_kinematics:
  branch: {q1: +, q2: +, q3: +}   # carts above the platform: q_i = z + √(l² − …) (eq. 6)

forward_kinematics:
  max_iterations: 20
  tolerance: 1e-10        # m, on the Newton step (double)
  tolerance_float: 1e-5   # m, the same for float
  # Without a warm start: the three-spheres intersection in closed form. The closure equations
  # differ by affine terms, which give x and y as functions of z; the platform hangs below the
  # carts (the smaller root). A warm start runs Newton from it instead.
  closed_form: {free: z, branch: -}

# Exact derivatives with respect to parameters (<kernel>_sensitivity kernels): how the pose and
# the joints move with the geometry (calibration), and the forces with the masses (a regressor
# for identification; Q is linear in the masses).
sensitivities:
  forward_kinematics: [s_B, s_P, l]
  inverse_kinematics: [s_B, s_P, l]
  inverse_dynamics_joint: [m_cart, m_link, m_plat]
