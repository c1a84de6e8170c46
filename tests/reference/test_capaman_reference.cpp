// Cross-checks of the independent CaPaMan reference (tests/reference/capaman_reference.hpp) against
// the geometry and the example of Carvalho & Ceccarelli, "The Inverse Dynamics of Cassino Parallel
// Manipulator" (paper 002), against finite differences, and against the energy balance; plus the
// measurement of the paper's eqs. 1, 7 and 10–11 against exact mechanics (docs/capaman.md).
// Tiers as in GiNaC: exact results (Exam), randomized consistency (Check), energy, report.
// Random inputs come from a fixed seed; a failure prints the input that broke it.
// Platform inertia: thin uniform disc of radius r_p (an assumption, not the paper's data).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "capaman_reference.hpp"
#include "mechgen/trajectory.hpp"

namespace {

namespace ref = reference::capaman;
using ref::Mat3;
using ref::Vec3;
using ref::Vec9;

constexpr double kPi = ref::kPi;
constexpr double kDeg = kPi / 180;
constexpr int kPoints = 300;  // random states per randomized test

/// Deterministic uniform numbers from a seeded mt19937_64 (portable, unlike std distributions).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(gen_() >> 11) * 0x1.0p-53;
  }
  Vec3 vector(double lo, double hi) { return Vec3(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)); }

 private:
  std::mt19937_64 gen_;
};

std::string str(const Vec3& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", v[0], v[1], v[2]);
  return buf;
}

/// Joint motion sample α [rad], α̇ [rad/s], α̈ [rad/s²].
struct Joint {
  Vec3 a, ad, add;
};
using Motion = std::function<Joint(double)>;

/// The paper's example (§4, Fig. 4): all cranks by the cubic law (eq. 2) 60° → 120° in [0, 0.5] s
/// and 120° → 60° in [0.5, 1] s.
Joint paper_example(double t) {
  const mechgen::CubicLaw<double> up{60 * kDeg, 120 * kDeg, 0.0, 0.5}, down{120 * kDeg, 60 * kDeg, 0.5, 1.0};
  const auto c = mechgen::cubic_law(t <= 0.5 ? up : down, t);
  return {Vec3::Constant(c.alpha), Vec3::Constant(c.alpha_d), Vec3::Constant(c.alpha_dd)};
}

/// An asymmetric motion that tilts the platform: α_k = 70° + A_k sin(w_k t + φ_k), different
/// amplitudes, frequencies and phases per leg (about 90° the heights b sin α hardly differ).
Joint asymmetric(double t) {
  const Vec3 A(50 * kDeg, 35 * kDeg, 45 * kDeg), w(2 * kPi * 1.0, 2 * kPi * 1.5, 2 * kPi * 0.7), ph(0, 1, 2);
  Joint j;
  for (int k = 0; k < 3; ++k) {
    const double x = w[k] * t + ph[k];
    j.a[k] = 70 * kDeg + A[k] * std::sin(x);
    j.ad[k] = A[k] * w[k] * std::cos(x);
    j.add[k] = -A[k] * w[k] * w[k] * std::sin(x);
  }
  return j;
}

ref::State state_at(const ref::Params& p, const Joint& j, const ref::Pose* warm = nullptr) {
  ref::State s;
  const bool ok = ref::state_from_joint(p, j.a, j.ad, j.add, s, warm);
  EXPECT_TRUE(ok) << "alpha = " << str(j.a);
  return s;
}

double total_energy(const ref::Params& p, const Joint& j, const ref::Pose* warm) {
  const ref::Energy e = ref::energy(p, state_at(p, j, warm));
  return e.T + e.U;
}

/// exact; the paper's eqs. 7 + 10 (γ printed or read as the force's direction); or one paper
/// formula with the other share exact (to attribute the error).
enum class Variant { exact, paper_printed, paper_force_direction, eq7_only, eq10_only };

ref::Torques torques(const ref::Params& p, const ref::State& s, Variant v) {
  ref::Torques t, e;
  bool ok = ref::inverse_dynamics(p, s, e);
  if (v == Variant::exact) t = e;
  if (v == Variant::paper_printed || v == Variant::eq7_only || v == Variant::eq10_only)
    ok = ok && ref::inverse_dynamics_paper(p, s, t, ref::GammaReading::printed);
  if (v == Variant::paper_force_direction)
    ok = ok && ref::inverse_dynamics_paper(p, s, t, ref::GammaReading::force_direction);
  if (v == Variant::eq7_only) t.Q_legs = e.Q_legs;
  if (v == Variant::eq10_only) t.Q_platform = e.Q_platform;
  t.Q = t.Q_platform + t.Q_legs;
  EXPECT_TRUE(ok);
  return t;
}

