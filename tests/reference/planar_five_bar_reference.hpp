// Independent reference for the planar five-bar of models/planar_five_bar.yaml, written by hand
// from textbook geometry and mechanics in long double. It must not include generated code nor
// share the generator's derivation: the inverse kinematics is per leg the intersection of the
// elbow's two circles (radius L_p about the base pivot, radius L_d about P), the direct kinematics
// the intersection of the two circles of radius L_d about the elbows, rates and accelerations
// come from differentiating |P − E_i|² = L_d² by hand, and the forces from virtual work (the
// distal links' tensions from the end-effector's force balance, no Lagrange multipliers).
//
// Conventions: X right, Y up, gravity along −Y. Base pivots B_0 = (−d, 0), B_1 = (d, 0); crank
// angle θ_i from +X, counter-clockwise; elbow E_i = B_i + L_p (cos θ_i, sin θ_i); end-effector
// P = (x, y). Working mode "elbows out": E_0 left of the line B_0 → P, E_1 right of B_1 → P;
// P above the line E_0 → E_1. Crank i: a rigid body about its pivot (inertia I_c about it, mass
// centre d_c along it); distal link i: half its mass m_d at E_i, half at P; a point mass m_e at
// P. Angles come out of inverse_kinematics in (−π, π]. SI units.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace reference::planar_five_bar {

using Real = long double;
using Vec2 = Eigen::Matrix<Real, 2, 1>;
using Mat2 = Eigen::Matrix<Real, 2, 2>;

/// Geometry and masses (the model file's defaults).
struct Params {
  Real d = 0.1L;      ///< [m] half the distance between the base pivots
  Real L_p = 0.2L;    ///< [m] crank, base pivot to elbow
  Real L_d = 0.3L;    ///< [m] distal link, elbow to P
  Real m_c = 0.3L;    ///< [kg] one crank
  Real d_c = 0.1L;    ///< [m] its mass centre from the pivot
  Real I_c = 0.004L;  ///< [kg m²] its inertia about the pivot
  Real m_d = 0.1L;    ///< [kg] one distal link
  Real m_e = 0.2L;    ///< [kg] end-effector
  Real g = 9.81L;     ///< [m/s²] gravity along −Y
};

/// A consistent motion: crank angles th [rad], end-effector p [m], rates, accelerations.
struct State {
  Vec2 th, thd, thdd, p, pd, pdd;
};

inline Real pi() { return 3.141592653589793238462643383279502884L; }

inline Vec2 base(const Params& q, int i) { return Vec2(i == 0 ? -q.d : q.d, 0); }
/// The crank's unit direction u_i = (cos θ, sin θ) and its left normal n_i = (−sin θ, cos θ).
inline Vec2 along(Real th) { return Vec2(std::cos(th), std::sin(th)); }
inline Vec2 normal(Real th) { return Vec2(-std::sin(th), std::cos(th)); }
inline Vec2 left_of(const Vec2& v) { return Vec2(-v[1], v[0]); }

inline Vec2 elbow(const Params& q, Real th, int i) { return base(q, i) + q.L_p * along(th); }

/// Inverse kinematics, leg by leg: the elbow on the circle |E − B_i| = L_p and on |E − P| = L_d.
/// With r = |P − B_i| and u = (P − B_i)/r the elbow is B_i + a u ± h left_of(u),
/// a = (L_p² − L_d² + r²)/(2r), h = √(L_p² − a²). False where the circles do not meet.
inline bool inverse_kinematics(const Params& q, const Vec2& p, Vec2& th) {
  for (int i = 0; i < 2; ++i) {
    const Vec2 bp = p - base(q, i);
    const Real r = bp.norm();
    if (r == 0) return false;
    const Vec2 u = bp / r;
    const Real a = (q.L_p * q.L_p - q.L_d * q.L_d + r * r) / (2 * r), h2 = q.L_p * q.L_p - a * a;
    if (h2 < 0) return false;
    const Real side = i == 0 ? 1 : -1;  // elbows out: left of B_0 → P, right of B_1 → P
    const Vec2 e = a * u + side * std::sqrt(h2) * left_of(u);
    th[i] = std::atan2(e[1], e[0]);
  }
  return true;
}

