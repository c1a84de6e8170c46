// CaPaMan: the emitted kernels against the independent reference (tests/reference/
// capaman_reference.hpp: Newton's method on its own closure, Newton–Euler for the platform,
// virtual work for the legs) on random asymmetric states — tilted platform, non-zero rates —
// and along the paper's example, with the energy balance computed from the reference's T + U.
#include <capaman/capaman.hpp>

#include "capaman_reference.hpp"

#include <mechgen/trajectory.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace {

namespace cm = mechgen::capaman;
namespace ref = reference::capaman;
using mechgen::Status;
constexpr double degree = M_PI / 180;

struct Draw {
  Eigen::Vector3d alpha, alpha_d, alpha_dd;
};

std::vector<Draw> asymmetric_states(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(50 * degree, 130 * degree), rate(-3, 3), acc(-30, 30);
  std::vector<Draw> d;
  for (int i = 0; i < count; ++i)
    d.push_back({{angle(rng), angle(rng), angle(rng)}, {rate(rng), rate(rng), rate(rng)}, {acc(rng), acc(rng), acc(rng)}});
  return d;
}

double relative(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  return (got - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
}

TEST(CapamanVsReference, TheInitialGuessIsTheDirectKinematics) {
  // models/capaman.yaml guesses the pose by eq. 1 in closed form (docs/capaman.md §3, in Z-Y-X
  // angles): it must be exact — within rounding of the emitted Newton solution, so that the cold
  // forward_kinematics stops after one step — and on the reference's branch (its Newton stops at
  // |Γ| ≤ 1e-13 m, so agrees to ~1e-12), over the cranks' range of CapamanCheck (tilts to ~70°).
  const ref::Params rp;
  const cm::Params<double> p;
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> near(45 * degree, 135 * degree), wide(-30 * degree, 150 * degree);
  double worst_solved = 0, worst_reference = 0;
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector3d alpha = n % 2 ? Eigen::Vector3d(near(rng), near(rng), near(rng))
                                        : Eigen::Vector3d(wide(rng), wide(rng), wide(rng));
    ref::Pose want;
    ASSERT_TRUE(ref::forward_kinematics(rp, alpha, want));
    const Eigen::Matrix<double, 9, 1> q = ref::pose_vector(want);
    std::array<double, 9> guess{}, solved{};
    ASSERT_EQ(cm::detail::forward_kinematics_initial_guess(p, {alpha[0], alpha[1], alpha[2]}, guess), Status::ok);
    ASSERT_EQ(cm::forward_kinematics(p, {alpha[0], alpha[1], alpha[2]}, solved), Status::ok);
    for (int k = 0; k < 9; ++k) {
      worst_solved = std::max(worst_solved, std::fabs(guess[k] - solved[k]));
      worst_reference = std::max(worst_reference, std::fabs(guess[k] - q[k]));
    }
  }
  std::printf("[ info ] initial guess: max |guess − emitted Newton| %.2e, max |guess − reference| %.2e (m, rad)\n",
              worst_solved, worst_reference);
  EXPECT_LT(worst_solved, 1e-14);    // rounding; the first Newton step's tolerance is 1e-11
  EXPECT_LT(worst_reference, 1e-11);
}

TEST(CapamanVsReference, DirectKinematicsAndRates) {
  const ref::Params rp;
  const cm::Params<double> p;
  double worst_tilt = 0;
  for (const Draw& s : asymmetric_states(500, 1)) {
    ref::State want;
    ASSERT_TRUE(ref::state_from_joint(rp, s.alpha, s.alpha_d, s.alpha_dd, want));
    std::array<double, 9> pose{};
    ASSERT_EQ(cm::forward_kinematics(p, {s.alpha[0], s.alpha[1], s.alpha[2]}, pose), Status::ok);
    const Eigen::Matrix<double, 9, 1> q = ref::pose_vector(want.pose);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(pose[k], q[k], 1e-12);
    worst_tilt = std::max(worst_tilt, std::max(std::fabs(pose[4]), std::fabs(pose[5])));
    std::array<double, 15> v_in{s.alpha[0], s.alpha[1], s.alpha[2]};
    for (int k = 0; k < 9; ++k) v_in[3 + k] = pose[k];
    for (int k = 0; k < 3; ++k) v_in[12 + k] = s.alpha_d[k];
    std::array<double, 9> rates{};
    ASSERT_EQ(cm::forward_velocity(p, v_in, rates), Status::ok);
    Eigen::Matrix<double, 9, 1> want_rates;
    want_rates << want.rates.v, want.rates.angles_d, want.rates.s_d;
    EXPECT_LE(relative(Eigen::Map<Eigen::Matrix<double, 9, 1>>(rates.data()), want_rates), 1e-10);
    std::array<double, 18> a_in{};
    for (int k = 0; k < 15; ++k) a_in[k] = v_in[k];
    for (int k = 0; k < 3; ++k) a_in[15 + k] = s.alpha_dd[k];
    std::array<double, 9> accelerations{};
    ASSERT_EQ(cm::forward_acceleration(p, a_in, accelerations), Status::ok);
    Eigen::Matrix<double, 9, 1> want_acc;
    want_acc << want.acc.a, want.acc.angles_dd, want.acc.s_dd;
    EXPECT_LE(relative(Eigen::Map<Eigen::Matrix<double, 9, 1>>(accelerations.data()), want_acc), 1e-9);
  }
  EXPECT_GT(worst_tilt, 5 * degree) << "the states must tilt the platform";
}

