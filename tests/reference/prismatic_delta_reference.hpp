// Independent reference for the prismatic (linear) delta robot of Colombo & Lentini,
// "Prismatic Delta Robot: A Lagrangian Approach" (paper 001), written by hand from the paper and
// from textbook mechanics. It must not include generated code nor share the generator's derivation.
//
// Conventions (as models/prismatic_delta.yaml states them): frame origin at the centre of the base, X from
// B1 to B2, Y towards B3, Z up; the carts A_i = B_i + q_i ẑ run on vertical rails above the platform;
// platform centre P = x = (x, y, z), platform joints P_i = P + (the base pattern with side s_P);
// closure Γ_i = |d_i|² − l² with d_i = P_i − A_i (eq. 2); J_x has rows d_i (= ½ ∂Γ/∂x) and
// J_q = diag(z − q_i) (= −½ ∂Γ/∂q), so that J_x ẋ = J_q q̇ (eq. 3). SI units; indices 0..2 here are
// the paper's 1..3. Functions assume a regular pose unless they return a bool.
//
// Findings about the paper's formulas (re-derived here, checked in test_prismatic_delta_reference):
//  * Eq. 5 is right, eq. 8 has a sign typo. Differentiating eq. 2 twice, with ḋ_i = (ẋ, ẏ, ż − q̇_i):
//        d_i·d̈_i + |ḋ_i|² = 0   ⇒   J_x ẍ − J_q q̈ + w = 0,   w_i = ẋ² + ẏ² + (ż − q̇_i)²,
//    so ẍ = J_x⁻¹ (J_q q̈ − w) (eq. 5 as printed) but q̈ = J_q⁻¹ (J_x ẍ + w) (eq. 8 prints "− w").
//  * Eq. 14 lost its parentheses: Q = m_c (q̈ + g 1) + M_p J_q J_xᵀ⁻¹ (ẍ + g ẑ), with
//    m_c = m_cart + m_link and M_p = m_plat + 3 m_link (lumped masses of Fig. 2).
//  * The paper says the accelerations come from "differentiating system (4)"; it is eq. 2 (or 3).
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace reference::prismatic_delta {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Geometry and masses; defaults: Anycubic Kossel geometry, the paper's masses (§5).
struct Params {
  double s_B = 0.218;    ///< [m] side of the base triangle B1 B2 B3
  double s_P = 0.050;    ///< [m] side of the platform triangle P1 P2 P3
  double l = 0.218;      ///< [m] rod length (long side of each parallelogram)
  double PQ = 0.030;     ///< [m] nozzle Q below the platform centre P
  double m_cart = 0.25;  ///< [kg] each cart
  double m_link = 0.02;  ///< [kg] each of the six rods
  double m_plat = 0.5;   ///< [kg] platform
  double g = 9.81;       ///< [m/s²] gravity, along −Z
};

/// How the mass of a rod is distributed: halves at its ends (paper's Fig. 2) or uniformly.
enum class RodModel { lumped, uniform };

/// A consistent motion: carts q [m], q̇ [m/s], q̈ [m/s²] and platform centre x, ẋ, ẍ (same units).
struct State {
  Vec3 q, qd, qdd, x, xd, xdd;
};

/// Actuator forces Q [N] along +Z on the carts, and the multipliers λ [N/m] of eq. 9.
struct Forces {
  Vec3 Q;
  Vec3 lambda;
};

// ---------------------------------------------------------------------------------------------
// Geometry and closure, eqs. 1–3
// ---------------------------------------------------------------------------------------------

/// Vertex i of the equilateral triangle of side s [m] centred at the origin, in the frame of §2
/// (vertex 0 = B1 at (−s/2, −s/(2√3)), vertex 1 = B2 at (s/2, −s/(2√3)), vertex 2 = B3 at (0, s/√3)).
Vec3 triangle_vertex(double s, int i);

/// Cart point A_i = B_i + q_i ẑ [m] (eq. 1).
Vec3 cart_point(const Params& p, const Vec3& q, int i);

/// Platform joint P_i = P + (platform pattern) [m] (eq. 1; the platform only translates).
Vec3 platform_joint(const Params& p, const Vec3& x, int i);

/// Leg vector d_i = P_i − A_i [m] from cart to platform, along the rods (eq. 1).
Vec3 leg_vector(const Params& p, const Vec3& q, const Vec3& x, int i);

/// Closure Γ_i = |P_i − A_i|² − l² [m²], zero on the mechanism (eq. 2).
Vec3 closure(const Params& p, const Vec3& q, const Vec3& x);

/// Task Jacobian J_x [m] of eq. 3, rows d_i (= ½ ∂Γ/∂x).
Mat3 jacobian_x(const Params& p, const Vec3& q, const Vec3& x);

/// Joint Jacobian J_q = diag(z − q_i) [m] of eq. 3 (= −½ ∂Γ/∂q).
Mat3 jacobian_q(const Params&, const Vec3& q, const Vec3& x);

/// det J_x [m³]: zero at a parallel (platform) singularity, where the rods become coplanar.
double det_jacobian_x(const Params& p, const Vec3& q, const Vec3& x);

/// det J_q = Π (z − q_i) [m³]: zero at a serial singularity, where a rod is horizontal.
double det_jacobian_q(const Params& p, const Vec3& q, const Vec3& x);

// ---------------------------------------------------------------------------------------------
// Position kinematics, eq. 6 and the three-spheres intersection of §3.1
// ---------------------------------------------------------------------------------------------

/// Inverse kinematics, eq. 6 with the + branch (carts above the platform): q_i [m] from the
/// platform centre x [m]; false if a rod cannot reach (l² − horizontal distance² ≤ 0).
bool inverse_kinematics(const Params& p, const Vec3& x, Vec3& q);

/// Forward kinematics by the three-spheres intersection (trilateration, §3.1 and its ref. 6):
/// x [m] lies at distance l from the sphere centres C_i = A_i − (platform pattern); of the two
/// intersections the one below the carts is returned; false if the spheres do not meet, the
/// centres are collinear, or the lower point is not below every cart.
bool forward_kinematics(const Params& p, const Vec3& q, Vec3& x);

// ---------------------------------------------------------------------------------------------
// Velocity and acceleration, eqs. 4, 5, 7, 8
// ---------------------------------------------------------------------------------------------

/// Forward velocity ẋ = J_x⁻¹ J_q q̇ [m/s] (eq. 4).
Vec3 forward_velocity(const Params& p, const Vec3& q, const Vec3& x, const Vec3& qd);

/// Inverse velocity q̇ = J_q⁻¹ J_x ẋ [m/s] (eq. 7).
Vec3 inverse_velocity(const Params& p, const Vec3& q, const Vec3& x, const Vec3& xd);

/// Velocity-product term w_i = |ḋ_i|² = ẋ² + ẏ² + (ż − q̇_i)² [m²/s²] of eqs. 5 and 8.
Vec3 velocity_term(const Vec3& xd, const Vec3& qd);

/// Forward acceleration ẍ = J_x⁻¹ (J_q q̈ − w) [m/s²] (eq. 5, sign as printed, re-derived above).
Vec3 forward_acceleration(const Params& p, const Vec3& q, const Vec3& x, const Vec3& xd,
                          const Vec3& qd, const Vec3& qdd);

/// Inverse acceleration q̈ = J_q⁻¹ (J_x ẍ + w) [m/s²] (eq. 8 with its sign corrected: "+ w").
Vec3 inverse_acceleration(const Params& p, const Vec3& q, const Vec3& x, const Vec3& xd,
                          const Vec3& qd, const Vec3& xdd);

/// Full consistent state from the platform motion x, ẋ, ẍ via eqs. 6, 7, 8; false outside the workspace.
bool state_from_task(const Params& p, const Vec3& x, const Vec3& xd, const Vec3& xdd, State& s);

/// Full consistent state from the cart motion q, q̇, q̈ via trilateration and eqs. 4, 5; false if unreachable.
bool state_from_joints(const Params& p, const Vec3& q, const Vec3& qd, const Vec3& qdd, State& s);

// ---------------------------------------------------------------------------------------------
// Dynamics of the lumped model, eqs. 13–15, and energies
// ---------------------------------------------------------------------------------------------

/// Lumped cart mass m_cart + m_link [kg] (each cart carries half of its leg's two rods, Fig. 2).
double lumped_cart_mass(const Params& p);

/// Lumped platform mass m_plat + 3 m_link [kg] (the other halves of the six rods, Fig. 2).
double lumped_platform_mass(const Params& p);

/// Inverse dynamics of the lumped model in closed form: λ = (M_p/2) J_xᵀ⁻¹ (ẍ + g ẑ) (eq. 13) and
/// Q = m_c (q̈ + g 1) + M_p J_q J_xᵀ⁻¹ (ẍ + g ẑ) (eq. 14 with its parentheses restored).
Forces inverse_dynamics_eq14(const Params& p, const State& s);

/// Static actuator forces Q [N] at rest, eq. 15 (= eq. 14 with q̈ = ẍ = 0).
Vec3 static_forces(const Params& p, const Vec3& q, const Vec3& x);

/// Axial tension [N] of each leg (its two rods together), −2 l λ_i, positive when pulled: the
/// multiplier's force on the platform is 2 λ_i d_i with |d_i| = l and d_i pointing cart → platform.
Vec3 rod_tension(const Params& p, const Vec3& lambda);

/// Kinetic energy T [J] (the K of eq. 20) for any cart rates q̇ and platform velocity ẋ [m/s] (consistent or not):
/// carts and platform as point masses, each rod (two per leg, end velocities q̇_i ẑ and ẋ) either
/// as two halves at its ends, m/4 (v_a² + v_b²), or as a uniform slender rod, m/6 (v_a² + v_a·v_b + v_b²).
double kinetic_energy(const Params& p, const Vec3& qd, const Vec3& xd, RodModel model);

/// Potential energy U [J] of gravity (eq. 20), heights from z = 0; a rod's centre of mass is its midpoint in
/// both rod models, so U is the same for both.
double potential_energy(const Params& p, const Vec3& q, const Vec3& x);

// ---------------------------------------------------------------------------------------------
// Second method: virtual power (d'Alembert–Lagrange), lumped or uniform rods
// ---------------------------------------------------------------------------------------------
//
// For every body, Σ ∫ (a − g⃗)·δv dm = Q·δq̇ for every virtual velocity δv compatible with the
// constraints (ideal joints: the rod forces do no virtual work). Carts and platform are point masses
// (they translate). Each leg has two rods of mass m_link moving like the segment A_i P_i: a rod's
// acceleration and virtual velocity fields are affine along it (rigid body, or a uniformly stretched
// line), so with ã = a − g⃗ at the ends a (cart) and b (platform),
//     ∫ ã·δv dm = m [α (ã_a·δv_a + ã_b·δv_b) + β (ã_a·δv_b + ã_b·δv_a)],
// α = 1/3, β = 1/6 for a uniform rod (∫₀¹ (1−s)² ds, ∫₀¹ s(1−s) ds) and α = 1/2, β = 0 for two halves
// lumped at the ends. This is the power form of the kinetic energies in kinetic_energy().
//
//  * Q: the compatible virtual motions are δq̇ = e_j, δẋ = H e_j with H = J_x⁻¹ J_q (eq. 4), so
//    Q = C + Hᵀ R, where C_j is the inertia-and-weight power of cart j and its rods for δq̇_j = 1
//    alone and R_k that of the platform and all rods for δẋ_k = 1 alone. No multipliers involved.
//  * λ: the platform rows of eq. 9 treat x as free (δẋ = e_k, δq̇ = 0); there Σ ∫ ã·δv dm = R_k must
//    equal the multiplier force (Γ_xᵀ λ)_k = 2 (J_xᵀ λ)_k, so λ = ½ J_xᵀ⁻¹ R. (The rods' energy is
//    taken as the function of all six coordinates above, as eq. 9 requires.)
// For lumped rods this reproduces eqs. 13–14; for uniform rods it is the only reference here.

/// Inverse dynamics by virtual power: Q [N] and λ [N/m] for a consistent state and either rod model.
Forces inverse_dynamics_virtual_power(const Params& p, const State& s, RodModel model);

}  // namespace reference::prismatic_delta
