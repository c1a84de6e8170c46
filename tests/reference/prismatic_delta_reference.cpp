// The definitions of prismatic_delta_reference.hpp (declared and documented there), compiled once for every
// test and benchmark that links mechgen_references.
#include "prismatic_delta_reference.hpp"

namespace reference::prismatic_delta {

Vec3 triangle_vertex(double s, int i) {
  const double r3 = std::sqrt(3.0);
  if (i == 0) return Vec3(-s / 2, -s / (2 * r3), 0);
  if (i == 1) return Vec3(s / 2, -s / (2 * r3), 0);
  return Vec3(0, s / r3, 0);
}

Vec3 cart_point(const Params& p, const Vec3& q, int i) {
  return triangle_vertex(p.s_B, i) + q[i] * Vec3::UnitZ();
}

Vec3 platform_joint(const Params& p, const Vec3& x, int i) {
  return x + triangle_vertex(p.s_P, i);
}

Vec3 leg_vector(const Params& p, const Vec3& q, const Vec3& x, int i) {
  return platform_joint(p, x, i) - cart_point(p, q, i);
}

Vec3 closure(const Params& p, const Vec3& q, const Vec3& x) {
  Vec3 G;
  for (int i = 0; i < 3; ++i) G[i] = leg_vector(p, q, x, i).squaredNorm() - p.l * p.l;
  return G;
}

Mat3 jacobian_x(const Params& p, const Vec3& q, const Vec3& x) {
  Mat3 J;
  for (int i = 0; i < 3; ++i) J.row(i) = leg_vector(p, q, x, i).transpose();
  return J;
}

Mat3 jacobian_q(const Params&, const Vec3& q, const Vec3& x) {
  return (Vec3::Constant(x[2]) - q).asDiagonal();
}

double det_jacobian_x(const Params& p, const Vec3& q, const Vec3& x) {
  return jacobian_x(p, q, x).determinant();
}

double det_jacobian_q(const Params& p, const Vec3& q, const Vec3& x) {
  return jacobian_q(p, q, x).determinant();
}

bool inverse_kinematics(const Params& p, const Vec3& x, Vec3& q) {
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    const Vec3 h = platform_joint(p, x, i) - triangle_vertex(p.s_B, i);  // P_i − B_i
    const double r2 = p.l * p.l - h.head<2>().squaredNorm();
    if (!(r2 > 0)) return false;  // q is written only on success
    out[i] = x[2] + std::sqrt(r2);
  }
  q = out;
  return true;
}

bool forward_kinematics(const Params& p, const Vec3& q, Vec3& x) {
  Vec3 C[3];
  for (int i = 0; i < 3; ++i) C[i] = cart_point(p, q, i) - triangle_vertex(p.s_P, i);
  const Vec3 c21 = C[1] - C[0], c31 = C[2] - C[0];
  const double d = c21.norm();
  if (!(d > 0)) return false;
  const Vec3 ex = c21 / d;
  const double i = ex.dot(c31);
  const Vec3 ey_raw = c31 - i * ex;
  const double j = ey_raw.norm();
  if (!(j > 0)) return false;
  const Vec3 ey = ey_raw / j;
  Vec3 ez = ex.cross(ey);
  if (ez[2] > 0) ez = -ez;  // the platform hangs below the plane of the centres
  // Equal radii l: the in-plane coordinates follow from subtracting the sphere equations.
  const double px = d / 2;
  const double py = (i * i + j * j - 2 * i * px) / (2 * j);
  const double pz2 = p.l * p.l - px * px - py * py;
  if (!(pz2 > 0)) return false;
  const Vec3 out = C[0] + px * ex + py * ey + std::sqrt(pz2) * ez;
  for (int k = 0; k < 3; ++k)
    if (!(out[2] < q[k])) return false;  // x is written only on success
  x = out;
  return true;
}

Vec3 forward_velocity(const Params& p, const Vec3& q, const Vec3& x, const Vec3& qd) {
  return jacobian_x(p, q, x).partialPivLu().solve(jacobian_q(p, q, x) * qd);
}

Vec3 inverse_velocity(const Params& p, const Vec3& q, const Vec3& x, const Vec3& xd) {
  return (jacobian_x(p, q, x) * xd).cwiseQuotient(Vec3::Constant(x[2]) - q);
}

Vec3 velocity_term(const Vec3& xd, const Vec3& qd) {
  Vec3 w;
  for (int i = 0; i < 3; ++i) w[i] = (xd - qd[i] * Vec3::UnitZ()).squaredNorm();
  return w;
}

Vec3 forward_acceleration(const Params& p, const Vec3& q, const Vec3& x, const Vec3& xd,
                          const Vec3& qd, const Vec3& qdd) {
  return jacobian_x(p, q, x).partialPivLu().solve(jacobian_q(p, q, x) * qdd - velocity_term(xd, qd));
}

