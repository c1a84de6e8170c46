// Independent reference for the Cassino Parallel Manipulator (CaPaMan) of Carvalho & Ceccarelli,
// "The Inverse Dynamics of Cassino Parallel Manipulator" (paper 002), written by hand from the
// paper and from textbook mechanics. It must not include generated code nor share the generator's
// derivation (docs/architecture.md, "Invariants"). Write-up: docs/capaman.md.
//
// Conventions as in docs/capaman.md. SI units: m, kg, s, rad, N, N·m, J, W.
//  * Legs k = 0, 1, 2 here are the paper's k = 1, 2, 3, at δ_k = 2πk/3. Leg frame k: origin
//    O_k = r_b X_k (middle of the frame link a_k), X_k = (cos δ_k, sin δ_k, 0) radial,
//    Y_k = (−sin δ_k, cos δ_k, 0) tangential, Z up.
//  * Articulated parallelogram in the plane (Y_k, Z) through O_k: crank b pivots at O_k − (c/2) Y_k,
//    follower d at O_k + (c/2) Y_k, both of length b at the angle α_k from Y_k towards Z; the
//    coupler c translates, its middle at O_k + b r_k with r_k = cos α_k Y_k + sin α_k Z; the
//    vertical rod CB (height h) stands on the coupler's middle; the passive slider SJ moves the ball
//    joint along X_k by s_k:  H_k = O_k + s_k X_k + b cos α_k Y_k + (b sin α_k + h) Z.
//  * Platform: centre H = (x, y, z), rotation R = Rz(yaw)·Ry(pitch)·Rx(roll) (Z-Y-X); ball joint k
//    at H + R r_p u_k with u_k = (cos δ_k, sin δ_k, 0) (= X_k). Closure Γ_k = H + R r_p u_k − H_k
//    (9 equations); dependent coordinates q = (x, y, z, yaw, pitch, roll, s1, s2, s3).
//  * ω is the platform's angular velocity in the base frame; F_k = F_ky Y_k + F_kz Z is the force
//    the leg k exerts ON the platform at H_k (sliders frictionless: no X_k component).
//  * Q_k is the actuator torque on crank k about X_k, positive in the sense of increasing α_k.
//  * Platform inertia (NOT in the paper): thin uniform disc of radius r_p, I_xx = I_yy = m r_p²/4,
//    I_zz = m r_p²/2 in the platform frame, centre of mass at H.
//
// Findings about the paper (derived below and checked in test_capaman_reference.cpp):
//  * Eq. 1 uses the rotation R = Rz(θ)·Ry(π/2 − φ)·Rz(ψ) (φ = elevation of the platform normal,
//    90° = level); with that, only one symbol is wrong: in y the last factor is sin θ, not "sin ϕ".
//    ψ is 0/0 when the platform is level (the paper's own example): only θ + ψ is defined there.
//  * Eq. 5 is right (it is Σ F_k and Σ u_k × F_k written out).
//  * Eq. 7 is the moment of F_k about the crank pivot, as if coupler and rod were welded to the
//    crank. By virtual work (the coupler translates with the crank tip) the platform's share is
//    τ_Pk = F_k · ∂H_k/∂α_k = b (F_kz cos α_k − F_ky sin α_k); eq. 7 adds (c/2) F_kz − h F_ky.
//  * Eq. 10 likewise takes the coupler's weight about the crank pivot, (b cos α + c/2) m_c g instead
//    of b cos α m_c g, leaves out the weight of crank and follower, and its γ (eq. 11) is printed as
//    tg⁻¹(F_y/F_z) — not the direction of the force it multiplies; see legs_share_eq10.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace reference::capaman {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat93 = Eigen::Matrix<double, 9, 3>;

constexpr double kPi = 3.14159265358979323846;

/// Prototype data of §4 (SI) plus the assumed platform inertia. The disc inertia defaults are
/// computed from the defaults of m and r_p; set I_pxx..I_pzz again if you change those.
struct Params {
  double b = 0.080;     ///< [m] crank and follower length b_k
  double h = 0.116;     ///< [m] height of the rod CB above the coupler's middle
  double c = 0.200;     ///< [m] coupler length (= frame link length a_k)
  double r_p = 0.1095;  ///< [m] radius of the ball joints on the platform
  double r_b = 0.1095;  ///< [m] radius of the leg origins O_k on the base
  double m = 2.912;     ///< [kg] movable platform
  double m_b = 0.103;   ///< [kg] crank b_k
  double m_d = 0.103;   ///< [kg] follower d_k
  double m_c = 0.547;   ///< [kg] coupler c_k (with the slider guide; the rod CB is massless)
  double I_Gb = 0.00013;  ///< [kg m²] crank about its centre, about the axis X_k
  double I_Gd = 0.00013;  ///< [kg m²] follower about its centre, about the axis X_k
  double I_Gc = 0.0027;   ///< [kg m²] coupler (translates: never enters the dynamics)
  double g = 9.81;        ///< [m/s²] gravity, along −Z
  double I_pxx = m * r_p * r_p / 4;  ///< [kg m²] platform, body frame (assumption: thin disc)
  double I_pyy = m * r_p * r_p / 4;  ///< [kg m²] platform, body frame (assumption: thin disc)
  double I_pzz = m * r_p * r_p / 2;  ///< [kg m²] platform, body frame (assumption: thin disc)
};

// ---------------------------------------------------------------------------------------------
// Geometry of the legs (§2, Fig. 1)
// ---------------------------------------------------------------------------------------------

/// δ_k [rad] of leg k = 0, 1, 2 (the paper's δ_1..δ_3 = 0, 2π/3, 4π/3, eq. 6).
inline double leg_angle(int k) { return 2 * kPi * k / 3; }

/// X_k: radial unit vector of leg k, the slider's direction (also u_k of eq. 6 without r_p R).
inline Vec3 leg_x(int k) { return Vec3(std::cos(leg_angle(k)), std::sin(leg_angle(k)), 0); }

