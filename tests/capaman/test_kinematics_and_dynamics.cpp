// CaPaMan (paper 002): the emitted kernels at the paper's example poses (exam_ tier), their
// statuses, the symmetry of the torques, and the energy balance along motions (check_ tier).
#include <capaman/capaman.hpp>

#include <mechgen/trajectory.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

namespace {

namespace cm = mechgen::capaman;
using mechgen::Status;
constexpr double degree = M_PI / 180;
const cm::Params<double> p;

std::array<double, 9> pose_at(double a1, double a2, double a3) {
  std::array<double, 9> pose{};
  EXPECT_EQ(cm::forward_kinematics(p, {a1, a2, a3}, pose), Status::ok);
  return pose;
}

TEST(CapamanKinematics, ThePapersExamplePoses) {
  // §4: H at (0, 0, 185.3) mm for α = 60° and (0, 0, 196) mm for α = 90°
  const auto at90 = pose_at(90 * degree, 90 * degree, 90 * degree);
  EXPECT_NEAR(at90[0], 0, 1e-12);
  EXPECT_NEAR(at90[1], 0, 1e-12);
  EXPECT_NEAR(at90[2], 0.196, 1e-12);
  for (int k = 3; k < 9; ++k) EXPECT_NEAR(at90[k], 0, 1e-12);
  const auto at60 = pose_at(60 * degree, 60 * degree, 60 * degree);
  EXPECT_NEAR(at60[0], 0, 1e-12);
  EXPECT_NEAR(at60[1], 0, 1e-12);
  EXPECT_NEAR(at60[2], p.b * std::sin(60 * degree) + p.h, 1e-12);
  EXPECT_NEAR(at60[2] * 1e3, 185.28, 0.005);
  // the ball joints move along Y_k by b cos α: the platform turns about Z by asin(b cos α / r_p),
  // and each slide takes up s = √(r_p² − (b cos α)²) − r_b
  const double tangential = p.b * std::cos(60 * degree);
  EXPECT_NEAR(at60[3], std::asin(tangential / p.r_p), 1e-12);
  EXPECT_NEAR(at60[4], 0, 1e-12);
  EXPECT_NEAR(at60[5], 0, 1e-12);
  for (int k = 6; k < 9; ++k) EXPECT_NEAR(at60[k], std::sqrt(p.r_p * p.r_p - tangential * tangential) - p.r_b, 1e-12);
}

TEST(CapamanKinematics, ClosureVanishesAndJacobiansAreCentralDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(50 * degree, 130 * degree);
  const double h = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const double a[3] = {angle(rng), angle(rng), angle(rng)};
    std::array<double, 9> pose{};
    if (cm::forward_kinematics(p, {a[0], a[1], a[2]}, pose) != Status::ok) continue;
    std::array<double, 12> q{a[0], a[1], a[2]};
    for (int k = 0; k < 9; ++k) q[3 + k] = pose[k];
    std::array<double, 9> gamma{};
    ASSERT_EQ(cm::closure(p, q, gamma), Status::ok);
    for (double g : gamma) EXPECT_NEAR(g, 0, 1e-13);
    std::array<double, 108> J{};
    ASSERT_EQ(cm::jacobians(p, q, J), Status::ok);
    for (int j = 0; j < 12; ++j) {
      std::array<double, 12> plus = q, minus = q;
      plus[j] += h, minus[j] -= h;
      std::array<double, 9> gp{}, gm{};
      cm::closure(p, plus, gp);
      cm::closure(p, minus, gm);
      for (int i = 0; i < 9; ++i) {
        const double fd = (gp[i] - gm[i]) / (2 * h);
        const double emitted = j < 3 ? J[81 + 3 * i + j] : J[9 * i + (j - 3)];  // Γ_ind after Γ_dep
        EXPECT_NEAR(emitted, fd, 1e-8) << "row " << i << ", coordinate " << j;
      }
    }
  }
}

TEST(CapamanKinematics, APoseWithNoAssemblyReturnsAStatus) {
  // With free sliders the prototype assembles for any crank angles; a small platform does not:
  // its ball joints are r_p √3 = 17 mm apart, but one crank up and two down put them b = 80 mm
  // apart in height.
  cm::Params<double> small = p;
  small.r_p = 0.01;
  std::array<double, 9> pose{7, 7, 7, 7, 7, 7, 7, 7, 7};
  const Status s = cm::forward_kinematics(small, {90 * degree, 0.0, 0.0}, pose);
  EXPECT_NE(s, Status::ok);
  for (double v : pose) EXPECT_EQ(v, 7) << "outputs are written only on ok";
  EXPECT_EQ(cm::forward_kinematics(p, {90 * degree, 0.0, 0.0}, pose), Status::ok) << "the prototype does assemble";
}

