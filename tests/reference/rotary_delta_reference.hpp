// Independent reference for the rotary (Clavel) delta robot of models/rotary_delta.yaml, written
// by hand from textbook geometry and mechanics in long double. It must not include generated code
// nor share the generator's derivation: the inverse kinematics is the classic per-leg
// circle–sphere intersection, the direct kinematics a three-sphere trilateration, rates and
// accelerations come from differentiating |E_i − P_i| = L_b by hand, and the forces from virtual
// work (no Lagrange multipliers; the rods' tensions from the platform's force balance).
//
// Conventions: origin at the base centre, Z up; leg i (0..2) lies in the vertical plane at
// φ_i = 2πi/3, u_i = (cos φ_i, sin φ_i, 0) outwards, shoulder S_i = R_b u_i. Shoulder angle θ_i,
// positive down: elbow E_i = S_i + L_a (cos θ_i u_i − sin θ_i ẑ). Platform centre p = (x, y, z),
// joint P_i = p + r_p u_i (the platform only translates). SI units.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace reference::rotary_delta {

using Real = long double;
using Vec3 = Eigen::Matrix<Real, 3, 1>;
using Mat3 = Eigen::Matrix<Real, 3, 3>;

/// Geometry and masses (the model file's defaults).
struct Params {
  Real R_b = 0.2L;    ///< [m] base radius, centre to shoulder axis
  Real r_p = 0.05L;   ///< [m] platform radius, centre to forearm joint
  Real L_a = 0.3L;    ///< [m] upper arm, shoulder axis to elbow
  Real L_b = 0.8L;    ///< [m] forearm, elbow to platform joint
  Real m_a = 0.4L;    ///< [kg] one upper arm
  Real d_a = 0.15L;   ///< [m] its mass centre from the shoulder axis, along the arm
  Real I_a = 0.012L;  ///< [kg m²] its inertia about the shoulder axis
  Real m_f = 0.05L;   ///< [kg] one forearm rod (two per leg)
  Real m_p = 0.3L;    ///< [kg] platform
  Real g = 9.81L;     ///< [m/s²] gravity along −Z
};

/// A consistent motion: shoulder angles th [rad] and platform centre p [m], rates, accelerations.
struct State {
  Vec3 th, thd, thdd, p, pd, pdd;
};

inline Real pi() { return 3.141592653589793238462643383279502884L; }

/// Outward unit vector u_i of leg i's plane.
inline Vec3 outward(int i) {
  const Real phi = 2 * pi() * i / 3;
  return Vec3(std::cos(phi), std::sin(phi), 0);
}

inline Vec3 elbow(const Params& q, Real th, int i) {
  return q.R_b * outward(i) + q.L_a * (std::cos(th) * outward(i) - std::sin(th) * Vec3::UnitZ());
}
/// ∂E_i/∂θ_i and ∂²E_i/∂θ_i².
inline Vec3 elbow_d(const Params& q, Real th, int i) {
  return q.L_a * (-std::sin(th) * outward(i) - std::cos(th) * Vec3::UnitZ());
}
inline Vec3 elbow_dd(const Params& q, Real th, int i) {
  return q.L_a * (-std::cos(th) * outward(i) + std::sin(th) * Vec3::UnitZ());
}
inline Vec3 platform_joint(const Params& q, const Vec3& p, int i) { return p + q.r_p * outward(i); }

// ---------------------------------------------------------------------------------------------
// Kinematics
// ---------------------------------------------------------------------------------------------