Vec3 inverse_acceleration(const Params& p, const Vec3& q, const Vec3& x, const Vec3& xd,
                          const Vec3& qd, const Vec3& xdd) {
  return (jacobian_x(p, q, x) * xdd + velocity_term(xd, qd)).cwiseQuotient(Vec3::Constant(x[2]) - q);
}

bool state_from_task(const Params& p, const Vec3& x, const Vec3& xd, const Vec3& xdd, State& s) {
  s.x = x;
  s.xd = xd;
  s.xdd = xdd;
  if (!inverse_kinematics(p, x, s.q)) return false;
  s.qd = inverse_velocity(p, s.q, x, xd);
  s.qdd = inverse_acceleration(p, s.q, x, xd, s.qd, xdd);
  return true;
}

bool state_from_joints(const Params& p, const Vec3& q, const Vec3& qd, const Vec3& qdd, State& s) {
  s.q = q;
  s.qd = qd;
  s.qdd = qdd;
  if (!forward_kinematics(p, q, s.x)) return false;
  s.xd = forward_velocity(p, q, s.x, qd);
  s.xdd = forward_acceleration(p, q, s.x, s.xd, qd, qdd);
  return true;
}

double lumped_cart_mass(const Params& p) { return p.m_cart + p.m_link; }

double lumped_platform_mass(const Params& p) { return p.m_plat + 3 * p.m_link; }

Forces inverse_dynamics_eq14(const Params& p, const State& s) {
  const Mat3 Jx = jacobian_x(p, s.q, s.x), Jq = jacobian_q(p, s.q, s.x);
  const double Mp = lumped_platform_mass(p), mc = lumped_cart_mass(p);
  const Vec3 f = Jx.transpose().partialPivLu().solve(s.xdd + p.g * Vec3::UnitZ());  // J_xᵀ⁻¹ (ẍ + g ẑ)
  return {mc * (s.qdd + p.g * Vec3::Ones()) + Mp * Jq * f, Mp / 2 * f};
}

Vec3 static_forces(const Params& p, const Vec3& q, const Vec3& x) {
  const Mat3 Jx = jacobian_x(p, q, x), Jq = jacobian_q(p, q, x);
  const Vec3 f = Jx.transpose().partialPivLu().solve(p.g * Vec3::UnitZ());
  return lumped_cart_mass(p) * p.g * Vec3::Ones() + lumped_platform_mass(p) * Jq * f;
}

Vec3 rod_tension(const Params& p, const Vec3& lambda) { return -2 * p.l * lambda; }

double kinetic_energy(const Params& p, const Vec3& qd, const Vec3& xd, RodModel model) {
  double T = 0.5 * p.m_plat * xd.squaredNorm();
  for (int i = 0; i < 3; ++i) {
    const Vec3 va = qd[i] * Vec3::UnitZ();  // cart end of the rods
    const Vec3& vb = xd;                    // platform end
    T += 0.5 * p.m_cart * va.squaredNorm();
    if (model == RodModel::lumped)
      T += 2 * p.m_link / 4 * (va.squaredNorm() + vb.squaredNorm());
    else
      T += 2 * p.m_link / 6 * (va.squaredNorm() + va.dot(vb) + vb.squaredNorm());
  }
  return T;
}

double potential_energy(const Params& p, const Vec3& q, const Vec3& x) {
  double U = p.m_plat * p.g * x[2];
  for (int i = 0; i < 3; ++i) U += p.g * (p.m_cart * q[i] + 2 * p.m_link * (q[i] + x[2]) / 2);
  return U;
}

Forces inverse_dynamics_virtual_power(const Params& p, const State& s, RodModel model) {
  const double alpha = model == RodModel::uniform ? 1.0 / 3 : 0.5;
  const double beta = model == RodModel::uniform ? 1.0 / 6 : 0.0;
  const double m_rods = 2 * p.m_link;                   // the two rods of one leg
  const Vec3 a_plat = s.xdd + p.g * Vec3::UnitZ();      // ã at the platform and the rods' platform ends
  Vec3 R = p.m_plat * a_plat;                           // platform rows, δẋ = e_k
  Vec3 C;                                               // cart rows, δq̇ = e_j
  for (int i = 0; i < 3; ++i) {
    const Vec3 a_cart = (s.qdd[i] + p.g) * Vec3::UnitZ();  // ã at cart i and its rods' cart ends
    R += m_rods * (alpha * a_plat + beta * a_cart);
    C[i] = p.m_cart * a_cart[2] + m_rods * (alpha * a_cart[2] + beta * a_plat[2]);
  }
  const Mat3 Jx = jacobian_x(p, s.q, s.x), Jq = jacobian_q(p, s.q, s.x);
  const Mat3 H = Jx.partialPivLu().solve(Jq);  // ẋ = H q̇, eq. 4
  return {C + H.transpose() * R, 0.5 * Jx.transpose().partialPivLu().solve(R)};
}

}  // namespace reference::prismatic_delta