/// max_t |Σ Q α̇ − d(T+U)/dt| / max_t |d(T+U)/dt| over n samples in (t0, t1), d/dt by central
/// differences (step dt) of T + U; samples closer than 4 dt to a break point are skipped.
double energy_residual(const ref::Params& p, const Motion& motion, double t0, double t1, int n, Variant v,
                       const std::vector<double>& breaks = {}, double* peak_power = nullptr) {
  const double dt = 1e-4;
  double worst = 0, peak = 0;
  ref::Pose warm = ref::home_pose(p);
  for (int i = 1; i < n; ++i) {
    const double t = t0 + (t1 - t0) * i / n;
    bool near_break = std::fabs(t - t0) < 4 * dt || std::fabs(t - t1) < 4 * dt;
    for (double b : breaks) near_break = near_break || std::fabs(t - b) < 4 * dt;
    if (near_break) continue;
    const Joint j = motion(t);
    const ref::State s = state_at(p, j, &warm);
    warm = s.pose;
    const double P = ref::power(torques(p, s, v).Q, j.ad);
    const double dE = (total_energy(p, motion(t + dt), &warm) - total_energy(p, motion(t - dt), &warm)) / (2 * dt);
    worst = std::max(worst, std::fabs(P - dE));
    peak = std::max(peak, std::fabs(dE));
  }
  if (peak_power) *peak_power = peak;
  return worst / peak;
}

// ---------------------------------------------------------------------------------------------
// Geometry and the paper's positions (§4)
// ---------------------------------------------------------------------------------------------

