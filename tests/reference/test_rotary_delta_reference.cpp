// The rotary delta's reference (rotary_delta_reference.hpp) against itself, no generator
// involved: its inverse kinematics closes the loops and the trilateration undoes it; its rates
// and accelerations are the central differences of the inverse kinematics along a motion; its
// virtual-work torques deliver the power d(T + U)/dt of its own energies.
#include "rotary_delta_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

namespace ref = reference::rotary_delta;
using Real = ref::Real;
using Vec3 = ref::Vec3;

/// A smooth task motion p(t) about (0.05, −0.03, −0.8) and its derivatives.
struct Motion {
  Vec3 p, pd, pdd;
};
Motion motion(Real t) {
  const Vec3 c(0.05L, -0.03L, -0.8L), A(0.15L, 0.1L, 0.1L), w(2, 3, 5);
  Motion m;
  for (int k = 0; k < 3; ++k) {
    m.p[k] = c[k] + A[k] * std::sin(w[k] * t);
    m.pd[k] = A[k] * w[k] * std::cos(w[k] * t);
    m.pdd[k] = -A[k] * w[k] * w[k] * std::sin(w[k] * t);
  }
  return m;
}

TEST(RotaryDeltaReference, InverseKinematicsClosesTheLoopsAndTrilaterationUndoesIt) {
  const ref::Params q;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int n = 0; n < 500; ++n) {
    const Vec3 p(0.25L * unit(rng), 0.25L * unit(rng), -0.8L + 0.15L * unit(rng));
    Vec3 th, back;
    ASSERT_TRUE(ref::inverse_kinematics(q, p, th));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(static_cast<double>((ref::platform_joint(q, p, i) - ref::elbow(q, th[i], i)).norm()), 0.8, 1e-15);
      EXPECT_GT(std::cos(th[i]), 0) << "the elbow outside: the arm points outwards";
    }
    ASSERT_TRUE(ref::forward_kinematics(q, th, back));
    EXPECT_LE(static_cast<double>((back - p).norm()), 1e-15);
  }
}

TEST(RotaryDeltaReference, RatesAndAccelerationsAreDerivativesOfTheInverseKinematics) {
  const ref::Params q;
  const Real h = 1e-4L;
  auto angles = [&](Real t) {
    Vec3 th;
    EXPECT_TRUE(ref::inverse_kinematics(q, motion(t).p, th));
    return th;
  };
  for (int k = 0; k < 50; ++k) {
    const Real t = 0.1L * k;
    const Motion m = motion(t);
    ref::State s;
    ASSERT_TRUE(ref::state_from_task(q, m.p, m.pd, m.pdd, s));
    const Vec3 d1 = (-angles(t + 2 * h) + 8 * angles(t + h) - 8 * angles(t - h) + angles(t - 2 * h)) / (12 * h);
    const Vec3 d2 = (-angles(t + 2 * h) + 16 * angles(t + h) - 30 * angles(t) + 16 * angles(t - h) - angles(t - 2 * h)) /
                    (12 * h * h);
    EXPECT_LE(static_cast<double>((d1 - s.thd).norm()), 1e-10);
    EXPECT_LE(static_cast<double>((d2 - s.thdd).norm()), 1e-6);
    ref::State j;  // the joint-space way back
    ASSERT_TRUE(ref::state_from_joints(q, s.th, s.thd, s.thdd, j));
    EXPECT_LE(static_cast<double>((j.pd - m.pd).norm()), 1e-14);
    EXPECT_LE(static_cast<double>((j.pdd - m.pdd).norm()), 1e-12);
  }
}

TEST(RotaryDeltaReference, VirtualWorkTorquesDeliverThePowerOfTheEnergies) {
  const ref::Params q;
  const Real h = 1e-4L;
  auto energy = [&](Real t) {
    const Motion m = motion(t);
    ref::State s;
    EXPECT_TRUE(ref::state_from_task(q, m.p, m.pd, m.pdd, s));
    return ref::kinetic_energy(q, s) + ref::potential_energy(q, s);
  };
  Real peak = 0, worst = 0;
  for (int k = 0; k < 500; ++k) {
    const Real t = 0.01L * k;
    const Motion m = motion(t);
    ref::State s;
    ASSERT_TRUE(ref::state_from_task(q, m.p, m.pd, m.pdd, s));
    const Real power = ref::inverse_dynamics(q, s).Q.dot(s.thd);
    const Real dE = (-energy(t + 2 * h) + 8 * energy(t + h) - 8 * energy(t - h) + energy(t - 2 * h)) / (12 * h);
    peak = std::max(peak, std::fabs(power));
    worst = std::max(worst, std::fabs(power - dE));
  }
  EXPECT_GT(peak, 1);
  EXPECT_LE(static_cast<double>(worst), 1e-9 * static_cast<double>(peak));
}

}  // namespace
