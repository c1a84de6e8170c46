// Independent reference for the planar 3-RPR parallel manipulator of models/planar_3rpr.yaml,
// written by hand from textbook planar kinematics and Newton–Euler mechanics. It must not include
// generated code nor share the generator's derivation (docs/architecture.md, "Invariants"): the
// closure here is the unsquared |P_i − B_i| − L_i, the Jacobian the classic rows [u_i, r_i × u_i],
// the forces a wrench balance on the platform.
//
// Conventions (SI: m, kg, s, rad, N, N·m, J, W). The plane is XY, Y up, gravity −g Y.
//  * Base pivot i (i = 0, 1, 2 here, 1..3 in the model) at B_i = R_b (cos β_i, sin β_i),
//    β_i = 90° + 120° i; platform joint i at P_i = p + R(φ) a_i, a_i = r_p (cos α_i, sin α_i),
//    α_i = 30° + 120° i, p = (x, y) the platform centre, φ its rotation.
//  * Leg i: length L_i = |P_i − B_i|, unit vector u_i = (P_i − B_i)/L_i; its actuator pushes the
//    platform at P_i with the force Q_i u_i (Q_i > 0 extends the leg).
//  * Masses: the platform (m_p, centre p, moment of inertia I_p about p); each leg m_leg, lumped:
//    half at B_i (fixed, no dynamics) and half a point mass m_leg/2 at P_i, riding with the platform.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace reference::planar_3rpr {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;

struct Params {
  double R_b = 0.5;     ///< [m] radius of the base pivots
  double r_p = 0.1;     ///< [m] circumradius of the platform joints
  double m_p = 1.5;     ///< [kg] platform mass
  double I_p = 0.004;   ///< [kg m²] platform inertia about its centre
  double m_leg = 0.4;   ///< [kg] leg mass (lumped)
  double g = 9.81;      ///< [m/s²]
};

/// The planar pose (x, y, φ) and its derivatives.
struct Motion {
  Vec3 pose, rate, acc;
};

inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
inline Vec2 perp(const Vec2& a) { return {-a.y(), a.x()}; }  ///< a turned by +90°: d(R a)/dφ

inline Vec2 base(const Params& p, int i) {
  const double beta = kPi / 2 + 2 * kPi * i / 3;
  return p.R_b * Vec2(std::cos(beta), std::sin(beta));
}

/// R(φ) a_i: the platform joint i relative to the centre, in the base frame.
inline Vec2 arm(const Params& p, int i, double phi) {
  const double alpha = kPi / 6 + 2 * kPi * i / 3 + phi;
  return p.r_p * Vec2(std::cos(alpha), std::sin(alpha));
}

inline Vec2 joint(const Params& p, int i, const Vec3& pose) { return pose.head<2>() + arm(p, i, pose.z()); }

/// Inverse kinematics: the leg lengths, norms of the leg vectors.
inline Vec3 leg_lengths(const Params& p, const Vec3& pose) {
  Vec3 L;
  for (int i = 0; i < 3; ++i) L[i] = (joint(p, i, pose) - base(p, i)).norm();
  return L;
}

/// The planar Jacobian J with L̇ = J ṗ: row i = [u_iᵀ, r_i × u_i] (r_i = R a_i).
inline Mat3 jacobian(const Params& p, const Vec3& pose) {
  Mat3 J;
  for (int i = 0; i < 3; ++i) {
    const Vec2 r = arm(p, i, pose.z());
    const Vec2 u = (pose.head<2>() + r - base(p, i)).normalized();
    J.row(i) << u.x(), u.y(), cross(r, u);
  }
  return J;
}

/// Forward kinematics: Newton on |P_i − B_i| − L_i = 0 from `start`. False unless converged.
inline bool forward_kinematics(const Params& p, const Vec3& L, Vec3 start, Vec3& pose) {
  for (int it = 0; it < 50; ++it) {
    const Vec3 f = leg_lengths(p, start) - L;
    const Vec3 step = jacobian(p, start).fullPivLu().solve(f);
    start -= step;
    if (!step.allFinite()) return false;
    if (step.cwiseAbs().maxCoeff() < 1e-15) {
      pose = start;
      return true;
    }
  }
  const Vec3 f = leg_lengths(p, start) - L;
  pose = start;
  return f.cwiseAbs().maxCoeff() < 1e-13;  // converged to rounding without a tiny last step
}