/// The example motion of §4 and an asymmetric one, with the emitted kernels along them.
struct Motion {
  double from[3], to[3];
  void at(double t, double a[3], double a_d[3], double a_dd[3]) const {
    for (int k = 0; k < 3; ++k) {
      const mechgen::CubicLaw<double> out{from[k], to[k], 0, 0.5}, back{to[k], from[k], 0.5, 1.0};
      const auto s = mechgen::cubic_law(t <= 0.5 ? out : back, t);
      a[k] = s.alpha, a_d[k] = s.alpha_d, a_dd[k] = s.alpha_dd;
    }
  }
};

double total_energy(const double a[3], const double a_d[3]) {
  std::array<double, 9> pose{};
  EXPECT_EQ(cm::forward_kinematics(p, {a[0], a[1], a[2]}, pose), Status::ok);
  std::array<double, 15> v_in{a[0], a[1], a[2]};
  for (int k = 0; k < 9; ++k) v_in[3 + k] = pose[k];
  for (int k = 0; k < 3; ++k) v_in[12 + k] = a_d[k];
  std::array<double, 9> rates{};
  EXPECT_EQ(cm::forward_velocity(p, v_in, rates), Status::ok);
  std::array<double, 24> e_in{};
  for (int k = 0; k < 12; ++k) e_in[k] = v_in[k];
  for (int k = 0; k < 3; ++k) e_in[12 + k] = a_d[k];
  for (int k = 0; k < 9; ++k) e_in[15 + k] = rates[k];
  std::array<double, 2> TU{};
  EXPECT_EQ(cm::energy(p, e_in, TU), Status::ok);
  return TU[0] + TU[1];
}

TEST(CapamanDynamics, SymmetricMotionGivesEqualTorquesAndSharesThatSum) {
  const Motion m{{60 * degree, 60 * degree, 60 * degree}, {120 * degree, 120 * degree, 120 * degree}};
  for (int i = 0; i <= 100; ++i) {
    double a[3], a_d[3], a_dd[3];
    m.at(i / 100.0, a, a_d, a_dd);
    std::array<double, 18> f{};
    ASSERT_EQ(cm::inverse_dynamics_joint(p, {a[0], a[1], a[2], a_d[0], a_d[1], a_d[2], a_dd[0], a_dd[1], a_dd[2]}, f),
              Status::ok);
    EXPECT_NEAR(f[1], f[0], 1e-12);
    EXPECT_NEAR(f[2], f[0], 1e-12);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[3 + k] + f[6 + k], f[k], 1e-12) << "platform + legs = total";
  }
}

/// Σ Q_k α̇_k = d(T+U)/dt, the right side by a fourth-order central difference in time of the
/// emitted energy kernel (an internal check of the Lagrange derivation against its own T, U).
TEST(CapamanDynamics, PowerBalancesTheEnergyRateAlongMotions) {
  const Motion symmetric{{60 * degree, 60 * degree, 60 * degree}, {120 * degree, 120 * degree, 120 * degree}};
  const Motion tilting{{60 * degree, 75 * degree, 90 * degree}, {110 * degree, 80 * degree, 100 * degree}};
  for (const Motion& m : {symmetric, tilting}) {
    double peak = 0, worst = 0;
    const double h = 1e-4;
    for (int i = 1; i < 200; ++i) {
      const double t = i / 200.0;
      if (std::fabs(t - 0.5) < 3 * h) continue;  // α̈ jumps at the turn
      auto E = [&](double s) {
        double a[3], a_d[3], a_dd[3];
        m.at(s, a, a_d, a_dd);
        return total_energy(a, a_d);
      };
      const double rate = (-E(t + 2 * h) + 8 * E(t + h) - 8 * E(t - h) + E(t - 2 * h)) / (12 * h);
      double a[3], a_d[3], a_dd[3];
      m.at(t, a, a_d, a_dd);
      std::array<double, 18> f{};
      ASSERT_EQ(cm::inverse_dynamics_joint(p, {a[0], a[1], a[2], a_d[0], a_d[1], a_d[2], a_dd[0], a_dd[1], a_dd[2]}, f),
                Status::ok);
      const double power = f[0] * a_d[0] + f[1] * a_d[1] + f[2] * a_d[2];
      peak = std::max(peak, std::fabs(power));
      worst = std::max(worst, std::fabs(power - rate));
    }
    std::printf("peak power %.4g W, largest |Qᵀα̇ − d(T+U)/dt| %.3g W\n", peak, worst);
    EXPECT_LE(worst, 1e-8 * peak);
  }
}

}  // namespace
