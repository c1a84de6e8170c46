// Cross-checks of the independent reference (tests/reference/prismatic_delta_reference.hpp), the
// hand-written firmware closed forms (bench/handwritten/prismatic_delta_handwritten.hpp) and the
// trajectory laws (runtime/mechgen/trajectory.hpp) against each other and against the identities of
// Colombo & Lentini, "Prismatic Delta Robot: A Lagrangian Approach" (paper 001).
// Random inputs come from a fixed seed; a failure prints the input that broke it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

#include "mechgen/trajectory.hpp"
#include "prismatic_delta_handwritten.hpp"
#include "prismatic_delta_reference.hpp"

namespace {

namespace ref = reference::prismatic_delta;
namespace hw = handwritten::prismatic_delta;
using ref::Mat3;
using ref::Vec3;

constexpr double kPi = 3.14159265358979323846;
constexpr int kPoints = 2000;  // random poses per randomized test

/// Deterministic uniform numbers from a seeded mt19937_64 (the engine's output is portable; the
/// standard distributions are not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(gen_() >> 11) * 0x1.0p-53;
  }
  Vec3 vector(double half_width) {
    return Vec3(uniform(-half_width, half_width), uniform(-half_width, half_width),
                uniform(-half_width, half_width));
  }
  /// Platform centre in the print volume: nozzle within radius 0.09 m, nozzle height 0..0.25 m.
  Vec3 print_volume_point(const ref::Params& p) {
    const double r = 0.09 * std::sqrt(uniform(0, 1)), phi = uniform(0, 2 * kPi);
    return Vec3(r * std::cos(phi), r * std::sin(phi), p.PQ + uniform(0, 0.25));
  }

 private:
  std::mt19937_64 gen_;
};

std::string str(const Vec3& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", v[0], v[1], v[2]);
  return buf;
}

template <class T>
hw::Params<T> hw_params(const ref::Params& p) {
  hw::Params<T> h;
  h.s_B = static_cast<T>(p.s_B);
  h.s_P = static_cast<T>(p.s_P);
  h.l = static_cast<T>(p.l);
  h.m_cart = static_cast<T>(p.m_cart);
  h.m_link = static_cast<T>(p.m_link);
  h.m_plat = static_cast<T>(p.m_plat);
  h.g = static_cast<T>(p.g);
  return h;
}

template <class T>
void to_array(const Vec3& v, T a[3]) {
  for (int i = 0; i < 3; ++i) a[i] = static_cast<T>(v[i]);
}

template <class T>
Vec3 from_array(const T a[3]) {
  return Vec3(static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2]));
}

/// Random consistent state: pose in the print volume, |ẋ| up to ~0.5 m/s, |ẍ| up to ~10 m/s².
ref::State random_state(Rng& rng, const ref::Params& p) {
  ref::State s;
  const bool ok = ref::state_from_task(p, rng.print_volume_point(p), rng.vector(0.3), rng.vector(6), s);
  EXPECT_TRUE(ok);
  return s;
}

double rel_err(const Vec3& a, const Vec3& b) { return (a - b).norm() / std::max(b.norm(), 1e-300); }

// ---------------------------------------------------------------------------------------------
// Kinematics
// ---------------------------------------------------------------------------------------------