/// L̈ = J p̈ + c, c_i = (|v_Pi|² − (u_i·v_Pi)²)/L_i − φ̇² u_i·r_i: the derivative of L̇_i = u_i·v_Pi,
/// with u̇_i = (v_Pi − u_i (u_i·v_Pi))/L_i and a_Pi = p̈ + φ̈ perp(r_i) − φ̇² r_i.
inline Vec3 acceleration_bias(const Params& p, const Vec3& pose, const Vec3& rate) {
  Vec3 c;
  for (int i = 0; i < 3; ++i) {
    const Vec2 r = arm(p, i, pose.z());
    const Vec2 d = pose.head<2>() + r - base(p, i);
    const double L = d.norm();
    const Vec2 u = d / L;
    const Vec2 v = rate.head<2>() + rate.z() * perp(r);
    c[i] = (v.squaredNorm() - std::pow(u.dot(v), 2)) / L - rate.z() * rate.z() * u.dot(r);
  }
  return c;
}

inline Vec3 leg_rates(const Params& p, const Motion& m) { return jacobian(p, m.pose) * m.rate; }
inline Vec3 leg_accelerations(const Params& p, const Motion& m) {
  return jacobian(p, m.pose) * m.acc + acceleration_bias(p, m.pose, m.rate);
}

/// Forward velocity and acceleration: ṗ = J⁻¹ L̇, p̈ = J⁻¹ (L̈ − c).
inline Vec3 pose_rates(const Params& p, const Vec3& pose, const Vec3& L_d) {
  return jacobian(p, pose).fullPivLu().solve(L_d);
}
inline Vec3 pose_accelerations(const Params& p, const Vec3& pose, const Vec3& rate, const Vec3& L_dd) {
  return jacobian(p, pose).fullPivLu().solve(L_dd - acceleration_bias(p, pose, rate));
}

/// The wrench (F_x, F_y, M about the centre) the legs must apply to the platform and the point
/// masses at its joints: Newton–Euler, m a = F + W and I φ̈ = M + M_W, per body group.
struct Wrenches {
  Vec3 platform, legs;
};

inline Wrenches required_wrench(const Params& p, const Motion& m) {
  Wrenches w;
  const Vec2 up(0, 1);
  w.platform << p.m_p * (m.acc.head<2>() + p.g * up), p.I_p * m.acc.z();
  w.legs.setZero();
  for (int i = 0; i < 3; ++i) {
    const Vec2 r = arm(p, i, m.pose.z());
    const Vec2 a = m.acc.head<2>() + m.acc.z() * perp(r) - m.rate.z() * m.rate.z() * r;
    const Vec2 f = 0.5 * p.m_leg * (a + p.g * up);  // what the point mass at P_i needs
    w.legs += Vec3(f.x(), f.y(), cross(r, f));
  }
  return w;
}

/// The actuator forces: Σ Q_i [u_i; r_i × u_i] = w, i.e. Jᵀ Q = w, for the whole platform and
/// for each group's share.
struct Forces {
  Vec3 Q, Q_platform, Q_legs;
};

inline Forces actuator_forces(const Params& p, const Motion& m) {
  const Wrenches w = required_wrench(p, m);
  const Eigen::FullPivLU<Mat3> Jt(jacobian(p, m.pose).transpose());
  Forces f;
  f.Q_platform = Jt.solve(w.platform);
  f.Q_legs = Jt.solve(w.legs);
  f.Q = Jt.solve(w.platform + w.legs);
  return f;
}

/// Kinetic and potential energy (U = 0 at y = 0 for the platform, at the pivots' height for B_i).
struct Energy {
  double T, U;
};

inline Energy energy(const Params& p, const Vec3& pose, const Vec3& rate) {
  Energy e{0.5 * p.m_p * rate.head<2>().squaredNorm() + 0.5 * p.I_p * rate.z() * rate.z(), p.m_p * p.g * pose.y()};
  for (int i = 0; i < 3; ++i) {
    const Vec2 r = arm(p, i, pose.z());
    const Vec2 v = rate.head<2>() + rate.z() * perp(r);
    e.T += 0.25 * p.m_leg * v.squaredNorm();
    e.U += 0.5 * p.m_leg * p.g * (base(p, i).y() + pose.y() + r.y());
  }
  return e;
}

}  // namespace reference::planar_3rpr
