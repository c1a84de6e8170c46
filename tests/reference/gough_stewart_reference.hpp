// Independent reference for the Gough–Stewart platform (6-UPS) of models/gough_stewart.yaml,
// written by hand from the textbook closed forms and Newton–Euler mechanics. It must not include
// generated code nor share the generator's derivation (docs/architecture.md, "Invariants"): the
// leg lengths are the norms of the leg vectors, the Jacobian the classic rows [u_iᵀ, (r_i × u_i)ᵀ]
// on the platform's twist, the forces a wrench balance on the platform, the rotation Eigen's.
//
// Conventions (SI: m, kg, s, rad, N, N·m, J, W). Z up, gravity −g Z.
//  * Base joint i (0..5 here, 1..6 in the model) at B_i = R_b (cos β_i, sin β_i, 0), β_i =
//    120° k ∓ 15° for legs 2k, 2k+1; platform joint i at P_i = p + R a_i, a_i = r_p (cos α_i,
//    sin α_i, 0), α_i = 120° k ∓ 45° (each leg crosses to the platform pair beside its base pair).
//  * Pose (x, y, z, ψ, θ, φ): p = (x, y, z), R = Rz(ψ) Ry(θ) Rx(φ) (yaw, pitch, roll). The angular
//    velocity is ω = ψ̇ ẑ + θ̇ e_y + φ̇ e_x with e_y = Rz ŷ, e_x = Rz Ry x̂ (each angle turns about its
//    axis as carried by the rotations before it).
//  * Leg i: L_i = |P_i − B_i|, u_i = (P_i − B_i)/L_i; its actuator pushes the platform at P_i with
//    Q_i u_i (Q_i > 0 extends the leg).
//  * Masses: the platform (m_p at p, inertia diag(I_pxy, I_pxy, I_pz) in its own frame); each leg
//    m_leg lumped: half at B_i (fixed) and half a point mass m_leg/2 at P_i, riding with the platform.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace reference::gough_stewart {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180;

struct Params {
  double R_b = 0.5;      ///< [m] radius of the base joints' circle
  double r_p = 0.3;      ///< [m] radius of the platform joints' circle
  double m_p = 10;       ///< [kg] platform mass
  double I_pxy = 0.225;  ///< [kg m²] platform inertia about its own X and Y axes
  double I_pz = 0.45;    ///< [kg m²] about its own Z axis
  double m_leg = 1;      ///< [kg] leg mass (lumped)
  double g = 9.81;       ///< [m/s²]
};

/// The home pose: the platform level and centred at 0.8 m.
inline Vec6 home() { return (Vec6() << 0, 0, 0.8, 0, 0, 0).finished(); }

/// The pose (x, y, z, ψ, θ, φ) and its derivatives.
struct Motion {
  Vec6 pose, rate, acc;
};

inline Vec3 base(const Params& p, int i) {
  const double beta = (120.0 * (i / 2) + (i % 2 ? 15.0 : -15.0)) * kDegree;
  return p.R_b * Vec3(std::cos(beta), std::sin(beta), 0);
}

inline Vec3 platform_joint_local(const Params& p, int i) {
  const double alpha = (120.0 * (i / 2) + (i % 2 ? 45.0 : -45.0)) * kDegree;
  return p.r_p * Vec3(std::cos(alpha), std::sin(alpha), 0);
}

inline Mat3 rotation(const Vec6& pose) {
  return (Eigen::AngleAxisd(pose[3], Vec3::UnitZ()) * Eigen::AngleAxisd(pose[4], Vec3::UnitY()) *
          Eigen::AngleAxisd(pose[5], Vec3::UnitX()))
      .toRotationMatrix();
}

/// E with ω = E (ψ̇, θ̇, φ̇): the columns ẑ, e_y, e_x.
inline Mat3 angular_rate_map(const Vec6& pose) {
  const Mat3 Rz = Eigen::AngleAxisd(pose[3], Vec3::UnitZ()).toRotationMatrix();
  const Mat3 Ry = Eigen::AngleAxisd(pose[4], Vec3::UnitY()).toRotationMatrix();
  Mat3 E;
  E.col(0) = Vec3::UnitZ();
  E.col(1) = Rz * Vec3::UnitY();
  E.col(2) = Rz * Ry * Vec3::UnitX();
  return E;
}

