# Cassino Parallel Manipulator (CaPaMan) — Carvalho & Ceccarelli, "The Inverse Dynamics of
# Cassino Parallel Manipulator" (paper 002). Three articulated parallelograms at δ_k = 0°,
# 120°, 240° around the base; each coupler carries a vertical rod CB whose ball joint slides
# freely along the leg's radial axis X_k (the passive prismatic joint SJ, coordinate s_k) and
# holds the movable platform. Geometry reconstructed from eqs. 1 and 7 (docs/capaman.md); data of §4
# in SI units. The platform's inertia is not in the paper: a thin uniform disc of radius r_p is
# assumed (I_xx = I_yy = m r_p²/4, I_zz = m r_p²/2).
name: capaman
description: Cassino Parallel Manipulator, paper 002 (Carvalho & Ceccarelli); platform inertia assumed a disc.
references:   # printed in the generated headers
  source: "paper 002: Carvalho & Ceccarelli, The Inverse Dynamics of Cassino Parallel Manipulator"
  kernels:
    forward_kinematics: the closure of paper 002, eq. 1, solved by Newton
    inverse_dynamics_joint: paper 002, eqs. 3–11, derived again by Lagrange with multipliers, see docs/capaman.md

parameters:
  - {name: b,    value: 0.080,   unit: m,      doc: crank and follower length b_k}
  - {name: h,    value: 0.116,   unit: m,      doc: height of the rod CB on the coupler}
  - {name: c,    value: 0.200,   unit: m,      doc: frame link and coupler length c_k}
  - {name: r_p,  value: 0.1095,  unit: m,      doc: radius of the ball joints on the platform}
  - {name: r_b,  value: 0.1095,  unit: m,      doc: radius of the legs' frame-link midpoints O_k}
  - {name: m,    value: 2.912,   unit: kg,     doc: platform mass}
  - {name: m_b,  value: 0.103,   unit: kg,     doc: crank mass}
  - {name: m_d,  value: 0.103,   unit: kg,     doc: follower mass}
  - {name: m_c,  value: 0.547,   unit: kg,     doc: coupler mass}
  - {name: I_Gb, value: 0.00013, unit: kg m^2, doc: crank moment of inertia about its centre}
  - {name: I_Gd, value: 0.00013, unit: kg m^2, doc: follower moment of inertia about its centre}
  - {name: g,    value: 9.81,    unit: m/s^2,  doc: gravitational acceleration}

coordinates:
  actuated:   # crank angles from Y_k towards Z
    - {name: alpha1, unit: rad, home: 1.5707963267948966, doc: crank angle of leg 1}
    - {name: alpha2, unit: rad, home: 1.5707963267948966, doc: crank angle of leg 2}
    - {name: alpha3, unit: rad, home: 1.5707963267948966, doc: crank angle of leg 3}
  dependent:
    - {name: x, unit: m, home: 0, doc: platform centre H along X}
    - {name: y, unit: m, home: 0, doc: platform centre H along Y}
    - {name: z, unit: m, home: 0.196, doc: platform centre H along Z}
    - {name: yaw, unit: rad, home: 0, doc: platform rotation R = Rz(yaw) Ry(pitch) Rx(roll)}
    - {name: pitch, unit: rad, home: 0, doc: second Z-Y-X angle}
    - {name: roll, unit: rad, home: 0, doc: third Z-Y-X angle}
    - {name: s1, unit: m, home: 0, doc: slide of ball joint 1 along X_1}
    - {name: s2, unit: m, home: 0, doc: slide of ball joint 2 along X_2}
    - {name: s3, unit: m, home: 0, doc: slide of ball joint 3 along X_3}

definitions:   # cos δ_k, sin δ_k of the legs' directions
  cd1: 1
  sd1: 0
  cd2: -1/2
  sd2: sqrt(3)/2
  cd3: -1/2
  sd3: -sqrt(3)/2
  # The direct kinematics in closed form, the forward kinematics' initial guess: eq. 1 as
  # corrected in docs/capaman.md §3, written in the model's Z-Y-X angles and without branches.
  # The ball joints in their leg planes are y_k = b cos α_k, z_k = b sin α_k + h; z = Σ z_k / 3.
  cf_s1: sin(alpha1)
  cf_s2: sin(alpha2)
  cf_s3: sin(alpha3)
  cf_a: b*(cf_s2 + cf_s3 - 2*cf_s1)/3            # z − z_1 = r_p sin(pitch) (= −r_p R31)
  cf_b: b*(cf_s2 - cf_s3)/sqrt(3)                # (z_2 − z_3)/√3 = r_p cos(pitch) sin(roll) (= r_p R32)
  cf_ra: sqrt(r_p^2 - cf_a^2)                    # r_p cos(pitch)
  cf_rab: sqrt(r_p^2 - cf_a^2 - cf_b^2)          # r_p cos(pitch) cos(roll) = r_p R33 ≥ 0: the normal up
  # Σ y_k = (3/2) r_p (R21 − R12), R21 − R12 = sin(yaw) (cos pitch + cos roll) − cos(yaw) sin pitch
  # sin roll; times r_p ra: N sin(yaw − φ) = (2/3) Σ y_k ra, (N cos φ, N sin φ) = (cf_q, cf_p),
  # N = ra (r_p + rab). So yaw = φ + asin(cf_st / (r_p + rab)), the asin's principal branch (eq. 1's:
  # |θ + ψ| ≤ 90°, the one Newton reaches from home): (cf_ny, cf_nx) = ra (r_p + rab)² (sin yaw, cos yaw).
  cf_p: cf_a*cf_b
  cf_q: r_p^2 - cf_a^2 + r_p*cf_rab
  cf_st: 2*b*(cos(alpha1) + cos(alpha2) + cos(alpha3))/3
  cf_ct: sqrt((r_p + cf_rab)^2 - cf_st^2)
  cf_ny: cf_p*cf_ct + cf_q*cf_st
  cf_nx: cf_q*cf_ct - cf_p*cf_st
  # r_p R, R = Rz(yaw) Ry(pitch) Rx(roll): the entries the centre and the slides need (ra² written
  # r_p² − a², and no sin or cos of yaw, to keep these within the loader's degree limit)
  cf_R11: cf_nx/(r_p + cf_rab)^2                         # r_p cos yaw cos pitch
  cf_R21: cf_ny/(r_p + cf_rab)^2                         # r_p sin yaw cos pitch
  cf_R12: (cf_nx*cf_p - cf_ny*cf_rab*r_p)/((r_p^2 - cf_a^2)*(r_p + cf_rab)^2)  # r_p (cos yaw sin pitch sin roll − sin yaw cos roll)
  cf_R22: (cf_ny*cf_p + cf_nx*cf_rab*r_p)/((r_p^2 - cf_a^2)*(r_p + cf_rab)^2)  # r_p (sin yaw sin pitch sin roll + cos yaw cos roll)
  # the closure's Y_3 − Y_2 and Y_1 components: x and y; the slides are X_k·(H + R r_p u_k) − r_b
  cf_x: b*(cos(alpha3) - cos(alpha2))/sqrt(3) + (cf_R11 - cf_R22)/2
  cf_y: b*cos(alpha1) - cf_R21

frames:
  platform: {origin: [x, y, z], rotation: {zyx: [yaw, pitch, roll]}}
  # cranks pivot at O_k − (c/2) Y_k, followers at O_k + (c/2) Y_k; both turn about X_k by α_k
  crank1:    {origin: [r_b*cd1 + c/2*sd1, r_b*sd1 - c/2*cd1, 0], rotation: {axis: [cd1, sd1, 0], angle: alpha1}}
  crank2:    {origin: [r_b*cd2 + c/2*sd2, r_b*sd2 - c/2*cd2, 0], rotation: {axis: [cd2, sd2, 0], angle: alpha2}}
  crank3:    {origin: [r_b*cd3 + c/2*sd3, r_b*sd3 - c/2*cd3, 0], rotation: {axis: [cd3, sd3, 0], angle: alpha3}}
  follower1: {origin: [r_b*cd1 - c/2*sd1, r_b*sd1 + c/2*cd1, 0], rotation: {axis: [cd1, sd1, 0], angle: alpha1}}
  follower2: {origin: [r_b*cd2 - c/2*sd2, r_b*sd2 + c/2*cd2, 0], rotation: {axis: [cd2, sd2, 0], angle: alpha2}}
  follower3: {origin: [r_b*cd3 - c/2*sd3, r_b*sd3 + c/2*cd3, 0], rotation: {axis: [cd3, sd3, 0], angle: alpha3}}

points:
  # ball joint k on the leg: O_k + s_k X_k + b cos α_k Y_k + (b sin α_k + h) Z
  J1: [r_b*cd1 + s1*cd1 - b*cos(alpha1)*sd1, r_b*sd1 + s1*sd1 + b*cos(alpha1)*cd1, b*sin(alpha1) + h]
  J2: [r_b*cd2 + s2*cd2 - b*cos(alpha2)*sd2, r_b*sd2 + s2*sd2 + b*cos(alpha2)*cd2, b*sin(alpha2) + h]
  J3: [r_b*cd3 + s3*cd3 - b*cos(alpha3)*sd3, r_b*sd3 + s3*sd3 + b*cos(alpha3)*cd3, b*sin(alpha3) + h]
  # the same ball joints on the platform: H + R r_p (cos δ_k, sin δ_k, 0)
  H1: {frame: platform, at: [r_p*cd1, r_p*sd1, 0]}
  H2: {frame: platform, at: [r_p*cd2, r_p*sd2, 0]}
  H3: {frame: platform, at: [r_p*cd3, r_p*sd3, 0]}
  # couplers translate: their middles
  C1: [r_b*cd1 - b*cos(alpha1)*sd1, r_b*sd1 + b*cos(alpha1)*cd1, b*sin(alpha1)]
  C2: [r_b*cd2 - b*cos(alpha2)*sd2, r_b*sd2 + b*cos(alpha2)*cd2, b*sin(alpha2)]
  C3: [r_b*cd3 - b*cos(alpha3)*sd3, r_b*sd3 + b*cos(alpha3)*cd3, b*sin(alpha3)]

constraints:   # each ball joint is where the platform's joint is
  - {coincident: [J1, H1]}
  - {coincident: [J2, H2]}
  - {coincident: [J3, H3]}

bodies:   # mass centres at the links' middles (§3.2); rods CB and sliders massless
  - {name: platform, rigid: platform, mass: m, inertia: [m*r_p^2/4, m*r_p^2/4, m*r_p^2/2], group: platform}
  - {name: crank1, rigid: crank1, centre: [-b/2*sd1, b/2*cd1, 0], mass: m_b, group: legs,
     inertia: [[I_Gb*cd1^2, I_Gb*cd1*sd1, 0], [I_Gb*cd1*sd1, I_Gb*sd1^2, 0], [0, 0, 0]]}
  - {name: crank2, rigid: crank2, centre: [-b/2*sd2, b/2*cd2, 0], mass: m_b, group: legs,
     inertia: [[I_Gb*cd2^2, I_Gb*cd2*sd2, 0], [I_Gb*cd2*sd2, I_Gb*sd2^2, 0], [0, 0, 0]]}
  - {name: crank3, rigid: crank3, centre: [-b/2*sd3, b/2*cd3, 0], mass: m_b, group: legs,
     inertia: [[I_Gb*cd3^2, I_Gb*cd3*sd3, 0], [I_Gb*cd3*sd3, I_Gb*sd3^2, 0], [0, 0, 0]]}
  - {name: follower1, rigid: follower1, centre: [-b/2*sd1, b/2*cd1, 0], mass: m_d, group: legs,
     inertia: [[I_Gd*cd1^2, I_Gd*cd1*sd1, 0], [I_Gd*cd1*sd1, I_Gd*sd1^2, 0], [0, 0, 0]]}
  - {name: follower2, rigid: follower2, centre: [-b/2*sd2, b/2*cd2, 0], mass: m_d, group: legs,
     inertia: [[I_Gd*cd2^2, I_Gd*cd2*sd2, 0], [I_Gd*cd2*sd2, I_Gd*sd2^2, 0], [0, 0, 0]]}
  - {name: follower3, rigid: follower3, centre: [-b/2*sd3, b/2*cd3, 0], mass: m_d, group: legs,
     inertia: [[I_Gd*cd3^2, I_Gd*cd3*sd3, 0], [I_Gd*cd3*sd3, I_Gd*sd3^2, 0], [0, 0, 0]]}
  - {name: coupler1, point_mass: C1, mass: m_c, group: legs}
  - {name: coupler2, point_mass: C2, mass: m_c, group: legs}
  - {name: coupler3, point_mass: C3, mass: m_c, group: legs}
gravity: [0, 0, -g]

forward_kinematics:
  max_iterations: 30
  tolerance: 1e-11        # m and rad, on the Newton step (double)
  tolerance_float: 1e-5   # the same for float
  initial_guess:          # the closed form of the definitions above: exact, Newton's first step is rounding
    x: cf_x
    y: cf_y
    z: b*(cf_s1 + cf_s2 + cf_s3)/3 + h
    yaw: atan2(cf_ny, cf_nx)
    pitch: atan2(cf_a, cf_ra)
    roll: atan2(cf_b, cf_rab)
    s1: cf_x + cf_R11 - r_b
    s2: cd2*(cf_x + cf_R11*cd2 + cf_R12*sd2) + sd2*(cf_y + cf_R21*cd2 + cf_R22*sd2) - r_b
    s3: cd3*(cf_x + cf_R11*cd3 + cf_R12*sd3) + sd3*(cf_y + cf_R21*cd3 + cf_R22*sd3) - r_b

# Exact derivatives with respect to parameters (<kernel>_sensitivity kernels): the pose with the
# legs' geometry, the torques with the masses (Q is linear in them).
sensitivities:
  forward_kinematics: [b, h, r_p]
  inverse_dynamics_joint: [m, m_b, m_d, m_c]