TEST(CapamanExam, PositionsAt90And60Degrees) {
  const ref::Params p;
  ref::Pose q;
  ASSERT_TRUE(ref::forward_kinematics(p, Vec3::Constant(90 * kDeg), q));
  EXPECT_LT((q.H - Vec3(0, 0, 0.196)).norm(), 1e-12);  // the paper's (0, 0, 196) mm
  EXPECT_LT(q.angles.norm(), 1e-12);
  EXPECT_LT(q.s.norm(), 1e-12);

  ASSERT_TRUE(ref::forward_kinematics(p, Vec3::Constant(60 * kDeg), q));
  const double z60 = p.b * std::sin(60 * kDeg) + p.h;
  const double yaw60 = std::asin(p.b * std::cos(60 * kDeg) / p.r_p);  // ball joints at b cos α off X_k
  EXPECT_LT((q.H - Vec3(0, 0, z60)).norm(), 1e-12);
  EXPECT_NEAR(q.H[2], 0.18528, 5e-6);  // the paper's (0, 0, 185.28) mm
  EXPECT_NEAR(q.angles[0], yaw60, 1e-12);
  EXPECT_NEAR(q.angles[0] / kDeg, 21.4258, 1e-4);
  EXPECT_LT(std::hypot(q.angles[1], q.angles[2]), 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(q.s[k], p.r_p * std::cos(yaw60) - p.r_b, 1e-12);

  ASSERT_TRUE(ref::forward_kinematics(p, Vec3::Constant(120 * kDeg), q));  // mirror image
  EXPECT_LT((q.H - Vec3(0, 0, z60)).norm(), 1e-12);
  EXPECT_NEAR(q.angles[0], -yaw60, 1e-12);
  std::printf("[ info ] alpha = 60 deg: H = (%.3g, %.3g, %.4f) mm, yaw = %.4f deg, s = %.4f mm\n", 0.0, 0.0,
              z60 * 1e3, yaw60 / kDeg, (p.r_p * std::cos(yaw60) - p.r_b) * 1e3);
}

TEST(CapamanExam, ParallelogramAndJointGeometry) {
  const ref::Params p;
  Rng rng(3);
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 alpha = rng.vector(45 * kDeg, 135 * kDeg);
    SCOPED_TRACE("alpha = " + str(alpha));
    ref::Pose q;
    ASSERT_TRUE(ref::forward_kinematics(p, alpha, q));
    EXPECT_LT(ref::closure(p, alpha, q).norm(), 1e-13);
    for (int k = 0; k < 3; ++k) {
      const double a = alpha[k];
      EXPECT_NEAR((ref::crank_tip(p, k, a) - ref::crank_pivot(p, k)).norm(), p.b, 1e-15);
      EXPECT_NEAR((ref::follower_tip(p, k, a) - ref::follower_pivot(p, k)).norm(), p.b, 1e-15);
      // the coupler keeps length c and stays parallel to Y_k: it translates
      EXPECT_LT((ref::follower_tip(p, k, a) - ref::crank_tip(p, k, a) - p.c * ref::leg_y(k)).norm(), 1e-15);
      const Vec3 Hk = ref::platform_joint(p, q, k);
      const Vec3 O = ref::leg_origin(p, k);
      // the ball joint sits h above the coupler's middle, shifted along X_k only
      EXPECT_NEAR((Hk - O).dot(ref::leg_y(k)), p.b * std::cos(a), 1e-13);
      EXPECT_NEAR(Hk[2], p.b * std::sin(a) + p.h, 1e-13);
      EXPECT_NEAR((Hk - O).dot(ref::leg_x(k)), q.s[k], 1e-13);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Kinematics: Jacobians, Newton vs eq. 1, velocities and accelerations
// ---------------------------------------------------------------------------------------------

TEST(CapamanCheck, ClosureJacobiansMatchFiniteDifferences) {
  const ref::Params p;
  Rng rng(5);
  const double h = 1e-6;
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 alpha = rng.vector(30 * kDeg, 150 * kDeg);
    ref::Pose q;  // anywhere near the workspace, not necessarily assembled
    q.H = Vec3(0, 0, 0.19) + rng.vector(-0.03, 0.03);
    q.angles = rng.vector(-0.6, 0.6);
    q.s = rng.vector(-0.02, 0.02);
    SCOPED_TRACE("alpha = " + str(alpha) + ", q = " + str(q.H) + str(q.angles) + str(q.s));
    const Vec9 q0 = ref::pose_vector(q);
    ref::Mat9 Jd;
    ref::Mat93 Ji;
    for (int j = 0; j < 9; ++j) {
      const Vec9 e = h * Vec9::Unit(j);
      Jd.col(j) = (ref::closure(p, alpha, ref::pose_from_vector(q0 + e)) -
                   ref::closure(p, alpha, ref::pose_from_vector(q0 - e))) / (2 * h);
    }
    for (int j = 0; j < 3; ++j) {
      const Vec3 e = h * Vec3::Unit(j);
      Ji.col(j) = (ref::closure(p, alpha + e, q) - ref::closure(p, alpha - e, q)) / (2 * h);
    }
    EXPECT_LT((ref::closure_jacobian_dep(p, q) - Jd).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((ref::closure_jacobian_ind(p, alpha) - Ji).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(CapamanCheck, NewtonMatchesCorrectedEq1AndEq1ConventionIsFound) {
  const ref::Params p;
  Rng rng(20240604);
  double max_dH = 0, max_dR = 0, max_tilt = 0, max_printed_y = 0, max_printed_rest = 0;
  for (int n = 0; n < 2 * kPoints; ++n) {
    // half in 45°..135° (tilt up to ~8°), half in −30°..150° (tilt up to ~70°)
    const Vec3 alpha = n < kPoints ? rng.vector(45 * kDeg, 135 * kDeg) : rng.vector(-30 * kDeg, 150 * kDeg);
    SCOPED_TRACE("alpha = " + str(alpha));
    ref::Pose q;
    ASSERT_TRUE(ref::forward_kinematics(p, alpha, q));
    ref::PaperPose c, pr;
    ASSERT_TRUE(ref::eq1_corrected(p, alpha, c));
    ASSERT_TRUE(ref::eq1_printed(p, alpha, pr));
    const Mat3 R = ref::rotation_zyx(q.angles);
    max_dH = std::max(max_dH, (c.H - q.H).norm());
    max_dR = std::max(max_dR, (ref::paper_rotation(c.theta, c.phi, c.psi) - R).norm());
    max_tilt = std::max(max_tilt, std::acos(R(2, 2)));
    // printed eq. 1: x, z and the angles are right; y is not (its "sin ϕ" must be sin θ)
    max_printed_rest = std::max({max_printed_rest, std::fabs(pr.H[0] - q.H[0]), std::fabs(pr.H[2] - q.H[2]),
                                 (ref::paper_rotation(pr.theta, pr.phi, pr.psi) - R).norm()});
    max_printed_y = std::max(max_printed_y, std::fabs(pr.H[1] - q.H[1]));
    // the sign rule of eq. 1: z ≥ z1 ⇔ cos φ ≥ 0 (with ψ from the principal tan⁻¹)
    if (std::fabs(q.H[2] - ref::leg_joint(p, 0, alpha[0], 0)[2]) > 1e-9) {
      EXPECT_EQ(q.H[2] >= ref::leg_joint(p, 0, alpha[0], 0)[2], std::cos(c.phi) >= 0);
    }
  }
  std::printf("[ info ] Newton vs corrected eq. 1: max |dH| %.2e m, max |dR| %.2e (max tilt %.1f deg); "
              "printed eq. 1: max y error %.1f mm, x/z/R error %.2e\n",
              max_dH, max_dR, max_tilt / kDeg, max_printed_y * 1e3, max_printed_rest);
  EXPECT_LT(max_dH, 1e-12);
  EXPECT_LT(max_dR, 1e-12);
  EXPECT_GT(max_tilt, 45 * kDeg);  // the samples do tilt the platform
  EXPECT_LT(max_printed_rest, 1e-10);  // printed quadratic form cancels for a nearly level platform
  EXPECT_GT(max_printed_y, 0.05);  // the printed y is off by centimetres

  // Level platform (the paper's example): printed y = y1 − r_p instead of 0.
  ref::PaperPose pr;
  ASSERT_TRUE(ref::eq1_printed(p, Vec3::Constant(60 * kDeg), pr));
  EXPECT_NEAR(pr.H[1], p.b * std::cos(60 * kDeg) - p.r_p, 1e-15);
  ref::PaperPose c;
  ASSERT_TRUE(ref::eq1_corrected(p, Vec3::Constant(60 * kDeg), c));
  EXPECT_LT(c.H.head<2>().norm(), 1e-15);
  EXPECT_NEAR(c.theta + c.psi, std::asin(p.b * std::cos(60 * kDeg) / p.r_p), 1e-15);  // rotation about Z
}

TEST(CapamanCheck, Eq1CorrectedAtTheTan1Boundary) {
  // 2 z1 = z2 + z3 (z = z1, tilt about X_1's axis): the printed tan⁻¹(x/0) and the sign rule may
  // disagree; the corrected form must still give the Newton pose.
  const ref::Params p;
  const double a2 = 110 * kDeg, a3 = std::asin(2 * std::sin(75 * kDeg) - std::sin(a2));
  const Vec3 alpha(75 * kDeg, a2, a3);
  ref::Pose q;
  ASSERT_TRUE(ref::forward_kinematics(p, alpha, q));
  ref::PaperPose c;
  ASSERT_TRUE(ref::eq1_corrected(p, alpha, c));
  EXPECT_LT((c.H - q.H).norm(), 1e-12);
  EXPECT_LT((ref::paper_rotation(c.theta, c.phi, c.psi) - ref::rotation_zyx(q.angles)).norm(), 1e-12);
}

TEST(CapamanCheck, VelocityMatchesFiniteDifferences) {
  const ref::Params p;
  Rng rng(17);
  const double h = 1e-6;
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 alpha = rng.vector(50 * kDeg, 130 * kDeg), ad = rng.vector(-3, 3);
    SCOPED_TRACE("alpha = " + str(alpha) + ", alpha_d = " + str(ad));
    ref::Pose q, qp, qm;
    ASSERT_TRUE(ref::forward_kinematics(p, alpha, q));
    ASSERT_TRUE(ref::forward_kinematics(p, alpha + h * ad, qp, &q));
    ASSERT_TRUE(ref::forward_kinematics(p, alpha - h * ad, qm, &q));
    ref::Rates r;
    ASSERT_TRUE(ref::forward_velocity(p, alpha, q, ad, r));
    const Vec9 fd = (ref::pose_vector(qp) - ref::pose_vector(qm)) / (2 * h);
    const double scale = 1 + fd.norm();
    EXPECT_LT((fd.segment<3>(0) - r.v).norm(), 1e-7 * scale);
    EXPECT_LT((fd.segment<3>(3) - r.angles_d).norm(), 1e-7 * scale);
    EXPECT_LT((fd.segment<3>(6) - r.s_d).norm(), 1e-7 * scale);
    // ω from Ṙ Rᵀ = [ω]×
    const Mat3 W = (ref::rotation_zyx(qp.angles) - ref::rotation_zyx(qm.angles)) / (2 * h) *
                   ref::rotation_zyx(q.angles).transpose();
    EXPECT_LT((Vec3(W(2, 1), W(0, 2), W(1, 0)) - r.omega).norm(), 1e-7 * scale);
    EXPECT_LT((ref::angular_velocity_map(q.angles) * r.angles_d - r.omega).norm(), 1e-14 * scale);
  }
}

TEST(CapamanCheck, AccelerationMatchesFiniteDifferences) {
  // Along α(t) = α + α̇ t + α̈ t²/2, the rates at ±h differenced in time give the accelerations.
  const ref::Params p;
  Rng rng(19);
  const double h = 1e-5;
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 alpha = rng.vector(50 * kDeg, 130 * kDeg), ad = rng.vector(-3, 3), add = rng.vector(-30, 30);
    SCOPED_TRACE("alpha = " + str(alpha) + ", alpha_d = " + str(ad) + ", alpha_dd = " + str(add));
    const ref::State s = state_at(p, {alpha, ad, add});
    const ref::State sp = state_at(p, {alpha + ad * h + add * h * h / 2, ad + add * h, add}, &s.pose);
    const ref::State sm = state_at(p, {alpha - ad * h + add * h * h / 2, ad - add * h, add}, &s.pose);
    const double scale = 1 + s.acc.a.norm() + s.acc.omega_d.norm() + s.acc.s_dd.norm();
    EXPECT_LT(((sp.rates.v - sm.rates.v) / (2 * h) - s.acc.a).norm(), 1e-6 * scale);
    EXPECT_LT(((sp.rates.omega - sm.rates.omega) / (2 * h) - s.acc.omega_d).norm(), 1e-6 * scale);
    EXPECT_LT(((sp.rates.angles_d - sm.rates.angles_d) / (2 * h) - s.acc.angles_dd).norm(), 1e-6 * scale);
    EXPECT_LT(((sp.rates.s_d - sm.rates.s_d) / (2 * h) - s.acc.s_dd).norm(), 1e-6 * scale);
  }
}

TEST(CapamanExam, NoAssemblyIsReported) {
  // With the prototype's data every α assembles (closed-form condition, checked on a grid below),
  // so "no assembly" needs a platform smaller than the legs' reach: r_p = r_b = 50 mm.
  ref::Params small;
  small.r_p = small.r_b = 0.05;
  ref::Pose q, untouched;
  untouched.H = Vec3(1, 2, 3);
  q = untouched;
  // heights differ by 2b = 160 mm > the platform's side √3 r_p = 87 mm
  EXPECT_FALSE(ref::forward_kinematics(small, Vec3(-90 * kDeg, 90 * kDeg, 90 * kDeg), q));
  // all ball joints b = 80 mm off their radial lines, beyond the platform's radius
  EXPECT_FALSE(ref::forward_kinematics(small, Vec3(0, 0, 0), q));
  EXPECT_EQ(q.H, untouched.H);
  ref::PaperPose pp;
  EXPECT_FALSE(ref::eq1_corrected(small, Vec3(-90 * kDeg, 90 * kDeg, 90 * kDeg), pp));
  EXPECT_FALSE(ref::eq1_corrected(small, Vec3(0, 0, 0), pp));
  ref::Torques t;
  EXPECT_FALSE(ref::inverse_dynamics_joint(small, Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), t));
  // non-finite input
  const ref::Params p;
  EXPECT_FALSE(ref::forward_kinematics(p, Vec3(NAN, 1, 1), q));
  EXPECT_EQ(q.H, untouched.H);

  // Prototype data: the closed-form assembly conditions hold for every α on a 5° grid.
  double worst = 0;
  for (int i = 0; i < 72; ++i)
    for (int j = 0; j < 72; ++j)
      for (int k = 0; k < 72; ++k) {
        const Vec3 alpha(i * 5 * kDeg, j * 5 * kDeg, k * 5 * kDeg);
        Vec3 y, z;
        ref::leg_plane_coordinates(p, alpha, y, z);
        const double zc = z.sum() / 3;
        const double tilt = std::hypot(zc - z[0], (z[1] - z[2]) / std::sqrt(3.0)) / p.r_p;
        const double st = 2 * y.sum() / (3 * p.r_p * (1 + std::sqrt(std::fmax(0.0, 1 - tilt * tilt))));
        worst = std::max({worst, tilt, std::fabs(st)});
      }
  EXPECT_LT(worst, 1.0);
  std::printf("[ info ] prototype data: largest assembly-condition value over all alpha %.3f (< 1: assembles)\n",
              worst);
}

// ---------------------------------------------------------------------------------------------
// Dynamics
// ---------------------------------------------------------------------------------------------

TEST(CapamanExam, Eq5AsPrintedIsTheResultantOfEq4) {
  const ref::Params p;
  Rng rng(23);
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 angles = rng.vector(-1, 1);
    SCOPED_TRACE("angles = " + str(angles));
    const Mat3 R = ref::rotation_zyx(angles);
    EXPECT_LT((ref::eq5_matrix(p, R) - ref::resultant_matrix(p, R)).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(CapamanCheck, NewtonEulerHoldsForTheJointForces) {
  // Eq. 3 with the solved F_k, written independently of eq5_matrix: Σ F_k + G = m a_H and
  // Σ (H_k − H) × F_k = I ω̇ + ω × (I ω); and F_k has no X_k component by construction.
  const ref::Params p;
  Rng rng(29);
  for (int n = 0; n < kPoints; ++n) {
    const ref::State s = state_at(p, {rng.vector(50 * kDeg, 130 * kDeg), rng.vector(-3, 3), rng.vector(-30, 30)});
    SCOPED_TRACE("alpha = " + str(s.alpha));
    ref::Torques t;
    ASSERT_TRUE(ref::inverse_dynamics(p, s, t));
    Vec3 F = Vec3(0, 0, -p.m * p.g), N = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      const Vec3 Fk = ref::joint_force(k, t.F_y, t.F_z);
      F += Fk;
      N += (ref::platform_joint(p, s.pose, k) - s.pose.H).cross(Fk);
    }
    const Mat3 I = ref::platform_inertia(p, ref::rotation_zyx(s.pose.angles));
    EXPECT_LT((F - p.m * s.acc.a).norm(), 1e-11 * (1 + F.norm()));
    EXPECT_LT((N - I * s.acc.omega_d - s.rates.omega.cross(I * s.rates.omega)).norm(), 1e-12 * (1 + N.norm()));
  }
}

TEST(CapamanCheck, LegsVirtualWorkMatchesLagrangeClosedForm) {
  const ref::Params p;
  Rng rng(31);
  for (int n = 0; n < kPoints; ++n) {
    const double a = rng.uniform(0, 2 * kPi), ad = rng.uniform(-5, 5), add = rng.uniform(-50, 50);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(ref::legs_share_exact(p, k, a, ad, add), ref::legs_share_closed_form(p, a, add), 1e-14)
          << "alpha = " << a << ", alpha_d = " << ad << ", alpha_dd = " << add;
  }
}

TEST(CapamanCheck, StaticTorquesAreTheGradientOfThePotential) {
  const ref::Params p;
  Rng rng(37);
  const double h = 1e-6;
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 alpha = rng.vector(50 * kDeg, 130 * kDeg);
    SCOPED_TRACE("alpha = " + str(alpha));
    Vec3 Q;
    ASSERT_TRUE(ref::static_forces(p, alpha, Q));
    Vec3 dU;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = h * Vec3::Unit(k);
      dU[k] = (ref::energy(p, state_at(p, {alpha + e, Vec3::Zero(), Vec3::Zero()})).U -
               ref::energy(p, state_at(p, {alpha - e, Vec3::Zero(), Vec3::Zero()})).U) / (2 * h);
    }
    EXPECT_LT((Q - dU).norm(), 1e-8 * (1 + Q.norm()));
  }
  // At 90° the cranks are vertical: no static torque at all (eq. 7 and eq. 10 would give
  // (c/2)(m g/3 + m_c g) = 1.49 N·m).
  Vec3 Q;
  ASSERT_TRUE(ref::static_forces(p, Vec3::Constant(90 * kDeg), Q));
  EXPECT_LT(Q.norm(), 1e-14);
  const ref::State s = state_at(p, {Vec3::Constant(90 * kDeg), Vec3::Zero(), Vec3::Zero()});
  ref::Torques t;
  ASSERT_TRUE(ref::inverse_dynamics_paper(p, s, t));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(t.Q[k], p.c / 2 * (p.m / 3 + p.m_c) * p.g, 1e-12);
}

TEST(CapamanCheck, TorquesAreLinearInAccelerationWithTheKineticEnergyMatrix) {
  // Q(α̈) = M α̈ + Q(0) with M symmetric and ½ α̇ᵀ M α̇ = T (the reduced mass matrix).
  const ref::Params p;
  Rng rng(41);
  for (int n = 0; n < kPoints; ++n) {
    const Vec3 alpha = rng.vector(50 * kDeg, 130 * kDeg), ad = rng.vector(-3, 3);
    SCOPED_TRACE("alpha = " + str(alpha) + ", alpha_d = " + str(ad));
    ref::Torques t0, tk;
    ref::State s0;
    ASSERT_TRUE(ref::inverse_dynamics_joint(p, alpha, ad, Vec3::Zero(), t0, &s0));
    Mat3 M;
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(ref::inverse_dynamics_joint(p, alpha, ad, Vec3::Unit(k), tk, nullptr, &s0.pose));
      M.col(k) = tk.Q - t0.Q;
    }
    EXPECT_LT((M - M.transpose()).norm(), 1e-12 * M.norm());
    EXPECT_NEAR(0.5 * ad.dot(M * ad), ref::energy(p, s0).T, 1e-12 * (1 + ref::energy(p, s0).T));
  }
}

// ---------------------------------------------------------------------------------------------
// Energy balance d(T+U)/dt = Σ Q α̇ along the paper's example and an asymmetric motion
// ---------------------------------------------------------------------------------------------

TEST(CapamanEnergy, ExactBalanceAlongThePaperExample) {
  const ref::Params p;
  const double r = energy_residual(p, paper_example, 0, 1, 400, Variant::exact, {0.5});
  std::printf("[ info ] paper example: exact energy residual %.2e of peak power\n", r);
  EXPECT_LT(r, 1e-6);
}

TEST(CapamanEnergy, ExactBalanceAlongAnAsymmetricMotion) {
  const ref::Params p;
  double max_tilt = 0;
  ref::Pose warm = ref::home_pose(p);
  for (int i = 0; i <= 200; ++i) {
    const ref::State s = state_at(p, asymmetric(2.0 * i / 200), &warm);
    warm = s.pose;
    max_tilt = std::max(max_tilt, std::acos(ref::rotation_zyx(s.pose.angles)(2, 2)));
  }
  EXPECT_GT(max_tilt, 10 * kDeg);
  const double r = energy_residual(p, asymmetric, 0, 2, 400, Variant::exact);
  std::printf("[ info ] asymmetric motion (max tilt %.1f deg): exact energy residual %.2e of peak power\n",
              max_tilt / kDeg, r);
  EXPECT_LT(r, 1e-6);
}

TEST(CapamanExam, SymmetricMotionGivesEqualLegTorques) {
  const ref::Params p;
  ref::Pose warm = ref::home_pose(p);
  for (int i = 0; i <= 200; ++i) {
    const double t = i / 200.0;
    SCOPED_TRACE("t = " + std::to_string(t));
    const ref::State s = state_at(p, paper_example(t), &warm);
    warm = s.pose;
    EXPECT_LT(s.pose.H.head<2>().norm(), 1e-13);  // vertical line
    EXPECT_LT(std::hypot(s.pose.angles[1], s.pose.angles[2]), 1e-12);  // rotation about Z only
    for (Variant v : {Variant::exact, Variant::paper_printed}) {
      const ref::Torques tq = torques(p, s, v);
      const double scale = 1e-9 * (1 + tq.Q.cwiseAbs().maxCoeff());
      EXPECT_NEAR(tq.Q[1], tq.Q[0], scale);
      EXPECT_NEAR(tq.Q[2], tq.Q[0], scale);
      EXPECT_NEAR(tq.Q_platform[1], tq.Q_platform[0], scale);
      EXPECT_NEAR(tq.Q_platform[2], tq.Q_platform[0], scale);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Report: the paper's eqs. 7 and 10–11 against exact mechanics along the example (docs/capaman.md)
// ---------------------------------------------------------------------------------------------

struct Stats {
  double lo = 1e300, hi = -1e300, sum2 = 0;
  int n = 0;
  void add(double x) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum2 += x * x;
    ++n;
  }
  double peak() const { return std::max(std::fabs(lo), std::fabs(hi)); }
  double rms() const { return std::sqrt(sum2 / n); }
};

TEST(CapamanReport, PaperVariantAgainstExactAlongTheExample) {
  const ref::Params p;
  const int n = 2000;
  Stats Fy, Fz, ex_P, ex_M, ex_Q, pp_P, pp_M, pp_Q, pf_M, pf_Q, d_P, d_Mp, d_Qp, d_Mf, d_Qf, d_gamma;
  ref::Pose warm = ref::home_pose(p);
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n;
    const Joint j = paper_example(t);
    const ref::State s = state_at(p, j, &warm);
    warm = s.pose;
    const ref::Torques e = torques(p, s, Variant::exact), pr = torques(p, s, Variant::paper_printed),
                       fd = torques(p, s, Variant::paper_force_direction);
    // identities: eq. 7 − exact = (c/2) F_z − h F_y; eq. 10 (γ as force direction) − exact =
    // (c/2) m_c g − g b cos α (m_b + m_d)/2 (crank and follower weights missing)
    EXPECT_NEAR(pr.Q_platform[0] - e.Q_platform[0], p.c / 2 * e.F_z[0] - p.h * e.F_y[0], 1e-12);
    EXPECT_NEAR(fd.Q_legs[0] - e.Q_legs[0],
                p.c / 2 * p.m_c * p.g - p.g * p.b * std::cos(j.a[0]) * (p.m_b + p.m_d) / 2, 1e-12)
        << "t = " << t;
    Fy.add(e.F_y[0]);
    Fz.add(e.F_z[0]);
    ex_P.add(e.Q_platform[0]);
    ex_M.add(e.Q_legs[0]);
    ex_Q.add(e.Q[0]);
    pp_P.add(pr.Q_platform[0]);
    pp_M.add(pr.Q_legs[0]);
    pp_Q.add(pr.Q[0]);
    pf_M.add(fd.Q_legs[0]);
    pf_Q.add(fd.Q[0]);
    d_P.add(pr.Q_platform[0] - e.Q_platform[0]);
    d_Mp.add(pr.Q_legs[0] - e.Q_legs[0]);
    d_Qp.add(pr.Q[0] - e.Q[0]);
    d_Mf.add(fd.Q_legs[0] - e.Q_legs[0]);
    d_Qf.add(fd.Q[0] - e.Q[0]);
    d_gamma.add(pr.Q_legs[0] - fd.Q_legs[0]);  // the printed γ alone
  }
  const auto residual = [&](Variant v) { return energy_residual(p, paper_example, 0, 1, 400, v, {0.5}); };
  double peak_power = 0;
  energy_residual(p, paper_example, 0, 1, 400, Variant::exact, {0.5}, &peak_power);
  const double r_exact = residual(Variant::exact), r_printed = residual(Variant::paper_printed),
               r_fd = residual(Variant::paper_force_direction), r_7 = residual(Variant::eq7_only),
               r_10 = residual(Variant::eq10_only);
  const auto row = [](const char* name, const Stats& st) {
    std::printf("[ info ]   %-34s [%8.4f, %8.4f]  peak %.4f  rms %.4f\n", name, st.lo, st.hi, st.peak(), st.rms());
  };
  std::printf("[ info ] example, crank 1 (all three equal); N, N m; platform inertia: disc m r_p^2/4, /4, /2\n");
  row("F_1y (on the platform)", Fy);
  row("F_1z (on the platform)", Fz);
  row("exact tau_P", ex_P);
  row("exact tau_M", ex_M);
  row("exact tau", ex_Q);
  row("paper tau_P (eq. 7)", pp_P);
  row("paper tau_M (eq. 10, gamma printed)", pp_M);
  row("paper tau (eqs. 7 + 10)", pp_Q);
  row("paper tau_M (gamma = force dir.)", pf_M);
  row("paper tau (gamma = force dir.)", pf_Q);
  row("eq. 7 - exact tau_P", d_P);
  row("eq. 10 - exact tau_M", d_Mp);
  row("eq. 10 (gamma = force dir.) - exact", d_Mf);
  row("eq. 10: printed gamma - force dir.", d_gamma);
  row("paper - exact tau", d_Qp);
  row("paper (gamma = force dir.) - exact", d_Qf);
  std::printf("[ info ]   peak |d(T+U)/dt| = %.4f W\n", peak_power);
  std::printf("[ info ]   energy residual max|P - dE/dt| / max|dE/dt|: exact %.2e; paper %.3f; paper with gamma as "
              "force direction %.3f; eq. 7 alone %.3f; eq. 10 alone %.3f\n",
              r_exact, r_printed, r_fd, r_7, r_10);
  EXPECT_LT(r_exact, 1e-6);
  EXPECT_GT(r_printed, 0.1);  // the paper's torques violate the energy balance
  EXPECT_GT(r_fd, 0.1);
  EXPECT_GT(r_7, 0.1);
  EXPECT_GT(r_10, 0.1);
}

}  // namespace