/// Direct kinematics: the circles of radius L_d about the two elbows intersected; P is the
/// point left of E_0 → E_1 (above the elbows for the working mode). False where they do not meet.
inline bool forward_kinematics(const Params& q, const Vec2& th, Vec2& p) {
  const Vec2 e0 = elbow(q, th[0], 0), e1 = elbow(q, th[1], 1);
  const Real D = (e1 - e0).norm(), h2 = q.L_d * q.L_d - D * D / 4;
  if (D == 0 || h2 < 0) return false;
  p = (e0 + e1) / 2 + std::sqrt(h2) * left_of(e1 - e0) / D;
  return true;
}

/// Rows (P − E_i)ᵀ of the velocity relation (P − E_i)·Ṗ = b_i θ̇_i, b_i = (P − E_i)·∂E_i/∂θ_i.
inline Mat2 rod_rows(const Params& q, const Vec2& th, const Vec2& p) {
  Mat2 A;
  for (int i = 0; i < 2; ++i) A.row(i) = (p - elbow(q, th[i], i)).transpose();
  return A;
}
inline Vec2 crank_terms(const Params& q, const Vec2& th, const Vec2& p) {
  Vec2 b;
  for (int i = 0; i < 2; ++i) b[i] = (p - elbow(q, th[i], i)).dot(q.L_p * normal(th[i]));
  return b;
}

/// The closure's Jacobians as the model writes them (Γ_i = |P − E_i|² − L_d²):
/// ∂Γ/∂(x, y) = 2 (P − E_i)ᵀ, ∂Γ_i/∂θ_i = −2 b_i (diagonal).
inline Mat2 jacobian_p(const Params& q, const Vec2& th, const Vec2& p) { return 2 * rod_rows(q, th, p); }
inline Vec2 jacobian_th(const Params& q, const Vec2& th, const Vec2& p) { return -2 * crank_terms(q, th, p); }

/// The task Jacobian J (Ṗ = J θ̇) = A⁻¹ diag(b).
inline Mat2 task_jacobian(const Params& q, const Vec2& th, const Vec2& p) {
  return rod_rows(q, th, p).inverse() * crank_terms(q, th, p).asDiagonal();
}

inline Vec2 inverse_velocity(const Params& q, const Vec2& th, const Vec2& p, const Vec2& pd) {
  return (rod_rows(q, th, p) * pd).cwiseQuotient(crank_terms(q, th, p));
}
inline Vec2 forward_velocity(const Params& q, const Vec2& th, const Vec2& p, const Vec2& thd) {
  return task_jacobian(q, th, p) * thd;
}

/// The part of (P − E_i)·P̈ − b_i θ̈_i that does not hold accelerations, from the second
/// derivative of |P − E_i|²: |Ṗ − Ė_i|² + (P − E_i)·L_p u_i θ̇_i² (Ë_i = L_p n_i θ̈_i − L_p u_i θ̇_i²).
inline Vec2 acceleration_rest(const Params& q, const Vec2& th, const Vec2& p, const Vec2& thd, const Vec2& pd) {
  Vec2 c;
  for (int i = 0; i < 2; ++i) {
    const Vec2 rel = p - elbow(q, th[i], i), rel_d = pd - q.L_p * normal(th[i]) * thd[i];
    c[i] = rel_d.squaredNorm() + rel.dot(q.L_p * along(th[i])) * thd[i] * thd[i];
  }
  return c;
}
inline Vec2 inverse_acceleration(const Params& q, const Vec2& th, const Vec2& p, const Vec2& thd, const Vec2& pd,
                                 const Vec2& pdd) {
  return (rod_rows(q, th, p) * pdd + acceleration_rest(q, th, p, thd, pd)).cwiseQuotient(crank_terms(q, th, p));
}
inline Vec2 forward_acceleration(const Params& q, const Vec2& th, const Vec2& p, const Vec2& thd, const Vec2& pd,
                                 const Vec2& thdd) {
  const Vec2 rhs = crank_terms(q, th, p).cwiseProduct(thdd) - acceleration_rest(q, th, p, thd, pd);
  return rod_rows(q, th, p).inverse() * rhs;
}

