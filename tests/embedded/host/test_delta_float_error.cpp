// Done-when of issue 5: over the Anycubic Kossel's print volume (radius 85 mm, bed to 300 mm above
// it, 1 mm x 1 mm x 10 mm grid), the float error of the emitted prismatic-delta inverse kinematics
// is no larger than that of the hand-written Marlin-style IK, on the same points in the same run.
// The sweep is tests/embedded/host/delta_print_sweep.hpp (also behind docs/embedded.md).
#include "delta_print_sweep.hpp"

#include <gtest/gtest.h>

namespace ds = mechgen_embedded::delta_print_sweep;

TEST(DeltaFloatError, EmittedIkNoWorseThanMarlinOverPrintRadius) {
  const ds::IkResult r = ds::sweep_ik();
  RecordProperty("points", static_cast<int>(r.points));
  std::printf("print volume: %zu points; float IK error vs double: emitted max %.4f um (rms %.4f), "
              "Marlin-style max %.4f um (rms %.4f)\n",
              r.points, r.emitted.max, r.emitted.rms, r.marlin.max, r.marlin.rms);
  EXPECT_EQ(r.unreachable, 0u) << "every point of the print volume is reachable";
  EXPECT_GT(r.points, 600000u);
  EXPECT_LE(r.emitted.max, r.marlin.max)
      << "emitted float IK worst error " << r.emitted.max << " um at (" << r.emitted.at[0] << ", "
      << r.emitted.at[1] << ", " << r.emitted.at[2] << ") m exceeds the Marlin-style IK's " << r.marlin.max << " um";
  // and both are far below a step: 1/80 mm for a typical 16-microstep, 20-tooth GT2 belt
  EXPECT_LT(r.emitted.max, 1.0);
}

// The worst point is decided by which way a few roundings of the same size go (both maxima are
// about 0.9 ulp of q at the top of the volume), the RMS by all of them: the RMS is the robust
// comparison, and the emitted IK must not lose it either.
TEST(DeltaFloatError, EmittedIkRmsNoWorseThanMarlinOverPrintRadius) {
  const ds::IkResult r = ds::sweep_ik();
  EXPECT_LE(r.emitted.rms, r.marlin.rms) << "emitted RMS " << r.emitted.rms << " um, Marlin-style " << r.marlin.rms;
}

TEST(DeltaFloatError, DoubleReferenceAgreesWithHandwrittenLongDouble) {
  ds::Volume coarse;
  coarse.step_xy = 0.005;
  coarse.step_z = 0.05;
  const ds::IkResult r = ds::sweep_ik(coarse);
  EXPECT_GT(r.points, 1000u);
  EXPECT_LT(r.reference_check_um, 1e-6) << "the double IK used as reference is itself off";
}

TEST(DeltaFloatError, InverseDynamicsFloatErrorIsSmall) {
  ds::Volume coarse;
  coarse.step_xy = 0.005;
  coarse.step_z = 0.03;
  const ds::DynamicsResult r = ds::sweep_dynamics(coarse, 0.3, 3.0);
  std::printf("inverse_dynamics_task: %zu states; float Q error vs double: emitted max %.3g N, "
              "hand-written max %.3g N (|Q| up to %.3g N)\n",
              r.points, r.emitted.max, r.marlin.max, r.max_q);
  EXPECT_EQ(r.unreachable, 0u);
  EXPECT_LT(r.emitted.max, 1e-4 * r.max_q) << "float Q error above 1e-4 of the largest force";
}