TEST(CapamanVsReference, JointInverseDynamicsAndItsSplit) {
  const ref::Params rp;
  const cm::Params<double> p;
  for (const Draw& s : asymmetric_states(500, 2)) {
    ref::Torques want;
    ASSERT_TRUE(ref::inverse_dynamics_joint(rp, s.alpha, s.alpha_d, s.alpha_dd, want));
    std::array<double, 18> f{};
    ASSERT_EQ(cm::inverse_dynamics_joint(p, {s.alpha[0], s.alpha[1], s.alpha[2], s.alpha_d[0], s.alpha_d[1],
                                             s.alpha_d[2], s.alpha_dd[0], s.alpha_dd[1], s.alpha_dd[2]},
                                         f),
              Status::ok);
    const double scale = want.Q.cwiseAbs().maxCoeff();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f[k], want.Q[k], 1e-9 * scale);
      EXPECT_NEAR(f[3 + k], want.Q_platform[k], 1e-9 * scale);
      EXPECT_NEAR(f[6 + k], want.Q_legs[k], 1e-9 * scale);
    }
    // the multipliers of a coincidence are the joint forces: λ_k = F_ky Y_k + F_kz Z
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d F = want.F_y[k] * ref::leg_y(k) + want.F_z[k] * Eigen::Vector3d::UnitZ();
      const double force_scale = std::max(1.0, (want.F_y.cwiseAbs().maxCoeff() + want.F_z.cwiseAbs().maxCoeff()));
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::fabs(f[9 + 3 * k + i]), std::fabs(F[i]), 1e-9 * force_scale);
    }
  }
}

TEST(CapamanVsReference, TheReferencesCheckState) {
  // α = (70°, 100°, 120°), α̇ = (1, −2, 0.5) rad/s, α̈ = (10, −5, 20) rad/s²: the reference's own
  // numbers, recomputed here, and the emitted kernel
  const Eigen::Vector3d a(70 * degree, 100 * degree, 120 * degree), a_d(1, -2, 0.5), a_dd(10, -5, 20);
  ref::Torques want;
  ASSERT_TRUE(ref::inverse_dynamics_joint(ref::Params{}, a, a_d, a_dd, want));
  std::array<double, 18> f{};
  ASSERT_EQ(cm::inverse_dynamics_joint(cm::Params<double>{}, {a[0], a[1], a[2], a_d[0], a_d[1], a_d[2], a_dd[0], a_dd[1], a_dd[2]}, f),
            Status::ok);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], want.Q[k], 1e-10);
  EXPECT_NEAR(want.Q[0], 0.523832745877, 1e-9);
}

TEST(CapamanVsReference, EnergyBalanceWithTheReferencesEnergy) {
  const ref::Params rp;
  const cm::Params<double> p;
  struct Motion {
    double from[3], to[3];
  };
  for (const Motion& m : {Motion{{60 * degree, 60 * degree, 60 * degree}, {120 * degree, 120 * degree, 120 * degree}},
                          Motion{{60 * degree, 75 * degree, 90 * degree}, {110 * degree, 80 * degree, 100 * degree}}}) {
    auto joint = [&](double t, Eigen::Vector3d& a, Eigen::Vector3d& a_d, Eigen::Vector3d& a_dd) {
      for (int k = 0; k < 3; ++k) {
        const mechgen::CubicLaw<double> out{m.from[k], m.to[k], 0, 0.5}, back{m.to[k], m.from[k], 0.5, 1.0};
        const auto s = mechgen::cubic_law(t <= 0.5 ? out : back, t);
        a[k] = s.alpha, a_d[k] = s.alpha_d, a_dd[k] = s.alpha_dd;
      }
    };
    auto energy = [&](double t) {
      Eigen::Vector3d a, a_d, a_dd;
      joint(t, a, a_d, a_dd);
      ref::State s;
      EXPECT_TRUE(ref::state_from_joint(rp, a, a_d, a_dd, s));
      const ref::Energy e = ref::energy(rp, s);
      return e.T + e.U;
    };
    double peak = 0, worst = 0;
    const double h = 1e-4;
    for (int i = 1; i < 200; ++i) {
      const double t = i / 200.0;
      if (std::fabs(t - 0.5) < 3 * h) continue;
      const double rate = (-energy(t + 2 * h) + 8 * energy(t + h) - 8 * energy(t - h) + energy(t - 2 * h)) / (12 * h);
      Eigen::Vector3d a, a_d, a_dd;
      joint(t, a, a_d, a_dd);
      std::array<double, 18> f{};
      ASSERT_EQ(cm::inverse_dynamics_joint(p, {a[0], a[1], a[2], a_d[0], a_d[1], a_d[2], a_dd[0], a_dd[1], a_dd[2]}, f),
                Status::ok);
      const double power = f[0] * a_d[0] + f[1] * a_d[1] + f[2] * a_d[2];
      peak = std::max(peak, std::fabs(power));
      worst = std::max(worst, std::fabs(power - rate));
    }
    std::printf("peak power %.4g W, largest |Qᵀα̇ − d(T+U)/dt| (reference energy) %.3g W\n", peak, worst);
    EXPECT_LE(worst, 1e-8 * peak);
  }
}

}  // namespace