TEST(PrismaticDeltaKinematics, InverseThenTrilaterationIsIdentity) {
  const ref::Params p;
  const auto kd = hw::make_invariants(hw_params<double>(p));
  const auto kf = hw::make_invariants(hw_params<float>(p));
  Rng rng(20240601);
  double max_ref = 0, max_hw = 0, max_hw_ik = 0, max_f_ik = 0, max_f_fk = 0;
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 x = rng.print_volume_point(p);
    SCOPED_TRACE("x = " + str(x));
    Vec3 q, x_back;
    ASSERT_TRUE(ref::inverse_kinematics(p, x, q));
    EXPECT_LT(ref::closure(p, q, x).cwiseAbs().maxCoeff(), 1e-15);  // on the mechanism, eq. 2
    for (int i = 0; i < 3; ++i) EXPECT_LT(x[2], q[i]);                // carts above the platform
    ASSERT_TRUE(ref::forward_kinematics(p, q, x_back));
    max_ref = std::max(max_ref, (x_back - x).norm());

    double xa[3], qa[3], xb[3];
    to_array(x, xa);
    ASSERT_TRUE(hw::inverse_kinematics(kd, xa, qa));
    max_hw_ik = std::max(max_hw_ik, (from_array(qa) - q).norm());
    ASSERT_TRUE(hw::forward_kinematics(kd, qa, xb));
    max_hw = std::max(max_hw, (from_array(xb) - x).norm());

    float xf[3], qf[3], xfb[3], qref_f[3];
    to_array(x, xf);
    ASSERT_TRUE(hw::inverse_kinematics(kf, xf, qf));
    max_f_ik = std::max(max_f_ik, (from_array(qf) - q).norm());
    to_array(q, qref_f);
    ASSERT_TRUE(hw::forward_kinematics(kf, qref_f, xfb));
    max_f_fk = std::max(max_f_fk, (from_array(xfb) - x).norm());
  }
  std::printf("[ info ] IK∘FK max |Δx|: reference %.2e m, hand-written double %.2e m; "
              "hand-written IK vs reference: double %.2e m, float %.2e m; float FK %.2e m\n",
              max_ref, max_hw, max_hw_ik, max_f_ik, max_f_fk);
  EXPECT_LT(max_ref, 1e-12);
  EXPECT_LT(max_hw, 1e-12);
  EXPECT_LT(max_hw_ik, 1e-13);
  EXPECT_LT(max_f_ik, 0.2e-6);  // float: documented bound 0.2 µm on the carts
  EXPECT_LT(max_f_fk, 0.2e-6);  // float: documented bound 0.2 µm on the platform
}

TEST(PrismaticDeltaKinematics, OutsideWorkspaceIsReported) {
  const ref::Params p;
  const auto kd = hw::make_invariants(hw_params<double>(p));
  Vec3 q, x;
  EXPECT_FALSE(ref::inverse_kinematics(p, Vec3(0.4, 0, 0.1), q));
  EXPECT_FALSE(ref::forward_kinematics(p, Vec3(0, 0, 1.0), x));  // spheres too far apart
  const double xa[3] = {0.4, 0, 0.1}, qa[3] = {0, 0, 1.0};
  double out[3];
  EXPECT_FALSE(hw::inverse_kinematics(kd, xa, out));
  EXPECT_FALSE(hw::forward_kinematics(kd, qa, out));
  double Q[3], lambda[3];
  const double zero[3] = {0, 0, 0};
  EXPECT_FALSE(hw::inverse_dynamics_task(kd, xa, zero, zero, Q, lambda));
}

TEST(PrismaticDeltaKinematics, JacobiansMatchFiniteDifferencesOfClosure) {
  const ref::Params p;
  Rng rng(7);
  const double h = 1e-6;  // Γ is quadratic: central differences are exact up to rounding
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 x = rng.print_volume_point(p);
    const Vec3 q = Vec3::Constant(x[2] + 0.19) + rng.vector(0.02);  // near, not on, the mechanism
    SCOPED_TRACE("q = " + str(q) + ", x = " + str(x));
    Mat3 dGdx, dGdq;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = h * Vec3::Unit(k);
      dGdx.col(k) = (ref::closure(p, q, x + e) - ref::closure(p, q, x - e)) / (2 * h);
      dGdq.col(k) = (ref::closure(p, q + e, x) - ref::closure(p, q - e, x)) / (2 * h);
    }
    EXPECT_LT((ref::jacobian_x(p, q, x) - 0.5 * dGdx).norm(), 1e-9);
    EXPECT_LT((ref::jacobian_q(p, q, x) + 0.5 * dGdq).norm(), 1e-9);
    EXPECT_NEAR(ref::det_jacobian_q(p, q, x), (x[2] - q[0]) * (x[2] - q[1]) * (x[2] - q[2]), 1e-16);
    const Mat3 J = 0.5 * dGdx;
    EXPECT_NEAR(ref::det_jacobian_x(p, q, x), J.row(0).dot(J.row(1).cross(J.row(2))), 1e-12);
  }
}

