// The definitions of capaman_reference.hpp (declared and documented there), compiled once for every
// test and benchmark that links mechgen_references.
#include "capaman_reference.hpp"

namespace reference::capaman {

double leg_angle(int k) { return 2 * kPi * k / 3; }

Vec3 leg_x(int k) { return Vec3(std::cos(leg_angle(k)), std::sin(leg_angle(k)), 0); }

Vec3 leg_y(int k) { return Vec3(-std::sin(leg_angle(k)), std::cos(leg_angle(k)), 0); }

Vec3 leg_origin(const Params& p, int k) { return p.r_b * leg_x(k); }

Vec3 link_direction(int k, double alpha) {
  return std::cos(alpha) * leg_y(k) + std::sin(alpha) * Vec3::UnitZ();
}

Vec3 link_tangent(int k, double alpha) {
  return -std::sin(alpha) * leg_y(k) + std::cos(alpha) * Vec3::UnitZ();
}

Vec3 crank_pivot(const Params& p, int k) { return leg_origin(p, k) - p.c / 2 * leg_y(k); }

Vec3 follower_pivot(const Params& p, int k) { return leg_origin(p, k) + p.c / 2 * leg_y(k); }

Vec3 crank_tip(const Params& p, int k, double alpha) {
  return crank_pivot(p, k) + p.b * link_direction(k, alpha);
}

Vec3 follower_tip(const Params& p, int k, double alpha) {
  return follower_pivot(p, k) + p.b * link_direction(k, alpha);
}

Vec3 coupler_centre(const Params& p, int k, double alpha) {
  return leg_origin(p, k) + p.b * link_direction(k, alpha);
}

Vec3 crank_centre(const Params& p, int k, double alpha) {
  return crank_pivot(p, k) + p.b / 2 * link_direction(k, alpha);
}

Vec3 follower_centre(const Params& p, int k, double alpha) {
  return follower_pivot(p, k) + p.b / 2 * link_direction(k, alpha);
}

Vec3 leg_joint(const Params& p, int k, double alpha, double s) {
  return coupler_centre(p, k, alpha) + s * leg_x(k) + p.h * Vec3::UnitZ();
}

Vec3 leg_joint_dalpha(const Params& p, int k, double alpha) {
  return p.b * link_tangent(k, alpha);
}

Vec3 leg_joint_dalpha2(const Params& p, int k, double alpha) {
  return -p.b * link_direction(k, alpha);
}

void leg_plane_coordinates(const Params& p, const Vec3& alpha, Vec3& y, Vec3& z) {
  for (int k = 0; k < 3; ++k) {
    y[k] = p.b * std::cos(alpha[k]);
    z[k] = p.b * std::sin(alpha[k]) + p.h;
  }
}

Mat3 rot_x(double a) {
  Mat3 R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}

Mat3 rot_y(double a) {
  Mat3 R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return R;
}

Mat3 rot_z(double a) {
  Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return S;
}

Mat3 rotation_zyx(const Vec3& angles) {
  return rot_z(angles[0]) * rot_y(angles[1]) * rot_x(angles[2]);
}

Vec3 zyx_angles(const Mat3& R) {
  const double sp = std::fmax(-1.0, std::fmin(1.0, -R(2, 0)));
  return Vec3(std::atan2(R(1, 0), R(0, 0)), std::asin(sp), std::atan2(R(2, 1), R(2, 2)));
}

Mat3 angular_velocity_map(const Vec3& angles) {
  Mat3 E;
  E.col(0) = Vec3::UnitZ();
  E.col(1) = rot_z(angles[0]) * Vec3::UnitY();
  E.col(2) = rot_z(angles[0]) * rot_y(angles[1]) * Vec3::UnitX();
  return E;
}

Mat3 angular_velocity_map_dot(const Vec3& angles, const Vec3& angles_d) {
  const Mat3 E = angular_velocity_map(angles);
  Mat3 Ed;
  Ed.col(0).setZero();
  Ed.col(1) = (angles_d[0] * E.col(0)).cross(E.col(1));
  Ed.col(2) = (angles_d[0] * E.col(0) + angles_d[1] * E.col(1)).cross(E.col(2));
  return Ed;
}

Vec9 pose_vector(const Pose& q) {
  Vec9 v;
  v << q.H, q.angles, q.s;
  return v;
}

Pose pose_from_vector(const Vec9& v) {
  Pose q;
  q.H = v.segment<3>(0);
  q.angles = v.segment<3>(3);
  q.s = v.segment<3>(6);
  return q;
}

Pose home_pose(const Params& p) {
  Pose q;
  q.H = Vec3(0, 0, p.b + p.h);
  q.s = Vec3::Constant(p.r_p - p.r_b);
  return q;
}

Vec3 platform_joint(const Params& p, const Pose& q, int k) {
  return q.H + rotation_zyx(q.angles) * (p.r_p * leg_x(k));
}

Vec9 closure(const Params& p, const Vec3& alpha, const Pose& q) {
  Vec9 G;
  for (int k = 0; k < 3; ++k)
    G.segment<3>(3 * k) = platform_joint(p, q, k) - leg_joint(p, k, alpha[k], q.s[k]);
  return G;
}

Mat9 closure_jacobian_dep(const Params& p, const Pose& q) {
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

Mat93 closure_jacobian_ind(const Params& p, const Vec3& alpha) {
  Mat93 J = Mat93::Zero();
  for (int k = 0; k < 3; ++k) J.block<3, 1>(3 * k, k) = -leg_joint_dalpha(p, k, alpha[k]);
  return J;
}

bool forward_kinematics(const Params& p, const Vec3& alpha, Pose& out,
                        const Pose* warm_start, int max_iterations,
                        double tol) {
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

Mat9 velocity_matrix(const Params& p, const Pose& q) {
  const Mat3 R = rotation_zyx(q.angles);
  Mat9 A = Mat9::Zero();
  for (int k = 0; k < 3; ++k) {
    A.block<3, 3>(3 * k, 0).setIdentity();
    A.block<3, 3>(3 * k, 3) = -skew(R * (p.r_p * leg_x(k)));
    A.block<3, 1>(3 * k, 6 + k) = -leg_x(k);
  }
  return A;
}

bool forward_velocity(const Params& p, const Vec3& alpha, const Pose& q, const Vec3& alpha_d,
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

bool forward_acceleration(const Params& p, const Vec3& alpha, const Pose& q, const Vec3& alpha_d,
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

bool state_from_joint(const Params& p, const Vec3& alpha, const Vec3& alpha_d, const Vec3& alpha_dd,
                      State& s, const Pose* warm_start) {
  s.alpha = alpha;
  s.alpha_d = alpha_d;
  s.alpha_dd = alpha_dd;
  return forward_kinematics(p, alpha, s.pose, warm_start) &&
         forward_velocity(p, alpha, s.pose, alpha_d, s.rates) &&
         forward_acceleration(p, alpha, s.pose, alpha_d, s.rates, alpha_dd, s.acc);
}

Mat3 paper_rotation(double theta, double phi, double psi) {
  return rot_z(theta) * rot_y(kPi / 2 - phi) * rot_z(psi);
}

bool eq1_printed(const Params& p, const Vec3& y, const Vec3& z, PaperPose& out) {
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

bool eq1_corrected(const Params& p, const Vec3& y, const Vec3& z, PaperPose& out) {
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

bool eq1_corrected(const Params& p, const Vec3& alpha, PaperPose& out) {
  Vec3 y, z;
  leg_plane_coordinates(p, alpha, y, z);
  return eq1_corrected(p, y, z, out);
}

bool eq1_printed(const Params& p, const Vec3& alpha, PaperPose& out) {
  Vec3 y, z;
  leg_plane_coordinates(p, alpha, y, z);
  return eq1_printed(p, y, z, out);
}

Mat3 platform_inertia(const Params& p, const Mat3& R) {
  return R * Eigen::Vector3d(p.I_pxx, p.I_pyy, p.I_pzz).asDiagonal() * R.transpose();
}

Mat6 eq5_matrix(const Params& p, const Mat3& R) {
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

Mat6 resultant_matrix(const Params& p, const Mat3& R) {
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

bool platform_forces(const Params& p, const State& s, Vec3& F_y, Vec3& F_z) {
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

Vec3 joint_force(int k, const Vec3& F_y, const Vec3& F_z) {
  return F_y[k] * leg_y(k) + F_z[k] * Vec3::UnitZ();
}

Vec3 platform_share_exact(const Params& p, const Vec3& alpha, const Vec3& F_y, const Vec3& F_z) {
  Vec3 tau;
  for (int k = 0; k < 3; ++k) tau[k] = joint_force(k, F_y, F_z).dot(leg_joint_dalpha(p, k, alpha[k]));
  return tau;
}

Vec3 platform_share_eq7(const Params& p, const Vec3& alpha, const Vec3& F_y, const Vec3& F_z) {
  Vec3 tau;
  for (int k = 0; k < 3; ++k)
    tau[k] = F_z[k] * (p.b * std::cos(alpha[k]) + p.c / 2) - F_y[k] * (p.b * std::sin(alpha[k]) + p.h);
  return tau;
}

double legs_share_exact(const Params& p, int k, double alpha, double alpha_d, double alpha_dd) {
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

double legs_share_closed_form(const Params& p, double alpha, double alpha_dd) {
  const double J = p.I_Gb + p.I_Gd + (p.m_b + p.m_d) * p.b * p.b / 4 + p.m_c * p.b * p.b;
  return J * alpha_dd + p.g * p.b * std::cos(alpha) * (p.m_b / 2 + p.m_d / 2 + p.m_c);
}

void tip_acceleration(const Params& p, double alpha, double alpha_d, double alpha_dd, double& ay,
                      double& az) {
  ay = p.b * (-alpha_dd * std::sin(alpha) - alpha_d * alpha_d * std::cos(alpha));
  az = p.b * (alpha_dd * std::cos(alpha) - alpha_d * alpha_d * std::sin(alpha));
}

double legs_share_eq10(const Params& p, double alpha, double alpha_d, double alpha_dd,
                       GammaReading reading) {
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

bool inverse_dynamics(const Params& p, const State& s, Torques& out) {
  Torques t;
  if (!platform_forces(p, s, t.F_y, t.F_z)) return false;
  t.Q_platform = platform_share_exact(p, s.alpha, t.F_y, t.F_z);
  for (int k = 0; k < 3; ++k) t.Q_legs[k] = legs_share_exact(p, k, s.alpha[k], s.alpha_d[k], s.alpha_dd[k]);
  t.Q = t.Q_platform + t.Q_legs;
  out = t;
  return true;
}

bool inverse_dynamics_paper(const Params& p, const State& s, Torques& out,
                            GammaReading reading) {
  Torques t;
  if (!platform_forces(p, s, t.F_y, t.F_z)) return false;
  t.Q_platform = platform_share_eq7(p, s.alpha, t.F_y, t.F_z);
  for (int k = 0; k < 3; ++k) t.Q_legs[k] = legs_share_eq10(p, s.alpha[k], s.alpha_d[k], s.alpha_dd[k], reading);
  t.Q = t.Q_platform + t.Q_legs;
  out = t;
  return true;
}

bool inverse_dynamics_joint(const Params& p, const Vec3& alpha, const Vec3& alpha_d, const Vec3& alpha_dd,
                            Torques& out, State* state, const Pose* warm_start) {
  State s;
  if (!state_from_joint(p, alpha, alpha_d, alpha_dd, s, warm_start)) return false;
  if (!inverse_dynamics(p, s, out)) return false;
  if (state) *state = s;
  return true;
}

bool static_forces(const Params& p, const Vec3& alpha, Vec3& Q, const Pose* warm_start) {
  Torques t;
  if (!inverse_dynamics_joint(p, alpha, Vec3::Zero(), Vec3::Zero(), t, nullptr, warm_start)) return false;
  Q = t.Q;
  return true;
}

Energy energy(const Params& p, const State& s) {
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

double power(const Vec3& Q, const Vec3& alpha_d) { return Q.dot(alpha_d); }

}  // namespace reference::capaman
