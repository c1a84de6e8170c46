// The re-implementation of RepRapFirmware's 6- and 7-factor method
// (tests/reference/rrf_delta_calibration.hpp) on the reference's noiseless probes: geometries
// within its factors are recovered, its default two iterations get most of the way, and a
// geometry outside its factors (a tilted bed) leaves a residual.
#include "calibrated_delta_reference.hpp"
#include "rrf_delta_calibration.hpp"

#include <gtest/gtest.h>

namespace {

namespace cd = reference::calibrated_delta;
namespace rrf = reference::rrf_calibration;

cd::Geometry six_factor_truth() {
  cd::Geometry g;
  g.e = {0.0014L, -0.0017L, 0.0020L};
  g.s_B += 0.0016L;
  g.da[0] = 0.7L * cd::pi / 180, g.da[1] = -0.9L * cd::pi / 180;
  return g;
}

TEST(RrfMethod, RecoversSixAndSevenFactorGeometries) {
  for (int factors : {6, 7}) {
    cd::Geometry truth = six_factor_truth();
    if (factors == 7) truth.l -= 0.0019L;
    std::vector<cd::Probe> probes;
    ASSERT_TRUE(cd::make_probes(cd::Geometry{}, truth, 16, 0.07L, 0, 1, probes));
    const rrf::Result converged = rrf::calibrate(cd::Geometry{}, probes, factors, 100, 1e-10);
    ASSERT_TRUE(converged.ok);
    const rrf::Factors want = rrf::factors_of(truth);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(converged.factors.endstop[i], want.endstop[i], 1e-9);
    EXPECT_NEAR(converged.factors.radius, want.radius, 1e-9);
    EXPECT_NEAR(converged.factors.angle_x, want.angle_x, 1e-9);
    EXPECT_NEAR(converged.factors.angle_y, want.angle_y, 1e-9);
    EXPECT_NEAR(converged.factors.diagonal, want.diagonal, 1e-9);
    EXPECT_LT(converged.rms_after, 1e-15);
    const rrf::Result firmware = rrf::calibrate(cd::Geometry{}, probes, factors, 2);
    EXPECT_EQ(firmware.iterations, 2);
    EXPECT_LT(firmware.rms_after, 1e-3 * firmware.rms_before);
  }
}

TEST(RrfMethod, CannotFitATiltedBed) {
  cd::Geometry truth = six_factor_truth();
  truth.tilt_x = 0.004L;
  std::vector<cd::Probe> probes;
  ASSERT_TRUE(cd::make_probes(cd::Geometry{}, truth, 16, 0.07L, 0, 1, probes));
  const rrf::Result result = rrf::calibrate(cd::Geometry{}, probes, 7, 100, 1e-10);
  ASSERT_TRUE(result.ok);
  EXPECT_GT(result.rms_after, 1e-6);
}

}  // namespace