TEST(PrismaticDeltaKinematics, VelocityAndAccelerationMatchFiniteDifferencesInTime) {
  // Along x(t) = x + ẋ t + ẍ t²/2: q̇ (eq. 7) vs d/dt IK(x(t)), q̈ (eq. 8) vs d/dt q̇(t), and
  // the forward maps (eqs. 4, 5) invert them. Only first derivatives are differenced.
  const ref::Params p;
  Rng rng(11);
  const double h = 1e-5;
  double worst_printed_sign = 1e300;
  for (int n = 0; n < kPoints; ++n) {
    const ref::State s = random_state(rng, p);
    SCOPED_TRACE("x = " + str(s.x) + ", xd = " + str(s.xd) + ", xdd = " + str(s.xdd));
    auto pose = [&](double t) { return Vec3(s.x + s.xd * t + 0.5 * s.xdd * t * t); };
    auto joint_rate = [&](double t) {
      Vec3 q;
      EXPECT_TRUE(ref::inverse_kinematics(p, pose(t), q));
      return ref::inverse_velocity(p, q, pose(t), s.xd + s.xdd * t);
    };
    Vec3 qp, qm;
    ASSERT_TRUE(ref::inverse_kinematics(p, pose(h), qp));
    ASSERT_TRUE(ref::inverse_kinematics(p, pose(-h), qm));
    const Vec3 qd_fd = (qp - qm) / (2 * h);
    const Vec3 qdd_fd = (joint_rate(h) - joint_rate(-h)) / (2 * h);
    EXPECT_LT((s.qd - qd_fd).norm(), 1e-8 * (1 + s.qd.norm()));
    EXPECT_LT((s.qdd - qdd_fd).norm(), 1e-6 * (1 + s.qdd.norm()));
    // eq. 8 as printed ("− w") is wrong:
    const Vec3 printed = (ref::jacobian_x(p, s.q, s.x) * s.xdd - ref::velocity_term(s.xd, s.qd))
                             .cwiseQuotient(Vec3::Constant(s.x[2]) - s.q);
    worst_printed_sign = std::min(worst_printed_sign, (printed - qdd_fd).norm() / (1 + s.qdd.norm()));

    EXPECT_LT(rel_err(ref::forward_velocity(p, s.q, s.x, s.qd), s.xd), 1e-12);
    EXPECT_LT((ref::forward_acceleration(p, s.q, s.x, s.xd, s.qd, s.qdd) - s.xdd).norm(),
              1e-12 * (1 + s.xdd.norm()));
    ref::State j;
    ASSERT_TRUE(ref::state_from_joints(p, s.q, s.qd, s.qdd, j));
    EXPECT_LT((j.x - s.x).norm(), 1e-12);
    EXPECT_LT((j.xdd - s.xdd).norm(), 1e-10 * (1 + s.xdd.norm()));
  }
  std::printf("[ info ] eq. 8 with the printed sign: smallest error %.2e (relative)\n", worst_printed_sign);
  EXPECT_GT(worst_printed_sign, 1e-6);  // the printed sign would fail the check above for every state
}

// ---------------------------------------------------------------------------------------------
// Statics, eqs. 15–17
// ---------------------------------------------------------------------------------------------

