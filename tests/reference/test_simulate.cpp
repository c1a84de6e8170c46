// Tests of the fixed-step integrators of runtime/mechgen/simulate.hpp on ODEs whose solutions
// are known in closed form: the harmonic oscillator q̈ = −ω²q (q = cos ωt), a forced
// q̈ = cos t (q = 1 − cos t) and a damped q̈ = −q̇ (q = 1 − e^−t). No generated code.
#include <gtest/gtest.h>

#include <cmath>

#include "mechgen/simulate.hpp"

namespace {

using mechgen::Integrator;
using mechgen::MotionState;
using mechgen::Status;
using State1 = MotionState<double, 1>;
using Vec1 = std::array<double, 1>;

constexpr double kOmega = 2.0;

Status oscillator(double, const Vec1& q, const Vec1&, Vec1& q_dd) {
  q_dd[0] = -kOmega * kOmega * q[0];
  return Status::ok;
}

Status forced(double t, const Vec1&, const Vec1&, Vec1& q_dd) {
  q_dd[0] = std::cos(t);
  return Status::ok;
}

Status damped(double, const Vec1&, const Vec1& q_d, Vec1& q_dd) {
  q_dd[0] = -q_d[0];
  return Status::ok;
}

double oscillator_energy(const State1& s) {
  return 0.5 * s.q_d[0] * s.q_d[0] + 0.5 * kOmega * kOmega * s.q[0] * s.q[0];
}

/// Integrates from `start` to t_end in steps of h; returns the state reached.
template <typename F>
State1 run(Integrator integrator, State1 start, double t_end, double h, F&& f) {
  const long steps = std::lround(t_end / h);
  const Status status = mechgen::integrate(integrator, start, h, steps, f, [](const State1&) { return Status::ok; });
  EXPECT_EQ(status, Status::ok);
  return start;
}

/// The observed order log2(e(h) / e(h/2)) of the global error at t_end against `exact`.
template <typename F, typename Exact>
double observed_order(Integrator integrator, State1 start, double t_end, double h, F&& f, Exact&& exact) {
  const State1 coarse = run(integrator, start, t_end, h, f);
  const State1 fine = run(integrator, start, t_end, h / 2, f);
  const double e_coarse = std::abs(coarse.q[0] - exact(t_end)) + std::abs(coarse.q_d[0] - exact(-t_end));
  const double e_fine = std::abs(fine.q[0] - exact(t_end)) + std::abs(fine.q_d[0] - exact(-t_end));
  return std::log2(e_coarse / e_fine);
}

// exact(t) for t ≥ 0 is q(t); exact(−t) is q̇(t) (one callable for both, to keep the helper small).
double oscillator_exact(double t) { return t >= 0 ? std::cos(kOmega * t) : -kOmega * std::sin(kOmega * -t); }
double forced_exact(double t) { return t >= 0 ? 1 - std::cos(t) : std::sin(-t); }
double damped_exact(double t) { return t >= 0 ? 1 - std::exp(-t) : std::exp(t); }

const State1 kOscillatorStart{0.0, {1.0}, {0.0}};
const State1 kRest{0.0, {0.0}, {0.0}};
const State1 kDampedStart{0.0, {0.0}, {1.0}};

TEST(Rk4, GlobalErrorIsFourthOrder) {
  for (double h : {0.02, 0.01}) {
    const double order = observed_order(Integrator::rk4, kOscillatorStart, 5.0, h, oscillator, oscillator_exact);
    EXPECT_NEAR(order, 4.0, 0.1) << "oscillator, h = " << h;
  }
  // The time argument (forced) and the rate argument (damped) go to every stage at the right time.
  EXPECT_NEAR(observed_order(Integrator::rk4, kRest, 3.0, 0.05, forced, forced_exact), 4.0, 0.15);
  EXPECT_NEAR(observed_order(Integrator::rk4, kDampedStart, 3.0, 0.05, damped, damped_exact), 4.0, 0.15);
}

TEST(Rk4, MatchesTheExactOscillatorClosely) {
  const State1 end = run(Integrator::rk4, kOscillatorStart, 10.0, 1e-3, oscillator);
  EXPECT_EQ(end.t, 10000 * 1e-3);  // t0 + k·h, not a sum of 10 000 rounded steps
  EXPECT_NEAR(end.q[0], std::cos(kOmega * 10.0), 1e-11);
  EXPECT_NEAR(end.q_d[0], -kOmega * std::sin(kOmega * 10.0), 1e-11);
}

TEST(Rk4, RunsInFloat) {
  // The scalar of a microcontroller: the oscillator over one period, h = 1e-2.
  mechgen::MotionState<float, 1> s{0.0f, {1.0f}, {0.0f}};
  auto f = [](float, const std::array<float, 1>& q, const std::array<float, 1>&, std::array<float, 1>& a) {
    a[0] = -4.0f * q[0];
    return Status::ok;
  };
  const long steps = std::lround(3.14159265358979323846 / 1e-2);
  ASSERT_EQ(mechgen::integrate(Integrator::rk4, s, 1e-2f, steps, f, [](const auto&) { return Status::ok; }), Status::ok);
  EXPECT_NEAR(s.q[0], std::cos(2.0 * steps * 1e-2), 1e-5);
}

TEST(SemiImplicitEuler, GlobalErrorIsFirstOrder) {
  EXPECT_NEAR(observed_order(Integrator::semi_implicit_euler, kRest, 3.0, 1e-3, forced, forced_exact), 1.0, 0.05);
  EXPECT_NEAR(observed_order(Integrator::semi_implicit_euler, kDampedStart, 3.0, 1e-3, damped, damped_exact), 1.0, 0.05);
}

TEST(SemiImplicitEuler, OscillatorEnergyStaysBounded) {
  // Symplectic: the energy error oscillates with amplitude O(hω) and does not drift, over
  // 10 000 periods; explicit Euler would multiply the energy by (1 + h²ω²) every step, which is
  // e^(h²ω² · steps) = e^(~25) here.
  const double h = 1e-2, period = 2 * 3.14159265358979323846 / kOmega;
  State1 s = kOscillatorStart;
  const double e0 = oscillator_energy(s);
  double worst_early = 0, worst_late = 0;
  const long steps = std::lround(10000 * period / h);
  for (long k = 0; k < steps; ++k) {
    ASSERT_EQ(mechgen::semi_implicit_euler_step(s, h, oscillator), Status::ok);
    const double error = std::abs(oscillator_energy(s) - e0) / e0;
    if (k < steps / 100) worst_early = std::max(worst_early, error);
    if (k >= steps - steps / 100) worst_late = std::max(worst_late, error);
  }
  // It conserves H̃ = E − hω²qq̇/2 exactly (H̃ = E0 here, q̇0 = 0), and |ωqq̇| ≤ E, so
  // |E − E0| ≤ (hω/2) E ≤ (hω/2)/(1 − hω/2) E0 = 0.0101 E0.
  const double bound = 0.5 * h * kOmega / (1 - 0.5 * h * kOmega);
  EXPECT_LT(worst_early, bound);
  EXPECT_LT(worst_late, bound);
  EXPECT_GT(worst_late, 0.5 * worst_early);  // an oscillation, not a decay either
}

TEST(Steps, AFailingEvaluationLeavesTheStateAndReturnsItsStatus) {
  for (Integrator integrator : {Integrator::rk4, Integrator::semi_implicit_euler}) {
    for (int failing_call = 0; failing_call < (integrator == Integrator::rk4 ? 4 : 1); ++failing_call) {
      int calls = 0;
      auto fails = [&](double t, const Vec1& q, const Vec1& v, Vec1& a) {
        if (calls++ == failing_call) return Status::not_converged;
        return oscillator(t, q, v, a);
      };
      State1 s{0.5, {0.25}, {-1.0}};
      EXPECT_EQ(mechgen::integrate_step(integrator, s, 0.1, fails), Status::not_converged)
          << to_string(integrator) << ", call " << failing_call;
      EXPECT_EQ(s.t, 0.5);
      EXPECT_EQ(s.q[0], 0.25);
      EXPECT_EQ(s.q_d[0], -1.0);
    }
  }
}

TEST(Steps, AnOverflowIsNonFiniteAndLeavesTheState) {
  auto huge = [](double, const Vec1&, const Vec1&, Vec1& a) {
    a[0] = 1e308;
    return Status::ok;
  };
  for (Integrator integrator : {Integrator::rk4, Integrator::semi_implicit_euler}) {
    State1 s{0.0, {1.0}, {1e308}};
    EXPECT_EQ(mechgen::integrate_step(integrator, s, 10.0, huge), Status::non_finite) << to_string(integrator);
    EXPECT_EQ(s.q[0], 1.0);
  }
}

TEST(Integrate, StopsAtTheFirstFailureOfTheStepOrOfTheCallback) {
  State1 s = kOscillatorStart;
  int seen = 0;
  const Status status = mechgen::integrate(Integrator::rk4, s, 0.1, 100, oscillator, [&](const State1& now) {
    ++seen;
    return now.t > 0.45 ? Status::outside_workspace : Status::ok;
  });
  EXPECT_EQ(status, Status::outside_workspace);
  EXPECT_EQ(seen, 5);               // t = 0.1 .. 0.5, the fifth refused
  EXPECT_NEAR(s.t, 0.4, 1e-15);     // the last state that was ok
}

TEST(InterpolateTable, LinearInsideHeldOutside) {
  // time, Q1, Q2
  const double table[] = {0.0, 1.0, -2.0,  //
                          1.0, 3.0, 0.0,   //
                          3.0, 3.0, 4.0};
  std::array<double, 2> out{};
  ASSERT_EQ(mechgen::interpolate_table(table, 3, 0.25, out), Status::ok);
  EXPECT_DOUBLE_EQ(out[0], 1.5);
  EXPECT_DOUBLE_EQ(out[1], -1.5);
  ASSERT_EQ(mechgen::interpolate_table(table, 3, 2.0, out), Status::ok);
  EXPECT_DOUBLE_EQ(out[0], 3.0);
  EXPECT_DOUBLE_EQ(out[1], 2.0);
  ASSERT_EQ(mechgen::interpolate_table(table, 3, 1.0, out), Status::ok);
  EXPECT_DOUBLE_EQ(out[0], 3.0);
  EXPECT_DOUBLE_EQ(out[1], 0.0);
  ASSERT_EQ(mechgen::interpolate_table(table, 3, -5.0, out), Status::ok);
  EXPECT_EQ(out, (std::array<double, 2>{1.0, -2.0}));
  ASSERT_EQ(mechgen::interpolate_table(table, 3, 7.0, out), Status::ok);
  EXPECT_EQ(out, (std::array<double, 2>{3.0, 4.0}));
  ASSERT_EQ(mechgen::interpolate_table(table, 1, 7.0, out), Status::ok);
  EXPECT_EQ(out, (std::array<double, 2>{1.0, -2.0}));
  EXPECT_EQ(mechgen::interpolate_table(table, 0, 0.5, out), Status::singular);
  EXPECT_EQ(mechgen::interpolate_table(table, 3, std::nan(""), out), Status::non_finite);
}

TEST(InterpolateTable, ManyRowsFindTheirInterval) {
  // Q = t² sampled at 0, 0.1, …, 10: linear interpolation at the midpoints errs by exactly 0.0025.
  std::array<double, 2 * 101> table{};
  for (int i = 0; i <= 100; ++i) table[2 * i] = 0.1 * i, table[2 * i + 1] = 0.01 * i * i;
  for (int i = 0; i < 100; ++i) {
    const double t = 0.1 * i + 0.05;
    std::array<double, 1> out{};
    ASSERT_EQ(mechgen::interpolate_table(table.data(), 101, t, out), Status::ok);
    EXPECT_NEAR(out[0] - t * t, 0.0025, 1e-12) << "t = " << t;
  }
}

TEST(PdControl, PullsTowardTheReferenceAndDamps) {
  mechgen::PdGains<double, 2> gains{{100.0, 10.0}, {2.0, 1.0}};
  std::array<double, 2> force{};
  mechgen::pd_control(gains, {1.0, 0.0}, {0.0, 0.0}, {0.5, -0.5}, {0.9, 0.1}, {1.0, -2.0}, force);
  EXPECT_DOUBLE_EQ(force[0], 0.5 + 100.0 * 0.1 - 2.0 * 1.0);
  EXPECT_DOUBLE_EQ(force[1], -0.5 - 10.0 * 0.1 + 1.0 * 2.0);
}

TEST(PdControl, AHeldOscillatorSettlesOnTheReference) {
  // q̈ = Q on a unit mass: PD with kp = 100, kd = 20 (critical damping) reaches 0.3 from 0.
  const mechgen::PdGains<double, 1> gains{{100.0}, {20.0}};
  auto closed_loop = [&](double, const Vec1& q, const Vec1& v, Vec1& a) {
    mechgen::pd_control(gains, {0.3}, {0.0}, {0.0}, q, v, a);
    return Status::ok;
  };
  const State1 end = run(Integrator::rk4, kRest, 3.0, 1e-3, closed_loop);
  // critically damped: q = 0.3 (1 − (1 + 10t) e^(−10t))
  EXPECT_NEAR(end.q[0], 0.3 * (1 - 31 * std::exp(-30.0)), 1e-9);
}

}  // namespace