inline Vec3 angular_velocity(const Vec6& pose, const Vec6& rate) {
  return angular_rate_map(pose) * rate.tail<3>();
}

/// α = dω/dt = E (ψ̈, θ̈, φ̈) + θ̇ (ψ̇ ẑ × e_y) + φ̇ ((ψ̇ ẑ + θ̇ e_y) × e_x): each axis turns with the
/// rotations before it.
inline Vec3 angular_acceleration(const Motion& m) {
  const Mat3 E = angular_rate_map(m.pose);
  const Vec3 spin_z = m.rate[3] * E.col(0), spin_zy = spin_z + m.rate[4] * E.col(1);
  return E * m.acc.tail<3>() + m.rate[4] * spin_z.cross(E.col(1)) + m.rate[5] * spin_zy.cross(E.col(2));
}

/// r_i = R a_i: the platform joint i relative to the centre, in the base frame.
inline Vec3 arm(const Params& p, int i, const Vec6& pose) { return rotation(pose) * platform_joint_local(p, i); }

inline Vec3 leg_vector(const Params& p, int i, const Vec6& pose) {
  return pose.head<3>() + arm(p, i, pose) - base(p, i);
}

/// Inverse kinematics: the leg lengths, norms of the leg vectors.
inline Vec6 leg_lengths(const Params& p, const Vec6& pose) {
  Vec6 L;
  for (int i = 0; i < 6; ++i) L[i] = leg_vector(p, i, pose).norm();
  return L;
}

/// The twist Jacobian: L̇ = J_t (ṗ, ω), row i = [u_iᵀ, (r_i × u_i)ᵀ].
inline Mat6 twist_jacobian(const Params& p, const Vec6& pose) {
  Mat6 J;
  for (int i = 0; i < 6; ++i) {
    const Vec3 u = leg_vector(p, i, pose).normalized(), r = arm(p, i, pose);
    J.row(i) << u.transpose(), r.cross(u).transpose();
  }
  return J;
}

/// The Jacobian on the pose rates: L̇ = J (ẋ, ẏ, ż, ψ̇, θ̇, φ̇) = J_t diag(I, E) q̇.
inline Mat6 jacobian(const Params& p, const Vec6& pose) {
  Mat6 J = twist_jacobian(p, pose);
  J.rightCols<3>() = J.rightCols<3>() * angular_rate_map(pose);
  return J;
}

/// Forward kinematics: Newton on |P_i − B_i| − L_i = 0 from `start`. False unless converged.
inline bool forward_kinematics(const Params& p, const Vec6& L, Vec6 start, Vec6& pose) {
  for (int it = 0; it < 50; ++it) {
    const Vec6 step = jacobian(p, start).fullPivLu().solve(leg_lengths(p, start) - L);
    start -= step;
    if (!step.allFinite()) return false;
    if (step.cwiseAbs().maxCoeff() < 1e-15) break;
  }
  pose = start;
  return (leg_lengths(p, start) - L).cwiseAbs().maxCoeff() < 1e-13;
}

/// The velocity of the platform joint i: v_Pi = ṗ + ω × r_i.
inline Vec3 joint_velocity(const Params& p, int i, const Vec6& pose, const Vec6& rate) {
  return rate.head<3>() + angular_velocity(pose, rate).cross(arm(p, i, pose));
}

/// a_Pi = p̈ + α × r_i + ω × (ω × r_i).
inline Vec3 joint_acceleration(const Params& p, int i, const Motion& m) {
  const Vec3 r = arm(p, i, m.pose), w = angular_velocity(m.pose, m.rate);
  return m.acc.head<3>() + angular_acceleration(m).cross(r) + w.cross(w.cross(r));
}

inline Vec6 leg_rates(const Params& p, const Motion& m) { return jacobian(p, m.pose) * m.rate; }