TEST(PrismaticDeltaStatics, Eq16EveryActuatorAtTheCentre) {
  const ref::Params p;
  const auto kd = hw::make_invariants(hw_params<double>(p));
  const double expected = p.g * (2 * p.m_link + p.m_cart + p.m_plat / 3);  // eq. 16
  EXPECT_NEAR(expected, 4.480, 5e-4);
  const double R = (p.s_B - p.s_P) / std::sqrt(3.0);  // horizontal rod reach at the centre
  const double tension = (p.m_plat + 3 * p.m_link) * p.g * p.l / (3 * std::sqrt(p.l * p.l - R * R));
  for (double z : {0.0, p.PQ, 0.1, 0.25}) {
    SCOPED_TRACE("z = " + std::to_string(z));
    ref::State s;
    ASSERT_TRUE(ref::state_from_task(p, Vec3(0, 0, z), Vec3::Zero(), Vec3::Zero(), s));
    const Vec3 Q15 = ref::static_forces(p, s.q, s.x);
    const ref::Forces f14 = ref::inverse_dynamics_eq14(p, s);
    const ref::Forces lumped = ref::inverse_dynamics_virtual_power(p, s, ref::RodModel::lumped);
    const ref::Forces uniform = ref::inverse_dynamics_virtual_power(p, s, ref::RodModel::uniform);
    const double xa[3] = {0, 0, z}, zero[3] = {0, 0, 0};
    double Qh[3], lh[3];
    ASSERT_TRUE(hw::inverse_dynamics_task(kd, xa, zero, zero, Qh, lh));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(Q15[i], expected, 1e-12);
      EXPECT_NEAR(f14.Q[i], expected, 1e-12);
      EXPECT_NEAR(lumped.Q[i], expected, 1e-12);
      EXPECT_NEAR(uniform.Q[i], expected, 1e-12);  // U is the same for uniform rods
      EXPECT_NEAR(Qh[i], expected, 1e-12);
      EXPECT_NEAR(ref::rod_tension(p, f14.lambda)[i], tension, 1e-12);
    }
  }
}

TEST(PrismaticDeltaStatics, Eq17SumIsTotalWeightAndVirtualWork) {
  const ref::Params p;
  const double weight = (6 * p.m_link + p.m_plat + 3 * p.m_cart) * p.g;  // eq. 17
  EXPECT_NEAR(weight, 13.44, 1e-3);
  Rng rng(17);
  const double h = 1e-6;
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 x = rng.print_volume_point(p);
    SCOPED_TRACE("x = " + str(x));
    Vec3 q;
    ASSERT_TRUE(ref::inverse_kinematics(p, x, q));
    const Vec3 Q = ref::static_forces(p, q, x);
    EXPECT_NEAR(Q.sum(), weight, 1e-12);
    // Virtual work: at rest Q_j = ∂U(q, FK(q))/∂q_j.
    Vec3 dU;
    for (int j = 0; j < 3; ++j) {
      const Vec3 e = h * Vec3::Unit(j);
      Vec3 xp, xm;
      ASSERT_TRUE(ref::forward_kinematics(p, q + e, xp));
      ASSERT_TRUE(ref::forward_kinematics(p, q - e, xm));
      dU[j] = (ref::potential_energy(p, q + e, xp) - ref::potential_energy(p, q - e, xm)) / (2 * h);
    }
    EXPECT_LT((Q - dU).norm(), 1e-7);
  }
}

// ---------------------------------------------------------------------------------------------
// Dynamics, eqs. 9–14
// ---------------------------------------------------------------------------------------------

TEST(PrismaticDeltaDynamics, VirtualPowerMatchesEq13And14ForLumpedRods) {
  const ref::Params p;
  Rng rng(13);
  for (int n = 0; n < kPoints; ++n) {
    const ref::State s = random_state(rng, p);
    SCOPED_TRACE("x = " + str(s.x) + ", xd = " + str(s.xd) + ", xdd = " + str(s.xdd));
    const ref::Forces a = ref::inverse_dynamics_eq14(p, s);
    const ref::Forces b = ref::inverse_dynamics_virtual_power(p, s, ref::RodModel::lumped);
    EXPECT_LT(rel_err(b.Q, a.Q), 1e-12);
    EXPECT_LT(rel_err(b.lambda, a.lambda), 1e-12);
  }
}

TEST(PrismaticDeltaDynamics, UniformRodEnergyMatchesQuadrature) {
  // T of a slender uniform rod = ∫₀¹ ½ m |(1−s) v_a + s v_b|² ds; Simpson's rule is exact (quadratic).
  ref::Params p;
  p.m_cart = 0;
  p.m_plat = 0;
  Rng rng(3);
  for (int n = 0; n < 100; ++n) {
    const Vec3 qd = rng.vector(1), xd = rng.vector(1);
    double T = 0;
    for (int i = 0; i < 3; ++i) {
      const Vec3 va = qd[i] * Vec3::UnitZ();
      const Vec3 vm = 0.5 * (va + xd);
      T += 2 * p.m_link * 0.5 * (va.squaredNorm() + 4 * vm.squaredNorm() + xd.squaredNorm()) / 6;
    }
    EXPECT_NEAR(ref::kinetic_energy(p, qd, xd, ref::RodModel::uniform), T, 1e-15);
  }
}

