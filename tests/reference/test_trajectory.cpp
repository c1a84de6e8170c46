// Tests of the cubic point-to-point law of Carvalho & Ceccarelli, "The Inverse Dynamics of Cassino
// Parallel Manipulator" (paper 002), eq. 2, as implemented in runtime/mechgen/trajectory.hpp.
#include <gtest/gtest.h>

#include <cmath>

#include "mechgen/trajectory.hpp"

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

// The paper's example (§4): cranks from 60° to 120° in 0.5 s; here shifted to start at t_i = 0.5 s,
// where the paper's literal "t" instead of "t − t_i" would give a wrong start.
const mechgen::CubicLaw<double> kLaw{60 * kDeg, 120 * kDeg, 0.5, 1.0};

TEST(CubicLaw, EndpointsAndRestAtBothEnds) {
  const auto a = mechgen::cubic_law(kLaw, kLaw.t_i);
  const auto b = mechgen::cubic_law(kLaw, kLaw.t_f);
  EXPECT_NEAR(a.alpha, kLaw.alpha_i, 1e-15);
  EXPECT_NEAR(b.alpha, kLaw.alpha_f, 1e-15);
  EXPECT_NEAR(a.alpha_d, 0, 1e-15);
  EXPECT_NEAR(b.alpha_d, 0, 1e-14);
  // α̈ = ±6Δ/D² at the ends, and the midpoint is reached at mid-time with peak rate 1.5Δ/D.
  const double delta = kLaw.alpha_f - kLaw.alpha_i, dur = kLaw.t_f - kLaw.t_i;
  EXPECT_NEAR(a.alpha_dd, 6 * delta / (dur * dur), 1e-12);
  EXPECT_NEAR(b.alpha_dd, -6 * delta / (dur * dur), 1e-12);
  const auto m = mechgen::cubic_law(kLaw, 0.75);
  EXPECT_NEAR(m.alpha, 90 * kDeg, 1e-15);
  EXPECT_NEAR(m.alpha_d, 1.5 * delta / dur, 1e-13);
  EXPECT_NEAR(m.alpha_dd, 0, 1e-12);
}

TEST(CubicLaw, ConstantOutsideTheInterval) {
  for (double t : {-1.0, 0.0, 0.4999}) {
    const auto s = mechgen::cubic_law(kLaw, t);
    EXPECT_EQ(s.alpha, kLaw.alpha_i) << "t = " << t;
    EXPECT_EQ(s.alpha_d, 0) << "t = " << t;
    EXPECT_EQ(s.alpha_dd, 0) << "t = " << t;
  }
  for (double t : {1.0001, 2.0, 100.0}) {
    const auto s = mechgen::cubic_law(kLaw, t);
    EXPECT_EQ(s.alpha, kLaw.alpha_f) << "t = " << t;
    EXPECT_EQ(s.alpha_d, 0) << "t = " << t;
    EXPECT_EQ(s.alpha_dd, 0) << "t = " << t;
  }
}

TEST(CubicLaw, MatchesThePaperFormulaWithTauAndIsContinuous) {
  const double delta = kLaw.alpha_f - kLaw.alpha_i, dur = kLaw.t_f - kLaw.t_i;
  for (int k = 0; k <= 100; ++k) {
    const double t = kLaw.t_i + dur * k / 100, tau = t - kLaw.t_i;
    const double eq2 = kLaw.alpha_i + 3 * delta / (dur * dur) * tau * tau - 2 * delta / (dur * dur * dur) * tau * tau * tau;
    EXPECT_NEAR(mechgen::cubic_law(kLaw, t).alpha, eq2, 1e-15) << "t = " << t;
  }
  // With t in place of τ (the paper's literal text) the law would not start at α_i for t_i ≠ 0:
  const double literal = kLaw.alpha_i + 3 * delta / (dur * dur) * kLaw.t_i * kLaw.t_i -
                         2 * delta / (dur * dur * dur) * kLaw.t_i * kLaw.t_i * kLaw.t_i;
  EXPECT_GT(std::abs(literal - kLaw.alpha_i), 0.1);
  // α and α̇ are continuous at both ends.
  const double e = 1e-9;
  EXPECT_NEAR(mechgen::cubic_law(kLaw, kLaw.t_i - e).alpha, mechgen::cubic_law(kLaw, kLaw.t_i + e).alpha, 1e-15);
  EXPECT_NEAR(mechgen::cubic_law(kLaw, kLaw.t_f - e).alpha, mechgen::cubic_law(kLaw, kLaw.t_f + e).alpha, 1e-15);
  EXPECT_NEAR(mechgen::cubic_law(kLaw, kLaw.t_f - e).alpha_d, 0, 1e-7);
}

TEST(CubicLaw, DerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (int k = 1; k < 100; ++k) {
    const double t = kLaw.t_i + (kLaw.t_f - kLaw.t_i) * k / 100;
    const auto s = mechgen::cubic_law(kLaw, t);
    const auto p = mechgen::cubic_law(kLaw, t + h), m = mechgen::cubic_law(kLaw, t - h);
    EXPECT_NEAR(s.alpha_d, (p.alpha - m.alpha) / (2 * h), 1e-8) << "t = " << t;
    EXPECT_NEAR(s.alpha_dd, (p.alpha_d - m.alpha_d) / (2 * h), 1e-7) << "t = " << t;
  }
}

TEST(CubicLaw, BackwardMoveAndFloat) {
  const mechgen::CubicLaw<double> back{120 * kDeg, 60 * kDeg, 0.5, 1.0};
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.5 + k / 100.0;
    const auto f = mechgen::cubic_law(kLaw, t), b = mechgen::cubic_law(back, t);
    EXPECT_NEAR(f.alpha + b.alpha, 180 * kDeg, 1e-14) << "t = " << t;  // mirror image
    EXPECT_NEAR(f.alpha_d + b.alpha_d, 0, 1e-13) << "t = " << t;
  }
  const mechgen::CubicLaw<float> lf{1.0f, 2.0f, 0.5f, 1.0f};
  const mechgen::CubicLaw<double> ld{1.0, 2.0, 0.5, 1.0};
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.45 + k / 100.0;
    const auto sf = mechgen::cubic_law(lf, static_cast<float>(t));
    const auto sd = mechgen::cubic_law(ld, static_cast<double>(static_cast<float>(t)));
    EXPECT_NEAR(static_cast<double>(sf.alpha), sd.alpha, 1e-6) << "t = " << t;
    EXPECT_NEAR(static_cast<double>(sf.alpha_d), sd.alpha_d, 1e-5) << "t = " << t;
    EXPECT_NEAR(static_cast<double>(sf.alpha_dd), sd.alpha_dd, 1e-4) << "t = " << t;
  }
}

TEST(CubicLaw, DegenerateDurationIsAStep) {
  const mechgen::CubicLaw<double> step{0.0, 1.0, 1.0, 1.0};
  EXPECT_EQ(mechgen::cubic_law(step, 0.5).alpha, 0.0);
  EXPECT_EQ(mechgen::cubic_law(step, 1.0).alpha, 1.0);
  EXPECT_TRUE(std::isfinite(mechgen::cubic_law(step, 1.0).alpha_dd));
}

}  // namespace