/// L̈_i = u_i·a_Pi + (|v_Pi|² − (u_i·v_Pi)²)/L_i: the derivative of L̇_i = u_i·v_Pi, with
/// u̇_i = (v_Pi − u_i (u_i·v_Pi))/L_i.
inline Vec6 leg_accelerations(const Params& p, const Motion& m) {
  Vec6 L_dd;
  for (int i = 0; i < 6; ++i) {
    const Vec3 d = leg_vector(p, i, m.pose), v = joint_velocity(p, i, m.pose, m.rate);
    const double L = d.norm();
    const Vec3 u = d / L;
    L_dd[i] = u.dot(joint_acceleration(p, i, m)) + (v.squaredNorm() - std::pow(u.dot(v), 2)) / L;
  }
  return L_dd;
}

/// Forward velocity and acceleration: q̇ = J⁻¹ L̇, q̈ = J⁻¹ (L̈ − c) with c = L̈ at q̈ = 0.
inline Vec6 pose_rates(const Params& p, const Vec6& pose, const Vec6& L_d) {
  return jacobian(p, pose).fullPivLu().solve(L_d);
}
inline Vec6 pose_accelerations(const Params& p, const Vec6& pose, const Vec6& rate, const Vec6& L_dd) {
  const Vec6 bias = leg_accelerations(p, {pose, rate, Vec6::Zero()});
  return jacobian(p, pose).fullPivLu().solve(L_dd - bias);
}

/// The wrench (force, moment about the centre) the legs must apply: Newton–Euler per body group,
/// the platform m (p̈ + g ẑ) and I_w α + ω × I_w ω (I_w = R I Rᵀ), each point mass m_leg/2 at
/// P_i (m_leg/2)(a_Pi + g ẑ) with its moment r_i × f_i.
struct Wrenches {
  Vec6 platform, legs;
};

inline Wrenches required_wrench(const Params& p, const Motion& m) {
  const Vec3 up = Vec3::UnitZ(), w = angular_velocity(m.pose, m.rate);
  const Mat3 R = rotation(m.pose);
  const Mat3 I = R * Vec3(p.I_pxy, p.I_pxy, p.I_pz).asDiagonal() * R.transpose();
  Wrenches wr;
  wr.platform << p.m_p * (m.acc.head<3>() + p.g * up), I * angular_acceleration(m) + w.cross(I * w);
  wr.legs.setZero();
  for (int i = 0; i < 6; ++i) {
    const Vec3 f = 0.5 * p.m_leg * (joint_acceleration(p, i, m) + p.g * up);
    wr.legs.head<3>() += f;
    wr.legs.tail<3>() += arm(p, i, m.pose).cross(f);
  }
  return wr;
}

/// The actuator forces by virtual work: Σ Q_i δL_i = w·δ(twist), i.e. J_tᵀ Q = w, for the whole
/// platform and for each group's share.
struct Forces {
  Vec6 Q, Q_platform, Q_legs;
};

inline Forces actuator_forces(const Params& p, const Motion& m) {
  const Wrenches w = required_wrench(p, m);
  const Eigen::FullPivLU<Mat6> Jt(twist_jacobian(p, m.pose).transpose());
  Forces f;
  f.Q_platform = Jt.solve(w.platform);
  f.Q_legs = Jt.solve(w.legs);
  f.Q = Jt.solve(w.platform + w.legs);
  return f;
}

/// Kinetic and potential energy (U = 0 at z = 0).
struct Energy {
  double T, U;
};

inline Energy energy(const Params& p, const Vec6& pose, const Vec6& rate) {
  const Vec3 w = angular_velocity(pose, rate);
  const Mat3 R = rotation(pose);
  const Vec3 w_body = R.transpose() * w;
  Energy e{0.5 * p.m_p * rate.head<3>().squaredNorm() +
               0.5 * w_body.dot(Vec3(p.I_pxy, p.I_pxy, p.I_pz).cwiseProduct(w_body)),
           p.m_p * p.g * pose[2]};
  for (int i = 0; i < 6; ++i) {
    e.T += 0.25 * p.m_leg * joint_velocity(p, i, pose, rate).squaredNorm();
    e.U += 0.5 * p.m_leg * p.g * (pose[2] + arm(p, i, pose).z());
  }
  return e;
}

}  // namespace reference::gough_stewart