TEST(PrismaticDeltaDynamics, BothRodModelsSatisfyAllSixLagrangeEquations) {
  // Eq. 9 in the six coordinates ξ = (q, x): T = ½ ξ̇ᵀ M ξ̇ with M constant (read off
  // kinetic_energy by polarisation), U affine, so M ξ̈ + ∂U/∂ξ = Γ_ξᵀ λ + (Q, 0), Γ_ξ = [−2 J_q, 2 J_x].
  const ref::Params p;
  Rng rng(19);
  for (auto model : {ref::RodModel::lumped, ref::RodModel::uniform}) {
    Eigen::Matrix<double, 6, 6> M;
    auto T = [&](const Eigen::Matrix<double, 6, 1>& v) {
      return ref::kinetic_energy(p, v.head<3>(), v.tail<3>(), model);
    };
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) {
        const auto ea = Eigen::Matrix<double, 6, 1>::Unit(a), eb = Eigen::Matrix<double, 6, 1>::Unit(b);
        M(a, b) = T(ea + eb) - T(ea) - T(eb);  // = M_ab, also for a = b
      }
    for (int n = 0; n < kPoints; ++n) {
      const ref::State s = random_state(rng, p);
      SCOPED_TRACE("x = " + str(s.x) + ", xd = " + str(s.xd) + ", xdd = " + str(s.xdd));
      Eigen::Matrix<double, 6, 1> acc, dU, gen;
      acc << s.qdd, s.xdd;
      for (int k = 0; k < 6; ++k) {  // U is affine: central differences are exact up to rounding
        const double h = 1e-3;
        Vec3 dq = Vec3::Zero(), dx = Vec3::Zero();
        (k < 3 ? dq[k] : dx[k - 3]) = h;
        dU[k] = (ref::potential_energy(p, s.q + dq, s.x + dx) - ref::potential_energy(p, s.q - dq, s.x - dx)) /
                (2 * h);
      }
      const ref::Forces f = ref::inverse_dynamics_virtual_power(p, s, model);
      Eigen::Matrix<double, 3, 6> Gxi;
      Gxi << -2 * ref::jacobian_q(p, s.q, s.x), 2 * ref::jacobian_x(p, s.q, s.x);
      gen << f.Q, Vec3::Zero();
      const Eigen::Matrix<double, 6, 1> lhs = M * acc + dU;
      const Eigen::Matrix<double, 6, 1> rhs = Gxi.transpose() * f.lambda + gen;
      EXPECT_LT((lhs - rhs).norm(), 1e-12 * (1 + lhs.norm())) << "model " << static_cast<int>(model);
    }
  }
}