/// The reduced mass matrix M_r of the cranks (T = ½ θ̇ᵀ M_r θ̇): the cranks' I_c, the half distal
/// links at the elbows (m_d/2 L_p² each), and (m_e + m_d) at P through J.
inline Mat2 reduced_mass_matrix(const Params& q, const Vec2& th, const Vec2& p) {
  const Mat2 J = task_jacobian(q, th, p);
  return (q.I_c + q.m_d / 2 * q.L_p * q.L_p) * Mat2::Identity() + (q.m_e + q.m_d) * J.transpose() * J;
}

/// A consistent state from a task motion; false outside the workspace.
inline bool state_from_task(const Params& q, const Vec2& p, const Vec2& pd, const Vec2& pdd, State& s) {
  if (!inverse_kinematics(q, p, s.th)) return false;
  s.p = p, s.pd = pd, s.pdd = pdd;
  s.thd = inverse_velocity(q, s.th, p, pd);
  s.thdd = inverse_acceleration(q, s.th, p, s.thd, pd, s.pdd);
  return true;
}

struct Forces {
  Vec2 Q;        ///< [N m] crank torques
  Vec2 tension;  ///< [N] distal links' axial forces on P, positive pulling P towards E_i
};

/// Virtual work: Q·δθ = Σ (m a − m g)·δr over the masses, with δP = J δθ. Crank i about its
/// pivot: I_c θ̈_i + m_c g d_c cos θ_i; the half distal link at E_i: (m_d/2)(Ë_i + g Y)·∂E_i/∂θ_i;
/// at P the force the rods must supply, F = (m_e + m_d)(P̈ + g Y), through Jᵀ. The tensions T_i
/// from P's balance Σ T_i (E_i − P)/L_d = F.
inline Forces inverse_dynamics(const Params& q, const State& s) {
  const Vec2 up(0, 1);
  const Vec2 F = (q.m_e + q.m_d) * (s.pdd + q.g * up);
  Forces f;
  for (int i = 0; i < 2; ++i) {
    const Vec2 t = q.L_p * normal(s.th[i]);
    const Vec2 e_dd = t * s.thdd[i] - q.L_p * along(s.th[i]) * s.thd[i] * s.thd[i];
    f.Q[i] = q.I_c * s.thdd[i] + q.m_c * q.g * q.d_c * std::cos(s.th[i]) + q.m_d / 2 * (e_dd + q.g * up).dot(t);
  }
  f.Q += task_jacobian(q, s.th, s.p).transpose() * F;
  Mat2 directions;  // columns (E_i − P)/L_d
  for (int i = 0; i < 2; ++i) directions.col(i) = (elbow(q, s.th[i], i) - s.p) / q.L_d;
  f.tension = directions.inverse() * F;
  return f;
}

/// Crank torques holding P at rest.
inline Vec2 static_forces(const Params& q, const Vec2& p) {
  State s;
  const Vec2 zero = Vec2::Zero();
  if (!state_from_task(q, p, zero, zero, s)) return Vec2::Constant(std::nan(""));
  return inverse_dynamics(q, s).Q;
}

inline Real kinetic_energy(const Params& q, const State& s) {
  Real T = q.m_e / 2 * s.pd.squaredNorm();
  for (int i = 0; i < 2; ++i) {
    const Vec2 e_d = q.L_p * normal(s.th[i]) * s.thd[i];
    T += q.I_c / 2 * s.thd[i] * s.thd[i] + q.m_d / 4 * (e_d.squaredNorm() + s.pd.squaredNorm());
  }
  return T;
}

inline Real potential_energy(const Params& q, const State& s) {
  Real U = q.m_e * q.g * s.p[1];
  for (int i = 0; i < 2; ++i)
    U += q.m_c * q.g * q.d_c * std::sin(s.th[i]) + q.m_d * q.g * (elbow(q, s.th[i], i)[1] + s.p[1]) / 2;
  return U;
}

}  // namespace reference::planar_five_bar