/// Inverse kinematics of leg i by the textbook construction: in the leg's vertical plane
/// (coordinates: along u_i and along Z), the elbow lies on the circle of radius L_a about the
/// shoulder and on the circle in which the sphere of radius L_b about P_i cuts the plane.
/// Of the two intersections the elbow is the one outside (to the right of, seen along the leg's
/// axis t_i = ẑ × u_i) the line from the shoulder to the joint. False when the circles do not meet.
inline bool leg_angle(const Params& q, const Vec3& p, int i, Real& th) {
  const Vec3 u = outward(i), t = Vec3::UnitZ().cross(u), J = platform_joint(q, p, i);
  const Real off_plane = t.dot(J);
  const Real rho2 = q.L_b * q.L_b - off_plane * off_plane;
  if (rho2 < 0) return false;
  const Real rho = std::sqrt(rho2);
  // plane coordinates (a, b) = (along u, along z), shoulder at (R_b, 0), joint circle centre (ja, jb)
  const Real da = u.dot(J) - q.R_b, db = J.z();
  const Real d = std::hypot(da, db);
  if (d > q.L_a + rho || d < std::fabs(q.L_a - rho) || d == 0) return false;
  const Real along = (q.L_a * q.L_a - rho * rho + d * d) / (2 * d);
  const Real h = std::sqrt(std::max(Real(0), q.L_a * q.L_a - along * along));
  const Real ea = da / d, eb = db / d;  // unit vector shoulder → joint centre
  // rotating (ea, eb) by +90° in the (u, z) plane gives (−eb, ea): outside when below the shoulder
  Real best_a = 0, best_b = 0;
  for (const int sign : {+1, -1}) {
    const Real a = along * ea + sign * h * (-eb), b = along * eb + sign * h * ea;
    const Real cross = da * b - db * a;  // (J − S) × (E − S), its component along −t
    if (cross >= 0) best_a = a, best_b = b;
  }
  th = std::atan2(-best_b, best_a);  // E − S = L_a (cos θ, −sin θ)
  return true;
}

inline bool inverse_kinematics(const Params& q, const Vec3& p, Vec3& th) {
  for (int i = 0; i < 3; ++i)
    if (!leg_angle(q, p, i, th[i])) return false;
  return true;
}

/// Direct kinematics by trilateration: p lies at distance L_b from each E_i − r_p u_i; of the
/// two intersections the platform is the lower one.
inline bool forward_kinematics(const Params& q, const Vec3& th, Vec3& p) {
  Vec3 c[3];
  for (int i = 0; i < 3; ++i) c[i] = elbow(q, th[i], i) - q.r_p * outward(i);
  const Vec3 ex = (c[1] - c[0]).normalized();
  const Real a = ex.dot(c[2] - c[0]);
  const Vec3 ey = (c[2] - c[0] - a * ex).normalized();
  const Vec3 ez = ex.cross(ey);
  const Real d = (c[1] - c[0]).norm(), b = ey.dot(c[2] - c[0]);
  const Real X = d / 2;  // equal radii: (r² − r² + d²)/(2d)
  const Real Y = (a * a + b * b) / (2 * b) - a * X / b;
  const Real Z2 = q.L_b * q.L_b - X * X - Y * Y;
  if (Z2 < 0) return false;
  const Vec3 base = c[0] + X * ex + Y * ey, up = std::sqrt(Z2) * ez;
  p = (base + up).z() < (base - up).z() ? Vec3(base + up) : Vec3(base - up);
  return true;
}

/// Closure Jacobians of Γ_i = |P_i − E_i|² − L_b²: rows of ∂Γ/∂p and the diagonal ∂Γ_i/∂θ_i.
inline Mat3 jacobian_p(const Params& q, const Vec3& th, const Vec3& p) {
  Mat3 J;
  for (int i = 0; i < 3; ++i) J.row(i) = 2 * (platform_joint(q, p, i) - elbow(q, th[i], i)).transpose();
  return J;
}
inline Vec3 jacobian_th(const Params& q, const Vec3& th, const Vec3& p) {
  Vec3 j;
  for (int i = 0; i < 3; ++i) j[i] = -2 * (platform_joint(q, p, i) - elbow(q, th[i], i)).dot(elbow_d(q, th[i], i));
  return j;
}

/// ṗ = K θ̇ with K = −(∂Γ/∂p)⁻¹ diag(∂Γ/∂θ).
inline Mat3 rate_map(const Params& q, const Vec3& th, const Vec3& p) {
  return -jacobian_p(q, th, p).inverse() * jacobian_th(q, th, p).asDiagonal();
}

/// Γ̈_i = 2|Ṗ − Ė|² + 2 (P − E)·(P̈ − Ë) = 0, Ë = E'' θ̇² + E' θ̈: the part without q̈.
inline Vec3 velocity_products(const Params& q, const State& s) {
  Vec3 w;
  for (int i = 0; i < 3; ++i) {
    const Vec3 rel_d = s.pd - elbow_d(q, s.th[i], i) * s.thd[i];
    const Vec3 rel = platform_joint(q, s.p, i) - elbow(q, s.th[i], i);
    w[i] = 2 * rel_d.squaredNorm() - 2 * rel.dot(elbow_dd(q, s.th[i], i)) * s.thd[i] * s.thd[i];
  }
  return w;
}