/// Max |d(T+U)/dt − Qᵀq̇| relative to the peak |Qᵀq̇| along the Lissajous path (eqs. 18–20).
double energy_balance_residual(const ref::Params& p, ref::RodModel model, double v, double* peak_out) {
  const mechgen::LissajousPath<double> path{0.06, 0.06, p.PQ};
  auto state_at = [&](double u) {
    mechgen::TaskSample<double> ts{};
    EXPECT_TRUE(mechgen::constant_speed_sample(path, u, v, ts));
    ref::State s;
    EXPECT_TRUE(ref::state_from_task(p, Vec3(ts.position.data()), Vec3(ts.velocity.data()),
                                     Vec3(ts.acceleration.data()), s));
    return s;
  };
  auto energy_at = [&](double u) {
    const ref::State s = state_at(u);
    return ref::kinetic_energy(p, s.qd, s.xd, model) + ref::potential_energy(p, s.q, s.x);
  };
  const double Ts = 2e-3, h = 3e-6;  // residual = O(h²) truncation: 5.7e-7 at 3e-5, 6e-9 at 3e-6
  double worst = 0, peak = 0;
  for (double u = 0; u < 1;) {
    const ref::State s = state_at(u);
    const ref::Forces f = model == ref::RodModel::lumped ? ref::inverse_dynamics_eq14(p, s)
                                                         : ref::inverse_dynamics_virtual_power(p, s, model);
    const double power = f.Q.dot(s.qd);  // eq. 20, right side
    double up = u, um = u;               // u(t ± h) by eq. 19
    EXPECT_TRUE(mechgen::constant_speed_step(path, v, h, up));
    EXPECT_TRUE(mechgen::constant_speed_step(path, v, -h, um));
    const double dEdt = (energy_at(up) - energy_at(um)) / (2 * h);  // eq. 20, left side
    worst = std::max(worst, std::abs(dEdt - power));
    peak = std::max(peak, std::abs(power));
    EXPECT_TRUE(mechgen::constant_speed_step(path, v, Ts, u));
  }
  if (peak_out) *peak_out = peak;
  return worst / peak;
}

TEST(PrismaticDeltaDynamics, EnergyBalanceAlongLissajousPath) {
  const ref::Params p;
  for (auto model : {ref::RodModel::lumped, ref::RodModel::uniform}) {
    double peak = 0;
    const double r = energy_balance_residual(p, model, 0.2, &peak);
    std::printf("[ info ] energy balance, %s rods, v = 0.2 m/s: residual %.2e of peak power %.3f W\n",
                model == ref::RodModel::lumped ? "lumped" : "uniform", r, peak);
    EXPECT_LE(r, 1e-6);
  }
}

TEST(PrismaticDeltaDynamics, HandwrittenMatchesReference) {
  const ref::Params p;
  const auto kd = hw::make_invariants(hw_params<double>(p));
  const auto kf = hw::make_invariants(hw_params<float>(p));
  Rng rng(23);
  double max_d = 0, max_fQ = 0, max_fl = 0;
  for (int n = 0; n < kPoints; ++n) {
    const ref::State s = random_state(rng, p);
    SCOPED_TRACE("x = " + str(s.x) + ", xd = " + str(s.xd) + ", xdd = " + str(s.xdd));
    const ref::Forces f = ref::inverse_dynamics_eq14(p, s);
    double x[3], xd[3], xdd[3], Q[3], l[3];
    to_array(s.x, x);
    to_array(s.xd, xd);
    to_array(s.xdd, xdd);
    ASSERT_TRUE(hw::inverse_dynamics_task(kd, x, xd, xdd, Q, l));
    max_d = std::max({max_d, rel_err(from_array(Q), f.Q), rel_err(from_array(l), f.lambda)});
    float xf[3], xdf[3], xddf[3], Qf[3], lf[3];
    to_array(s.x, xf);
    to_array(s.xd, xdf);
    to_array(s.xdd, xddf);
    ASSERT_TRUE(hw::inverse_dynamics_task(kf, xf, xdf, xddf, Qf, lf));
    max_fQ = std::max(max_fQ, (from_array(Qf) - f.Q).cwiseAbs().maxCoeff());
    max_fl = std::max(max_fl, (from_array(lf) - f.lambda).cwiseAbs().maxCoeff());
  }
  std::printf("[ info ] hand-written dynamics vs reference: double %.2e (relative), "
              "float max |ΔQ| %.2e N, max |Δλ| %.2e N/m\n", max_d, max_fQ, max_fl);
  EXPECT_LT(max_d, 1e-12);
  EXPECT_LT(max_fQ, 2e-5);  // float: documented bound 20 µN
  EXPECT_LT(max_fl, 5e-5);  // float: documented bound 50 µN/m (rod tension −2 l λ: 22 µN)
}