/// Y_k: tangential unit vector of leg k, the parallelogram's horizontal axis.
inline Vec3 leg_y(int k) { return Vec3(-std::sin(leg_angle(k)), std::cos(leg_angle(k)), 0); }

/// O_k = r_b X_k [m]: middle of the frame link of leg k.
inline Vec3 leg_origin(const Params& p, int k) { return p.r_b * leg_x(k); }

/// r_k = cos α Y_k + sin α Z: unit vector along crank and follower of leg k at crank angle α [rad].
inline Vec3 link_direction(int k, double alpha) {
  return std::cos(alpha) * leg_y(k) + std::sin(alpha) * Vec3::UnitZ();
}

/// t_k = ∂r_k/∂α = −sin α Y_k + cos α Z: direction of the crank tip's velocity.
inline Vec3 link_tangent(int k, double alpha) {
  return -std::sin(alpha) * leg_y(k) + std::cos(alpha) * Vec3::UnitZ();
}

/// Crank pivot O_k − (c/2) Y_k [m].
inline Vec3 crank_pivot(const Params& p, int k) { return leg_origin(p, k) - p.c / 2 * leg_y(k); }

/// Follower pivot O_k + (c/2) Y_k [m].
inline Vec3 follower_pivot(const Params& p, int k) { return leg_origin(p, k) + p.c / 2 * leg_y(k); }

/// Crank tip (= left end of the coupler) [m].
inline Vec3 crank_tip(const Params& p, int k, double alpha) {
  return crank_pivot(p, k) + p.b * link_direction(k, alpha);
}

/// Follower tip (= right end of the coupler) [m].
inline Vec3 follower_tip(const Params& p, int k, double alpha) {
  return follower_pivot(p, k) + p.b * link_direction(k, alpha);
}

/// Coupler's middle O_k + b r_k [m] (its mass centre, §3.2; the foot of the rod CB).
inline Vec3 coupler_centre(const Params& p, int k, double alpha) {
  return leg_origin(p, k) + p.b * link_direction(k, alpha);
}

/// Crank's mass centre pivot + (b/2) r_k [m] (§3.2: mass centres at the figure centres).
inline Vec3 crank_centre(const Params& p, int k, double alpha) {
  return crank_pivot(p, k) + p.b / 2 * link_direction(k, alpha);
}

/// Follower's mass centre [m].
inline Vec3 follower_centre(const Params& p, int k, double alpha) {
  return follower_pivot(p, k) + p.b / 2 * link_direction(k, alpha);
}

/// Ball-joint centre of leg k, H_k = O_k + s X_k + b cos α Y_k + (b sin α + h) Z [m], for the
/// crank angle α [rad] and the slide s [m].
inline Vec3 leg_joint(const Params& p, int k, double alpha, double s) {
  return coupler_centre(p, k, alpha) + s * leg_x(k) + p.h * Vec3::UnitZ();
}

/// ∂H_k/∂α = b t_k [m/rad]: the only way the crank moves H_k (the coupler translates).
inline Vec3 leg_joint_dalpha(const Params& p, int k, double alpha) {
  return p.b * link_tangent(k, alpha);
}

/// ∂²H_k/∂α² = −b r_k [m/rad²].
inline Vec3 leg_joint_dalpha2(const Params& p, int k, double alpha) {
  return -p.b * link_direction(k, alpha);
}

/// The paper's leg-plane coordinates of H_k used by eq. 1: y_k = b cos α_k, z_k = b sin α_k + h [m].
inline void leg_plane_coordinates(const Params& p, const Vec3& alpha, Vec3& y, Vec3& z) {
  for (int k = 0; k < 3; ++k) {
    y[k] = p.b * std::cos(alpha[k]);
    z[k] = p.b * std::sin(alpha[k]) + p.h;
  }
}

// ---------------------------------------------------------------------------------------------
// Rotations
// ---------------------------------------------------------------------------------------------

inline Mat3 rot_x(double a) {
  Mat3 R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}
inline Mat3 rot_y(double a) {
  Mat3 R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}
inline Mat3 rot_z(double a) {
  Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

/// [v]×: the matrix of v × (·).
inline Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return S;
}

/// R = Rz(yaw)·Ry(pitch)·Rx(roll) from angles = (yaw, pitch, roll) [rad] (the model's convention).
inline Mat3 rotation_zyx(const Vec3& angles) {
  return rot_z(angles[0]) * rot_y(angles[1]) * rot_x(angles[2]);
}

/// (yaw, pitch, roll) [rad] of a rotation matrix, pitch in [−π/2, π/2] (regular for |pitch| < π/2).
inline Vec3 zyx_angles(const Mat3& R) {
  const double sp = std::fmax(-1.0, std::fmin(1.0, -R(2, 0)));
  return Vec3(std::atan2(R(1, 0), R(0, 0)), std::asin(sp), std::atan2(R(2, 1), R(2, 2)));
}

/// E(yaw, pitch): ω = E (yaw_d, pitch_d, roll_d) in the base frame; columns Z, Rz(yaw) Y,
/// Rz(yaw) Ry(pitch) X (the axes of the three elementary rotations); det E = cos(pitch).
inline Mat3 angular_velocity_map(const Vec3& angles) {
  Mat3 E;
  E.col(0) = Vec3::UnitZ();
  E.col(1) = rot_z(angles[0]) * Vec3::UnitY();
  E.col(2) = rot_z(angles[0]) * rot_y(angles[1]) * Vec3::UnitX();
  return E;
}