/// The full state from the task motion: IK, then θ̇, θ̈ from the differentiated closure.
inline bool state_from_task(const Params& q, const Vec3& p, const Vec3& pd, const Vec3& pdd, State& s) {
  s.p = p, s.pd = pd, s.pdd = pdd;
  if (!inverse_kinematics(q, p, s.th)) return false;
  const Mat3 Jp = jacobian_p(q, s.th, p);
  const Vec3 jt = jacobian_th(q, s.th, p);
  s.thd = -(Jp * pd).cwiseQuotient(jt);
  s.thdd.setZero();
  s.thdd = -(Jp * pdd + velocity_products(q, s)).cwiseQuotient(jt);
  return true;
}

/// The full state from the joint motion: FK, then ṗ, p̈.
inline bool state_from_joints(const Params& q, const Vec3& th, const Vec3& thd, const Vec3& thdd, State& s) {
  s.th = th, s.thd = thd, s.thdd = thdd;
  if (!forward_kinematics(q, th, s.p)) return false;
  const Mat3 Jp = jacobian_p(q, th, s.p);
  const Vec3 jt = jacobian_th(q, th, s.p);
  s.pd = -Jp.inverse() * jt.cwiseProduct(thd);
  s.pdd.setZero();
  s.pdd = -Jp.inverse() * (jt.cwiseProduct(thdd) + velocity_products(q, s));
  return true;
}

// ---------------------------------------------------------------------------------------------
// Energies and forces (lumped forearms: m_f at each elbow, 3 m_f on the platform)
// ---------------------------------------------------------------------------------------------

inline Real kinetic_energy(const Params& q, const State& s) {
  Real T = (q.m_p + 3 * q.m_f) * s.pd.squaredNorm() / 2;
  for (int i = 0; i < 3; ++i)
    T += q.I_a * s.thd[i] * s.thd[i] / 2 + q.m_f * (elbow_d(q, s.th[i], i) * s.thd[i]).squaredNorm() / 2;
  return T;
}

inline Real potential_energy(const Params& q, const State& s) {
  Real U = (q.m_p + 3 * q.m_f) * q.g * s.p.z();
  for (int i = 0; i < 3; ++i) U += -q.m_a * q.g * q.d_a * std::sin(s.th[i]) + q.m_f * q.g * elbow(q, s.th[i], i).z();
  return U;
}

/// Actuator torques Q [N m] about the shoulder axes (positive turning the arms down) and the
/// forearm pairs' tensions [N] (positive pulling the platform towards the elbows).
struct Forces {
  Vec3 Q, tension;
};

/// Virtual work: Q·δθ = Σ (inertial − gravity) forces · δ(positions) over every admissible δθ,
/// with δp = K δθ. Upper arm: I_a θ̈ − m_a g d_a cos θ (a pendulum about a fixed axis); elbow
/// mass m_f: E'·m_f (Ë − g); platform mass M = m_p + 3 m_f: Kᵀ M (p̈ − g).
inline Forces inverse_dynamics(const Params& q, const State& s) {
  const Vec3 gravity(0, 0, -q.g);
  const Real M = q.m_p + 3 * q.m_f;
  const Vec3 F = M * (s.pdd - gravity);
  Forces f;
  f.Q = rate_map(q, s.th, s.p).transpose() * F;
  for (int i = 0; i < 3; ++i) {
    const Vec3 Ed = elbow_d(q, s.th[i], i);
    const Vec3 Edd = Ed * s.thdd[i] + elbow_dd(q, s.th[i], i) * s.thd[i] * s.thd[i];
    f.Q[i] += q.I_a * s.thdd[i] - q.m_a * q.g * q.d_a * std::cos(s.th[i]) + q.m_f * Ed.dot(Edd - gravity);
  }
  // platform: M p̈ = M g + Σ T_i (E_i − P_i)/L_b
  Mat3 A;
  for (int i = 0; i < 3; ++i) A.col(i) = (elbow(q, s.th[i], i) - platform_joint(q, s.p, i)) / q.L_b;
  f.tension = A.inverse() * F;
  return f;
}

inline Vec3 static_forces(const Params& q, const Vec3& p) {
  State s;
  state_from_task(q, p, Vec3::Zero(), Vec3::Zero(), s);
  return inverse_dynamics(q, s).Q;
}

}  // namespace reference::rotary_delta