/// A scalar that counts the arithmetic done with it (to check the documented operation counts).
struct Counted {
  double v = 0;
  Counted() = default;
  Counted(double x) : v(x) {}  // NOLINT: implicit, like a literal
  static inline long add = 0, mul = 0, div = 0, sqrt = 0;
  static void reset() { add = mul = div = sqrt = 0; }
};
Counted operator+(Counted a, Counted b) { ++Counted::add; return a.v + b.v; }
Counted operator-(Counted a, Counted b) { ++Counted::add; return a.v - b.v; }
Counted operator*(Counted a, Counted b) { ++Counted::mul; return a.v * b.v; }
Counted operator/(Counted a, Counted b) { ++Counted::div; return a.v / b.v; }
Counted operator-(Counted a) { return -a.v; }
bool operator<(Counted a, Counted b) { return a.v < b.v; }
bool operator>(Counted a, Counted b) { return a.v > b.v; }
bool operator==(Counted a, Counted b) { return a.v == b.v; }
Counted sqrt(Counted a) { ++Counted::sqrt; return std::sqrt(a.v); }

TEST(PrismaticDeltaHandwritten, OperationCountsAsDocumented) {
  const auto k = hw::make_invariants(hw::Params<Counted>{});
  const Counted x[3] = {0.01, 0.02, 0.05}, xd[3] = {0.1, 0.2, 0.3}, xdd[3] = {1, 2, 3};
  Counted q[3], xb[3], Q[3], l[3];
  auto expect_counts = [](const char* what, long a, long m, long d, long s) {
    EXPECT_EQ(Counted::add, a) << what;
    EXPECT_EQ(Counted::mul, m) << what;
    EXPECT_EQ(Counted::div, d) << what;
    EXPECT_EQ(Counted::sqrt, s) << what;
    std::printf("[ info ] %-22s %3ld add %3ld mul %ld div %ld sqrt\n", what, Counted::add, Counted::mul,
                Counted::div, Counted::sqrt);
    Counted::reset();
  };
  Counted::reset();
  ASSERT_TRUE(hw::inverse_kinematics(k, x, q));
  expect_counts("inverse_kinematics", 15, 6, 0, 3);
  ASSERT_TRUE(hw::forward_kinematics(k, q, xb));
  expect_counts("forward_kinematics", 20, 22, 1, 1);
  ASSERT_TRUE(hw::inverse_dynamics_task(k, x, xd, xdd, Q, l));
  expect_counts("inverse_dynamics_task", 52, 71, 4, 3);
}

// ---------------------------------------------------------------------------------------------
// Constant-speed Lissajous path, eqs. 18–19
// ---------------------------------------------------------------------------------------------