/// Ė for the angle rates angles_d [rad/s]: ω̇ = E ä + Ė ȧ [rad/s²]. Each column is the rate of a
/// rotating axis: (yaw_d Z) × (Rz Y) and (yaw_d Z + pitch_d Rz Y) × (Rz Ry X).
inline Mat3 angular_velocity_map_dot(const Vec3& angles, const Vec3& angles_d) {
  const Mat3 E = angular_velocity_map(angles);
  Mat3 Ed;
  Ed.col(0).setZero();
  Ed.col(1) = (angles_d[0] * E.col(0)).cross(E.col(1));
  Ed.col(2) = (angles_d[0] * E.col(0) + angles_d[1] * E.col(1)).cross(E.col(2));
  return Ed;
}

/// Regularity test of an LU factorisation: smallest over largest |pivot| above 1e-10 (a cheap
/// stand-in for the condition number; Eigen's rcond() trips -Wmaybe-uninitialized on g++ 12).
template <class LU>
bool is_regular(const LU& lu) {
  const auto d = lu.matrixLU().diagonal().cwiseAbs();
  return d.allFinite() && d.minCoeff() > 1e-10 * d.maxCoeff();
}

// ---------------------------------------------------------------------------------------------
// Closure and its Jacobians
// ---------------------------------------------------------------------------------------------

/// Dependent coordinates: platform centre H [m], angles (yaw, pitch, roll) [rad], slides s [m].
struct Pose {
  Vec3 H = Vec3::Zero();
  Vec3 angles = Vec3::Zero();
  Vec3 s = Vec3::Zero();
};

/// q = (x, y, z, yaw, pitch, roll, s1, s2, s3).
inline Vec9 pose_vector(const Pose& q) {
  Vec9 v;
  v << q.H, q.angles, q.s;
  return v;
}
inline Pose pose_from_vector(const Vec9& v) {
  Pose q;
  q.H = v.segment<3>(0);
  q.angles = v.segment<3>(3);
  q.s = v.segment<3>(6);
  return q;
}

/// Home pose = the assembly at α_k = 90° (H = (0, 0, b + h), no rotation, s_k = r_p − r_b).
inline Pose home_pose(const Params& p) {
  Pose q;
  q.H = Vec3(0, 0, p.b + p.h);
  q.s = Vec3::Constant(p.r_p - p.r_b);
  return q;
}

/// Platform ball joint k, H + R r_p u_k [m] (eqs. 4, 6).
inline Vec3 platform_joint(const Params& p, const Pose& q, int k) {
  return q.H + rotation_zyx(q.angles) * (p.r_p * leg_x(k));
}

/// Closure Γ = (Γ_1; Γ_2; Γ_3), Γ_k = H + R r_p u_k − H_k(α_k, s_k) [m]; zero on the mechanism.
inline Vec9 closure(const Params& p, const Vec3& alpha, const Pose& q) {
  Vec9 G;
  for (int k = 0; k < 3; ++k)
    G.segment<3>(3 * k) = platform_joint(p, q, k) - leg_joint(p, k, alpha[k], q.s[k]);
  return G;
}

/// ∂Γ/∂q [m, m/rad] for q = (x, y, z, yaw, pitch, roll, s1, s2, s3). Hand-derived: ∂/∂H = I;
/// ∂(R ρ⁰)/∂angle_j = e_j × (R ρ⁰) with e_j the columns of E (∂Rz/∂yaw = [Z]× Rz, and so on),
/// i.e. −[ρ_k]× E with ρ_k = R r_p u_k; ∂Γ_k/∂s_k = −X_k.
inline Mat9 closure_jacobian_dep(const Params& p, const Pose& q) {
  const Mat3 R = rotation_zyx(q.angles);
  const Mat3 E = angular_velocity_map(q.angles);
  Mat9 J = Mat9::Zero();
  for (int k = 0; k < 3; ++k) {
    const Vec3 rho = R * (p.r_p * leg_x(k));
    J.block<3, 3>(3 * k, 0).setIdentity();
    J.block<3, 3>(3 * k, 3) = -skew(rho) * E;
    J.block<3, 1>(3 * k, 6 + k) = -leg_x(k);
  }
  return J;
}

/// ∂Γ/∂α [m/rad]: column k is −∂H_k/∂α_k = −b t_k in the rows of leg k.
inline Mat93 closure_jacobian_ind(const Params& p, const Vec3& alpha) {
  Mat93 J = Mat93::Zero();
  for (int k = 0; k < 3; ++k) J.block<3, 1>(3 * k, k) = -leg_joint_dalpha(p, k, alpha[k]);
  return J;
}

// ---------------------------------------------------------------------------------------------
// Direct kinematics by Newton (numeric; the closed form of eq. 1 is further below)
// ---------------------------------------------------------------------------------------------