TEST(LissajousPath, DerivativesRatesAndSpeed) {
  const double v = 0.2;
  const mechgen::LissajousPath<double> path{0.06, 0.06, 0.03};
  const double du = 1e-6, h = 1e-6;
  auto arr = [](const std::array<double, 3>& a) { return Vec3(a.data()); };
  double e_ud = 0, e_udd = 0, e_vel = 0, e_acc = 0;  // worst relative errors vs finite differences
  for (double u = 0; u <= 1; u += 1.0 / 997) {
    SCOPED_TRACE("u = " + std::to_string(u));
    const auto pt = mechgen::lissajous(path, u);
    const auto pp = mechgen::lissajous(path, u + du), pm = mechgen::lissajous(path, u - du);
    EXPECT_LT((arr(pt.dp) - (arr(pp.p) - arr(pm.p)) / (2 * du)).norm(), 1e-9 * arr(pt.dp).norm() + 1e-10);
    EXPECT_LT((arr(pt.ddp) - (arr(pp.dp) - arr(pm.dp)) / (2 * du)).norm(), 1e-9 * arr(pt.ddp).norm() + 1e-9);

    mechgen::PathRates<double> r{};
    ASSERT_TRUE(mechgen::constant_speed_rates(pt, v, r));
    mechgen::TaskSample<double> s{};
    ASSERT_TRUE(mechgen::constant_speed_sample(path, u, v, s));
    EXPECT_NEAR(arr(s.velocity).norm(), v, 1e-15);
    EXPECT_NEAR(arr(s.velocity).dot(arr(s.acceleration)), 0, 1e-13);  // constant speed

    // u(t ± h) by eq. 19; u̇ and ü, velocity and acceleration vs central differences in time.
    double up = u, um = u;
    ASSERT_TRUE(mechgen::constant_speed_step(path, v, h, up));
    ASSERT_TRUE(mechgen::constant_speed_step(path, v, -h, um));
    mechgen::PathRates<double> rp{}, rm{};
    ASSERT_TRUE(mechgen::constant_speed_rates(mechgen::lissajous(path, up), v, rp));
    ASSERT_TRUE(mechgen::constant_speed_rates(mechgen::lissajous(path, um), v, rm));
    mechgen::TaskSample<double> sp{}, sm{};
    ASSERT_TRUE(mechgen::constant_speed_sample(path, up, v, sp));
    ASSERT_TRUE(mechgen::constant_speed_sample(path, um, v, sm));
    const Vec3 acc = arr(s.acceleration);
    e_ud = std::max(e_ud, std::abs(r.u_d - (up - um) / (2 * h)) / std::abs(r.u_d));
    e_udd = std::max(e_udd, std::abs(r.u_dd - (rp.u_d - rm.u_d) / (2 * h)) / (1 + std::abs(r.u_dd)));
    e_vel = std::max(e_vel, (arr(s.velocity) - (arr(sp.position) - arr(sm.position)) / (2 * h)).norm() / v);
    e_acc = std::max(e_acc, (acc - (arr(sp.velocity) - arr(sm.velocity)) / (2 * h)).norm() / (1 + acc.norm()));
  }
  std::printf("[ info ] eq. 19 rates vs central differences (h = 1 us): u_d %.1e, u_dd %.1e, "
              "velocity %.1e, acceleration %.1e (relative)\n", e_ud, e_udd, e_vel, e_acc);
  EXPECT_LT(e_ud, 1e-9);
  EXPECT_LT(e_udd, 1e-7);
  EXPECT_LT(e_vel, 1e-8);
  EXPECT_LT(e_acc, 1e-7);
}

TEST(LissajousPath, StepperKeepsTheSpeedAndClosesThePath) {
  const double v = 0.2, Ts = 1e-3;
  const mechgen::LissajousPath<double> path{0.06, 0.06, 0.03};
  double u = 0, worst = 0;
  int steps = 0;
  while (u < 1) {
    const double u0 = u;
    ASSERT_TRUE(mechgen::constant_speed_step(path, v, Ts, u));
    const auto a = mechgen::lissajous(path, u0).p, b = mechgen::lissajous(path, u).p;
    const double chord = std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    worst = std::max(worst, std::abs(chord - v * Ts) / (v * Ts));
    ++steps;
  }
  std::printf("[ info ] eq. 19 at Ts = 1 ms: %d steps, worst chord error %.2e of v Ts\n", steps, worst);
  EXPECT_LT(worst, 1e-3);
  const auto end = mechgen::lissajous(path, 1.0).p, start = mechgen::lissajous(path, 0.0).p;
  EXPECT_NEAR(end[0], start[0], 1e-15);
  EXPECT_NEAR(end[1], start[1], 1e-15);
}

TEST(Trajectory, FloatInstantiationAgreesWithDouble) {
  const mechgen::LissajousPath<float> pf{0.06f, 0.06f, 0.03f};
  const mechgen::LissajousPath<double> pd{0.06, 0.06, 0.03};
  for (int k = 0; k <= 100; ++k) {
    const double u = k / 100.0;
    mechgen::TaskSample<float> sf{};
    mechgen::TaskSample<double> sd{};
    ASSERT_TRUE(mechgen::constant_speed_sample(pf, static_cast<float>(u), 0.2f, sf));
    ASSERT_TRUE(mechgen::constant_speed_sample(pd, u, 0.2, sd));
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(static_cast<double>(sf.position[i]), sd.position[i], 1e-6);
      EXPECT_NEAR(static_cast<double>(sf.velocity[i]), sd.velocity[i], 1e-5);
      EXPECT_NEAR(static_cast<double>(sf.acceleration[i]), sd.acceleration[i],
                  1e-3 * (1 + std::abs(sd.acceleration[i])));
    }
  }
}

}  // namespace