/// Direct position kinematics: the pose q for crank angles α [rad], by Newton's method with a
/// backtracking line search on the 9 closure equations, starting from `warm_start` (or the home
/// pose). Returns false, leaving `out` untouched, if the mechanism does not assemble (no
/// convergence to |Γ| ≤ tol [m] in max_iterations), if ∂Γ/∂q is singular there, or on non-finite
/// input. Yaw and roll are returned in (−π, π].
inline bool forward_kinematics(const Params& p, const Vec3& alpha, Pose& out,
                               const Pose* warm_start = nullptr, int max_iterations = 60,
                               double tol = 1e-13) {
  if (!alpha.allFinite()) return false;
  Vec9 q = pose_vector(warm_start ? *warm_start : home_pose(p));
  Vec9 G = closure(p, alpha, pose_from_vector(q));
  for (int it = 0; it <= max_iterations; ++it) {
    const Mat9 J = closure_jacobian_dep(p, pose_from_vector(q));
    const Eigen::PartialPivLU<Mat9> lu(J);
    if (!is_regular(lu)) return false;  // singular: no regular assembly here
    if (G.norm() <= tol) {
      Pose r = pose_from_vector(q);
      if (!(std::cos(r.angles[1]) > 1e-9)) return false;  // pitch ±90°: angles undefined
      for (int j : {0, 2}) r.angles[j] = std::remainder(r.angles[j], 2 * kPi);
      out = r;
      return true;
    }
    const Vec9 dq = lu.solve(-G);
    double t = 1;
    Vec9 qn = q + dq, Gn = closure(p, alpha, pose_from_vector(qn));
    while (!(Gn.norm() < (1 - 1e-4 * t) * G.norm()) && t > 1e-6) {  // Armijo backtracking
      t /= 2;
      qn = q + t * dq;
      Gn = closure(p, alpha, pose_from_vector(qn));
    }
    if (!(Gn.norm() < G.norm())) return false;  // stalled at a minimum of |Γ| > 0: no assembly
    q = qn;
    G = Gn;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Velocity and acceleration (closure differentiated once and twice, solved linearly)
// ---------------------------------------------------------------------------------------------

/// Platform velocity state: v = Ḣ [m/s], ω [rad/s] (base frame), angle rates [rad/s], ṡ [m/s].
struct Rates {
  Vec3 v = Vec3::Zero(), omega = Vec3::Zero(), angles_d = Vec3::Zero(), s_d = Vec3::Zero();
};

/// Platform acceleration state: a = Ḧ [m/s²], ω̇ [rad/s²], angle accelerations [rad/s²], s̈ [m/s²].
struct Accelerations {
  Vec3 a = Vec3::Zero(), omega_d = Vec3::Zero(), angles_dd = Vec3::Zero(), s_dd = Vec3::Zero();
};

/// Matrix A of the velocity closure in the unknowns (v, ω, ṡ): leg k's rows say
/// v + ω × ρ_k − ṡ_k X_k = Ḣ_k (ρ_k = R r_p u_k), i.e. A = [I, −[ρ_k]×, −X_k e_kᵀ] per leg.
inline Mat9 velocity_matrix(const Params& p, const Pose& q) {
  const Mat3 R = rotation_zyx(q.angles);
  Mat9 A = Mat9::Zero();
  for (int k = 0; k < 3; ++k) {
    A.block<3, 3>(3 * k, 0).setIdentity();
    A.block<3, 3>(3 * k, 3) = -skew(R * (p.r_p * leg_x(k)));
    A.block<3, 1>(3 * k, 6 + k) = -leg_x(k);
  }
  return A;
}

/// Forward velocity: (v, ω, ṡ) from A x = (Ḣ_k = b α̇_k t_k), then angle rates = E⁻¹ ω; pose q must
/// be the assembly for α [rad]; α̇ [rad/s]. False if A or E is singular.
inline bool forward_velocity(const Params& p, const Vec3& alpha, const Pose& q, const Vec3& alpha_d,
                             Rates& out) {
  const Eigen::PartialPivLU<Mat9> lu(velocity_matrix(p, q));
  if (!is_regular(lu)) return false;
  Vec9 rhs;
  for (int k = 0; k < 3; ++k)
    rhs.segment<3>(3 * k) = leg_joint_dalpha(p, k, alpha[k]) * alpha_d[k];
  const Vec9 x = lu.solve(rhs);
  const Mat3 E = angular_velocity_map(q.angles);
  if (!(std::fabs(E.determinant()) > 1e-12)) return false;
  out.v = x.segment<3>(0);
  out.omega = x.segment<3>(3);
  out.s_d = x.segment<3>(6);
  out.angles_d = E.partialPivLu().solve(out.omega);
  return true;
}

/// Forward acceleration: the closure differentiated twice,
///   a + ω̇ × ρ_k + ω × (ω × ρ_k) − s̈_k X_k = b α̈_k t_k − b α̇_k² r_k,
/// solved for (a, ω̇, s̈) with the same A; angle accelerations = E⁻¹ (ω̇ − Ė ȧ). Units as in Rates.
inline bool forward_acceleration(const Params& p, const Vec3& alpha, const Pose& q, const Vec3& alpha_d,
                                 const Rates& rates, const Vec3& alpha_dd, Accelerations& out) {
  const Eigen::PartialPivLU<Mat9> lu(velocity_matrix(p, q));
  if (!is_regular(lu)) return false;
  const Mat3 R = rotation_zyx(q.angles);
  Vec9 rhs;
  for (int k = 0; k < 3; ++k) {
    const Vec3 rho = R * (p.r_p * leg_x(k));
    rhs.segment<3>(3 * k) = leg_joint_dalpha(p, k, alpha[k]) * alpha_dd[k] +
                            leg_joint_dalpha2(p, k, alpha[k]) * alpha_d[k] * alpha_d[k] -
                            rates.omega.cross(rates.omega.cross(rho));
  }
  const Vec9 x = lu.solve(rhs);
  const Mat3 E = angular_velocity_map(q.angles);
  if (!(std::fabs(E.determinant()) > 1e-12)) return false;
  out.a = x.segment<3>(0);
  out.omega_d = x.segment<3>(3);
  out.s_dd = x.segment<3>(6);
  out.angles_dd =
      E.partialPivLu().solve(out.omega_d - angular_velocity_map_dot(q.angles, rates.angles_d) * rates.angles_d);
  return true;
}

/// A full consistent state of the mechanism.
struct State {
  Vec3 alpha = Vec3::Zero();     ///< [rad] crank angles
  Vec3 alpha_d = Vec3::Zero();   ///< [rad/s]
  Vec3 alpha_dd = Vec3::Zero();  ///< [rad/s²]
  Pose pose;
  Rates rates;
  Accelerations acc;
};

/// State from the joint motion α [rad], α̇ [rad/s], α̈ [rad/s²] through forward_kinematics,
/// forward_velocity and forward_acceleration; false (s unspecified) where any of them fails.
inline bool state_from_joint(const Params& p, const Vec3& alpha, const Vec3& alpha_d, const Vec3& alpha_dd,
                             State& s, const Pose* warm_start = nullptr) {
  s.alpha = alpha;
  s.alpha_d = alpha_d;
  s.alpha_dd = alpha_dd;
  return forward_kinematics(p, alpha, s.pose, warm_start) &&
         forward_velocity(p, alpha, s.pose, alpha_d, s.rates) &&
         forward_acceleration(p, alpha, s.pose, alpha_d, s.rates, alpha_dd, s.acc);
}

// ---------------------------------------------------------------------------------------------
// The paper's closed-form direct kinematics, eq. 1
// ---------------------------------------------------------------------------------------------
//
// Derivation (what fixes the convention and exposes the typo). With R = [R_ij] and ρ_k = r_p R u_k,
// the Z and Y_k components of the closure give z_k = z + r_p (R31 cos δ_k + R32 sin δ_k) and
// y_k = Y_k·H + r_p Y_kᵀ R u_k. Hence z = Σz_k/3, R31 = (z1 − z)/r_p, R32 = (z2 − z3)/(√3 r_p),
// Σy_k = (3/2) r_p (R21 − R12), y3 − y2 = √3 x − √3 r_p (R11 − R22)/2, y1 = y + r_p R21.
// With R = Rz(θ) Ry(β) Rz(ψ): R31 = −sin β cos ψ, R32 = sin β sin ψ, R21 − R12 = (1 + cos β) sin(θ + ψ),
// R11 − R22 = −(1 − cos β) cos(θ − ψ), R21 = sin θ cos β cos ψ + cos θ sin ψ. Eq. 1 is exactly this
// with cos β = sin φ, i.e. β = π/2 − φ, and its sign rule (z ≥ z1 ⇒ cos φ ≥ 0) makes β ≥ 0 when
// cos ψ > 0 (ψ from the principal tan⁻¹). So the paper's R = Rz(θ)·Ry(π/2 − φ)·Rz(ψ).

/// Platform pose in the paper's terms: H [m] and (θ, φ, ψ) [rad] of eq. 1.
struct PaperPose {
  Vec3 H = Vec3::Zero();
  double theta = 0, phi = kPi / 2, psi = 0;
};

/// The paper's rotation R = Rz(θ)·Ry(π/2 − φ)·Rz(ψ) (deduced from eq. 1, see above).
inline Mat3 paper_rotation(double theta, double phi, double psi) {
  return rot_z(theta) * rot_y(kPi / 2 - phi) * rot_z(psi);
}

/// Eq. 1 exactly as printed, from the leg-plane coordinates y_k, z_k [m] of H_k. The only
/// interpretations: the second glyph "ϕ" in y is read as the φ it looks like (so y contains
/// sin²φ), tan⁻¹ is the principal value of the printed quotient, and ψ = 0 when that quotient is
/// 0/0 (level platform, where eq. 1 is undefined). False if an asin/acos argument leaves [−1, 1].
inline bool eq1_printed(const Params& p, const Vec3& y, const Vec3& z, PaperPose& out) {
  const double rp = p.r_p, r3 = std::sqrt(3.0);
  const double num = r3 * (z[2] - z[1]), den = 2 * z[0] - z[1] - z[2];
  const double psi = (num == 0 && den == 0) ? 0.0 : std::atan(num / den);
  const double zc = (z[0] + z[1] + z[2]) / 3;
  const double quad = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] - z[0] * z[1] - z[1] * z[2] - z[0] * z[2];
  const double cphi = (zc >= z[0] ? 1.0 : -1.0) * 2 / (3 * rp) * std::sqrt(std::fmax(quad, 0.0));
  if (!(std::fabs(cphi) <= 1)) return false;
  const double phi = std::acos(cphi);
  const double st = 2 * (y[0] + y[1] + y[2]) / (3 * rp * (1 + std::sin(phi)));
  if (!(std::fabs(st) <= 1)) return false;
  const double theta = std::asin(st) - psi;
  out.theta = theta;
  out.phi = phi;
  out.psi = psi;
  out.H[0] = (y[2] - y[1]) / r3 - rp / 2 * (1 - std::sin(phi)) * std::cos(psi - theta);
  out.H[1] = y[0] - rp * (std::sin(psi) * std::cos(theta) + std::cos(psi) * std::sin(phi) * std::sin(phi));
  out.H[2] = zc;
  return true;
}

/// Eq. 1 corrected: y = y1 − r_p (sin ψ cos θ + cos ψ sin φ sin θ) (the printed "sin ϕ" is sin θ);
/// ψ and the sign of cos φ are taken together from (z − z1, (z2 − z3)/√3) = r_p sin β (cos ψ, sin ψ),
/// ψ ∈ (−π/2, π/2] (same as the printed tan⁻¹ and sign rule wherever 2z1 ≠ z2 + z3, and defined at
/// 2z1 = z2 + z3); ψ = 0 for a level platform (then only θ + ψ is defined). Units as eq1_printed.
/// False if the platform cannot close (|sin β| > 1 or |sin(θ + ψ)| > 1), which is exact: these
/// two conditions are necessary and sufficient for the assembly.
inline bool eq1_corrected(const Params& p, const Vec3& y, const Vec3& z, PaperPose& out) {
  const double rp = p.r_p, r3 = std::sqrt(3.0);
  const double zc = (z[0] + z[1] + z[2]) / 3;
  const double A = zc - z[0], B = (z[1] - z[2]) / r3;  // = r_p sin β (cos ψ, sin ψ)
  const double tilt = std::hypot(A, B) / rp;           // |sin β| = 2/(3 r_p) √(quadratic form)
  if (!(tilt <= 1)) return false;
  double psi = 0, sb = 0;
  if (tilt > 0) {
    psi = std::atan2(B, A);
    sb = tilt;
    if (psi > kPi / 2) {
      psi -= kPi;
      sb = -tilt;
    } else if (psi <= -kPi / 2) {
      psi += kPi;
      sb = -tilt;
    }
  }
  const double phi = std::acos(sb);            // cos φ = sin β, φ ∈ [0, π]
  const double sphi = std::sqrt(1 - sb * sb);  // sin φ = cos β ≥ 0
  const double st = 2 * (y[0] + y[1] + y[2]) / (3 * rp * (1 + sphi));
  if (!(std::fabs(st) <= 1)) return false;
  const double theta = std::asin(st) - psi;
  out.theta = theta;
  out.phi = phi;
  out.psi = psi;
  out.H[0] = (y[2] - y[1]) / r3 - rp / 2 * (1 - sphi) * std::cos(psi - theta);
  out.H[1] = y[0] - rp * (std::sin(psi) * std::cos(theta) + std::cos(psi) * sphi * std::sin(theta));
  out.H[2] = zc;
  return true;
}

/// Convenience: eq1_corrected from the crank angles α [rad].
inline bool eq1_corrected(const Params& p, const Vec3& alpha, PaperPose& out) {
  Vec3 y, z;
  leg_plane_coordinates(p, alpha, y, z);
  return eq1_corrected(p, y, z, out);
}

/// Convenience: eq1_printed from the crank angles α [rad].
inline bool eq1_printed(const Params& p, const Vec3& alpha, PaperPose& out) {
  Vec3 y, z;
  leg_plane_coordinates(p, alpha, y, z);
  return eq1_printed(p, y, z, out);
}

// ---------------------------------------------------------------------------------------------
// Newton–Euler of the platform, eqs. 3–6
// ---------------------------------------------------------------------------------------------

/// Platform inertia tensor about H in the base frame, I = R I_c Rᵀ [kg m²] (§3.1; I_c assumed).
inline Mat3 platform_inertia(const Params& p, const Mat3& R) {
  return R * Eigen::Vector3d(p.I_pxx, p.I_pyy, p.I_pzz).asDiagonal() * R.transpose();
}

/// Eq. 5 as printed: the resultant (F_x, F_y, F_z, N_x, N_y, N_z) = M f of the unknown joint forces
/// f = (F1y, F2y, F3y, F1z, F2z, F3z) [N], with u_k = r_p R (cos δ_k, sin δ_k, 0) [m] (eq. 6).
inline Mat6 eq5_matrix(const Params& p, const Mat3& R) {
  Vec3 u[3];
  for (int k = 0; k < 3; ++k) u[k] = p.r_p * R * leg_x(k);
  const double s3 = std::sqrt(3.0) / 2;
  Mat6 M = Mat6::Zero();
  // columns:   F1y              F2y                                 F3y
  M.row(0) << 0, -s3, s3, 0, 0, 0;
  M.row(1) << 1, -0.5, -0.5, 0, 0, 0;
  M.row(2) << 0, 0, 0, 1, 1, 1;
  M.row(3) << -u[0][2], 0.5 * u[1][2], 0.5 * u[2][2], u[0][1], u[1][1], u[2][1];
  M.row(4) << 0, -s3 * u[1][2], s3 * u[2][2], -u[0][0], -u[1][0], -u[2][0];
  M.row(5) << u[0][0], 0.5 * (std::sqrt(3.0) * u[1][1] - u[1][0]), -0.5 * (std::sqrt(3.0) * u[2][1] + u[2][0]),
      0, 0, 0;
  return M;
}

/// The same resultant from eq. 4 directly: columns (Y_k; ρ_k × Y_k) for F_ky, (Z; ρ_k × Z) for F_kz.
inline Mat6 resultant_matrix(const Params& p, const Mat3& R) {
  Mat6 M;
  for (int k = 0; k < 3; ++k) {
    const Vec3 rho = p.r_p * R * leg_x(k);
    M.block<3, 1>(0, k) = leg_y(k);
    M.block<3, 1>(3, k) = rho.cross(leg_y(k));
    M.block<3, 1>(0, 3 + k) = Vec3::UnitZ();
    M.block<3, 1>(3, 3 + k) = rho.cross(Vec3::UnitZ());
  }
  return M;
}

/// Joint forces on the platform F_ky, F_kz [N] (in leg frame k) from eqs. 3–6 with F_ext = N_ext = 0:
/// Σ F_k = m (a_H + g Z), Σ ρ_k × F_k = I ω̇ + ω × (I ω). False if the 6×6 system is singular.
inline bool platform_forces(const Params& p, const State& s, Vec3& F_y, Vec3& F_z) {
  const Mat3 R = rotation_zyx(s.pose.angles);
  const Mat3 I = platform_inertia(p, R);
  Vec6 rhs;
  rhs << p.m * (s.acc.a + p.g * Vec3::UnitZ()), I * s.acc.omega_d + s.rates.omega.cross(I * s.rates.omega);
  const Eigen::PartialPivLU<Mat6> lu(eq5_matrix(p, R));
  if (!is_regular(lu)) return false;
  const Vec6 f = lu.solve(rhs);
  F_y = f.head<3>();
  F_z = f.tail<3>();
  return true;
}

/// F_k = F_ky Y_k + F_kz Z [N], the force of leg k on the platform in the base frame.
inline Vec3 joint_force(int k, const Vec3& F_y, const Vec3& F_z) {
  return F_y[k] * leg_y(k) + F_z[k] * Vec3::UnitZ();
}

// ---------------------------------------------------------------------------------------------
// Crank torques: exact (virtual work) and the paper's eqs. 7, 10–11
// ---------------------------------------------------------------------------------------------

/// Platform's share of the crank torques, exact [N·m]: the platform pushes the leg with −F_k at
/// H_k; the leg's massless part (rod, slider; inertia is in legs_share_*) is in equilibrium, so by
/// virtual work Q δα = F_k·δH_k = F_k·(b t_k δα + X_k δs) and F_k ⊥ X_k:
/// τ_Pk = F_k·∂H_k/∂α_k = b (F_kz cos α_k − F_ky sin α_k). Replaces eq. 7.
inline Vec3 platform_share_exact(const Params& p, const Vec3& alpha, const Vec3& F_y, const Vec3& F_z) {
  Vec3 tau;
  for (int k = 0; k < 3; ++k) tau[k] = joint_force(k, F_y, F_z).dot(leg_joint_dalpha(p, k, alpha[k]));
  return tau;
}

/// Eq. 7 as printed [N·m]: τ_Pk = F_kz (b cos α_k + c/2) − F_ky (b sin α_k + h), the moment of
/// F_k about the crank pivot (exact minus this = −((c/2) F_kz − h F_ky)).
inline Vec3 platform_share_eq7(const Params& p, const Vec3& alpha, const Vec3& F_y, const Vec3& F_z) {
  Vec3 tau;
  for (int k = 0; k < 3; ++k)
    tau[k] = F_z[k] * (p.b * std::cos(alpha[k]) + p.c / 2) - F_y[k] * (p.b * std::sin(alpha[k]) + p.h);
  return tau;
}

/// Legs' share of crank k's torque, exact [N·m], by virtual work of crank, follower and coupler:
/// τ_Mk = Σ_bodies (m a_G − m g⃗)·∂G/∂α + (I_Gb + I_Gd) α̈, with ∂G/∂α = (b/2) t for the mass
/// centres of crank and follower, b t for the translating coupler, a_G = ∂G/∂α α̈ − (lever) α̇² r.
inline double legs_share_exact(const Params& p, int k, double alpha, double alpha_d, double alpha_dd) {
  const Vec3 r = link_direction(k, alpha), t = link_tangent(k, alpha);
  const Vec3 gvec(0, 0, -p.g);
  const auto body = [&](double mass, double lever) {
    const Vec3 dG = lever * t;                                         // ∂G/∂α
    const Vec3 a = lever * (alpha_dd * t - alpha_d * alpha_d * r);      // a_G
    return (mass * a - mass * gvec).dot(dG);
  };
  return body(p.m_b, p.b / 2) + p.I_Gb * alpha_dd + body(p.m_d, p.b / 2) + p.I_Gd * alpha_dd +
         body(p.m_c, p.b);
}

/// Closed form of legs_share_exact (Lagrange: the leg's T = ½ J α̇² with constant J):
/// τ_Mk = J α̈ + g b cos α (m_b/2 + m_d/2 + m_c), J = I_Gb + I_Gd + (m_b + m_d) b²/4 + m_c b² [kg m²].
inline double legs_share_closed_form(const Params& p, double alpha, double alpha_dd) {
  const double J = p.I_Gb + p.I_Gd + (p.m_b + p.m_d) * p.b * p.b / 4 + p.m_c * p.b * p.b;
  return J * alpha_dd + p.g * p.b * std::cos(alpha) * (p.m_b / 2 + p.m_d / 2 + p.m_c);
}

/// How to read γ_k of eq. 11 (the printed formula does not give the direction of F_23).
enum class GammaReading {
  printed,          ///< γ = tg⁻¹(F_y/F_z) of the printed components, principal value
  force_direction,  ///< γ = direction angle from Y_k (towards Z) of the crank's force on the coupler
};

/// Crank-tip acceleration in leg k's plane [m/s²]: (Y_k, Z) components of b (α̈ t − α̇² r); the
/// coupler has it, crank and follower centres have half of it (common direction β_k of eq. 11).
inline void tip_acceleration(const Params& p, double alpha, double alpha_d, double alpha_dd, double& ay,
                             double& az) {
  ay = p.b * (-alpha_dd * std::sin(alpha) - alpha_d * alpha_d * std::cos(alpha));
  az = p.b * (alpha_dd * std::cos(alpha) - alpha_d * alpha_d * std::sin(alpha));
}

/// Eq. 10 with eqs. 8, 9, 11 as printed [N·m], for one leg:
///   τ_M = 2 l_b F_inb sin(α − β − π) + F_23 b sin(α + π − γ) + (b cos α + c/2) m_c g,
///   l_b = b/2 + I_Gb α̈ / (F_inb sin(α − β + π)),
///   F_23 = |(F_inc [cos(β + π) + sin(π − β)/(2 tan α)], F_inc sin(β + π)/2)|, γ per `reading`.
/// Interpretations: F_inb = m_b |a_Gb| and F_inc = m_c |a_Gc| are magnitudes (eq. 8 as vectors,
/// their directions carried by β); β = atan2 of the mass-centre acceleration in (Y_k, Z) (the same
/// for crank, follower and coupler); the factor 2 counts crank and follower (so it assumes
/// m_d = m_b, I_Gd = I_Gb); where l_b F_inb is 0/0 (α̈ = 0 with a radial or zero acceleration) its
/// limit I_Gb α̈ / sin(α − β + π) = 0 is used.
inline double legs_share_eq10(const Params& p, double alpha, double alpha_d, double alpha_dd,
                              GammaReading reading = GammaReading::printed) {
  double ay, az;
  tip_acceleration(p, alpha, alpha_d, alpha_dd, ay, az);
  const double acc = std::hypot(ay, az);
  const double beta = acc > 0 ? std::atan2(az, ay) : 0.0;
  const double F_inb = p.m_b * acc / 2;  // eq. 8, magnitude
  const double F_inc = p.m_c * acc;      // eq. 8, magnitude
  // term of crank and follower: 2 l_b F_inb sin(α − β − π), l_b from eq. 11 (e_b of eq. 9)
  const double s_plus = std::sin(alpha - beta + kPi);
  double lbF;  // l_b F_inb
  if (F_inb > 0 && s_plus != 0)
    lbF = (p.b / 2 + p.I_Gb * alpha_dd / F_inb / s_plus) * F_inb;
  else
    lbF = p.b / 2 * F_inb;  // limit of the 0/0 case (then I_Gb α̈ = 0)
  const double term_b = 2 * lbF * std::sin(alpha - beta - kPi);
  // term of the coupler's inertia through F_23, eq. 11
  const double Fy = F_inc * (std::cos(beta + kPi) + std::sin(kPi - beta) / (2 * std::tan(alpha)));
  const double Fz = F_inc * std::sin(beta + kPi) / 2;
  const double F23 = std::fabs(std::sqrt(Fy * Fy + Fz * Fz));
  double gamma;
  if (reading == GammaReading::printed)
    gamma = (Fy == 0 && Fz == 0) ? 0.0 : std::atan(Fy / Fz);
  else
    gamma = std::atan2(-Fz, -Fy);  // (Fy, Fz) is the coupler's force on the crank; γ: its opposite
  const double term_c = F23 * p.b * std::sin(alpha + kPi - gamma);
  // coupler weight about the crank pivot
  const double term_g = (p.b * std::cos(alpha) + p.c / 2) * p.m_c * p.g;
  return term_b + term_c + term_g;
}

/// Crank torques [N·m] with the paper's split (Fig. 4h): total Q = Q_platform (τ_P) + Q_legs (τ_M);
/// F_y, F_z [N]: joint forces on the platform in the leg frames (eq. 5's unknowns).
struct Torques {
  Vec3 Q = Vec3::Zero(), Q_platform = Vec3::Zero(), Q_legs = Vec3::Zero();
  Vec3 F_y = Vec3::Zero(), F_z = Vec3::Zero();
};

/// Exact inverse dynamics for a consistent state: platform by Newton–Euler (eqs. 3–6), its share by
/// virtual work (platform_share_exact), legs by virtual work (legs_share_exact). False if singular.
inline bool inverse_dynamics(const Params& p, const State& s, Torques& out) {
  Torques t;
  if (!platform_forces(p, s, t.F_y, t.F_z)) return false;
  t.Q_platform = platform_share_exact(p, s.alpha, t.F_y, t.F_z);
  for (int k = 0; k < 3; ++k) t.Q_legs[k] = legs_share_exact(p, k, s.alpha[k], s.alpha_d[k], s.alpha_dd[k]);
  t.Q = t.Q_platform + t.Q_legs;
  out = t;
  return true;
}

/// The paper's variant: same F_k (eqs. 3–6), τ_P by eq. 7, τ_M by eqs. 8–11 (legs_share_eq10).
inline bool inverse_dynamics_paper(const Params& p, const State& s, Torques& out,
                                   GammaReading reading = GammaReading::printed) {
  Torques t;
  if (!platform_forces(p, s, t.F_y, t.F_z)) return false;
  t.Q_platform = platform_share_eq7(p, s.alpha, t.F_y, t.F_z);
  for (int k = 0; k < 3; ++k) t.Q_legs[k] = legs_share_eq10(p, s.alpha[k], s.alpha_d[k], s.alpha_dd[k], reading);
  t.Q = t.Q_platform + t.Q_legs;
  out = t;
  return true;
}

/// Exact inverse dynamics from the joint state α [rad], α̇ [rad/s], α̈ [rad/s²]: Q1..Q3 and the
/// split [N·m]; the state (pose, rates, accelerations) goes to *state if given. False if the
/// mechanism does not assemble or is singular there.
inline bool inverse_dynamics_joint(const Params& p, const Vec3& alpha, const Vec3& alpha_d, const Vec3& alpha_dd,
                                   Torques& out, State* state = nullptr, const Pose* warm_start = nullptr) {
  State s;
  if (!state_from_joint(p, alpha, alpha_d, alpha_dd, s, warm_start)) return false;
  if (!inverse_dynamics(p, s, out)) return false;
  if (state) *state = s;
  return true;
}

/// Crank torques at rest [N·m] (α̇ = α̈ = 0): the gradient of U along the mechanism's motion.
inline bool static_forces(const Params& p, const Vec3& alpha, Vec3& Q, const Pose* warm_start = nullptr) {
  Torques t;
  if (!inverse_dynamics_joint(p, alpha, Vec3::Zero(), Vec3::Zero(), t, nullptr, warm_start)) return false;
  Q = t.Q;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Energy and power
// ---------------------------------------------------------------------------------------------

/// Kinetic and potential energy [J]; U measured from z = 0 (the base plane).
struct Energy {
  double T = 0, U = 0;                    ///< totals
  double T_platform = 0, T_legs = 0;      ///< platform ½ m v² + ½ ωᵀ I ω; cranks, followers, couplers
  double U_platform = 0, U_legs = 0;      ///< m g z; Σ g (m_b z_Gb + m_d z_Gd + m_c z_Gc)
};

/// Energy of a state (any α̇ with its consistent platform rates): each body from its own velocity.
inline Energy energy(const Params& p, const State& s) {
  Energy e;
  const Mat3 I = platform_inertia(p, rotation_zyx(s.pose.angles));
  e.T_platform = 0.5 * p.m * s.rates.v.squaredNorm() + 0.5 * s.rates.omega.dot(I * s.rates.omega);
  e.U_platform = p.m * p.g * s.pose.H[2];
  for (int k = 0; k < 3; ++k) {
    const double al = s.alpha[k], ad = s.alpha_d[k];
    const Vec3 t = link_tangent(k, al);
    const Vec3 v_b = p.b / 2 * ad * t, v_d = p.b / 2 * ad * t, v_c = p.b * ad * t;
    e.T_legs += 0.5 * (p.m_b * v_b.squaredNorm() + p.I_Gb * ad * ad) +
                0.5 * (p.m_d * v_d.squaredNorm() + p.I_Gd * ad * ad) + 0.5 * p.m_c * v_c.squaredNorm();
    e.U_legs += p.g * (p.m_b * crank_centre(p, k, al)[2] + p.m_d * follower_centre(p, k, al)[2] +
                       p.m_c * coupler_centre(p, k, al)[2]);
  }
  e.T = e.T_platform + e.T_legs;
  e.U = e.U_platform + e.U_legs;
  return e;
}

/// Actuator power P = Σ Q_k α̇_k [W].
inline double power(const Vec3& Q, const Vec3& alpha_d) { return Q.dot(alpha_d); }

}  // namespace reference::capaman
