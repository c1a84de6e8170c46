// calibration/delta_firmware.hpp: the calibrated delta's parameters as RepRapFirmware's and
// Marlin's M665/M666, for trims whose settings follow from the firmware's rules by hand:
// RRF's homed carriage height H + √(L² − R²) + adjustment (mean-zero adjustments), Marlin's
// carriages moved down by −adjustment after homing (adjustments ≤ 0), angles counter-clockwise
// in degrees, tilt in percent.
#include "delta_firmware.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace mechgen::calibration;

std::map<std::string, double> symmetric() {
  std::map<std::string, double> p{{"s_B", 0.218}, {"s_P", 0.050}, {"l", 0.218}, {"PQ", 0.030}, {"tilt_x", 0}, {"tilt_y", 0}};
  for (const char* base : {"da", "dr", "dl", "e"})
    for (int i = 1; i <= 3; ++i) p[base + std::to_string(i)] = 0;
  return p;
}

TEST(DeltaFirmware, RecognisesTheCalibratedDelta) {
  std::vector<std::string> names;
  for (const auto& [name, value] : symmetric()) names.push_back(name);
  EXPECT_TRUE(is_calibrated_delta(names));
  names.pop_back();
  EXPECT_FALSE(is_calibrated_delta(names));
}

TEST(DeltaFirmware, ZeroTrimsAreTheNominalSettings) {
  const FirmwareLines lines = delta_firmware_lines(symmetric(), symmetric(), 250.0);
  EXPECT_EQ(lines.reprapfirmware[0], "M665 L218.000 R96.995 H250.000 X0.000 Y0.000 Z0.000");
  EXPECT_EQ(lines.reprapfirmware[1], "M666 X0.000 Y0.000 Z0.000 A0.000 B0.000");
  EXPECT_EQ(lines.marlin[0], "M665 L218.000 R96.995 H250.000 X0.000 Y0.000 Z0.000");
  EXPECT_EQ(lines.marlin[1], "M666 X0.000 Y0.000 Z0.000");
  EXPECT_TRUE(lines.not_mapped.empty());
}

TEST(DeltaFirmware, EndstopOffsetsBecomeAdjustmentsAndHomedHeight) {
  auto fitted = symmetric();
  fitted["e1"] = 0.001, fitted["e2"] = 0.002, fitted["e3"] = 0.0035;  // carriages 1, 2, 3.5 mm higher than believed
  const FirmwareLines lines = delta_firmware_lines(symmetric(), fitted, 250.0);
  // RRF: H + adj_i = 250 + e_i, mean zero: H = 252.167, adj = e − mean
  EXPECT_EQ(lines.reprapfirmware[1], "M666 X-1.167 Y-0.167 Z1.333 A0.000 B0.000");
  EXPECT_NEAR(*lines.settings.rrf_homed_height, 250 + 6.5 / 3, 1e-9);
  // Marlin: H − adj_i = 250 + e_i, all ≤ 0: H = 251, adj = 1 − e
  EXPECT_EQ(lines.marlin[1], "M666 X0.000 Y-1.000 Z-2.500");
  EXPECT_NEAR(*lines.settings.marlin_homed_height, 251, 1e-9);
}

TEST(DeltaFirmware, RodsRadiusAnglesAndTilt) {
  auto fitted = symmetric();
  fitted["l"] = 0.2185, fitted["s_B"] = 0.219;               // L +0.5 mm, R +1/√3 mm
  fitted["da1"] = 0.5 * M_PI / 180, fitted["da3"] = -0.25 * M_PI / 180;
  fitted["tilt_x"] = 0.002, fitted["tilt_y"] = -0.001;
  const FirmwareLines lines = delta_firmware_lines(symmetric(), fitted, std::nullopt);
  const double R0 = 168 / std::sqrt(3.0), R = 169 / std::sqrt(3.0);
  EXPECT_NEAR(lines.settings.radius, R, 1e-9);
  EXPECT_NEAR(lines.settings.rod[0], 218.5, 1e-9);
  EXPECT_NEAR(lines.settings.angle[0], 0.5, 1e-12);
  EXPECT_NEAR(lines.settings.angle[2], -0.25, 1e-12);
  // the homed carriage heights keep their place: H changes by √(L₀² − R₀²) − √(L² − R²)
  const double change = std::sqrt(218 * 218 - R0 * R0) - std::sqrt(218.5 * 218.5 - R * R);
  EXPECT_NEAR(lines.settings.rrf_height_change, change, 1e-9);
  EXPECT_NEAR(lines.settings.marlin_height_change, change, 1e-9);
  EXPECT_EQ(lines.reprapfirmware[1], "M666 X0.000 Y0.000 Z0.000 A0.200 B-0.100");
  EXPECT_EQ(lines.reprapfirmware[0].find(" H"), std::string::npos);  // no --homed-height: no H
  ASSERT_EQ(lines.not_mapped.size(), 2u);
  EXPECT_NE(lines.not_mapped[0].find("the homed height changes by"), std::string::npos);
  EXPECT_NE(lines.not_mapped[1].find("Marlin's delta has no bed tilt"), std::string::npos);
}

TEST(DeltaFirmware, PerTowerRodsAndRadii) {
  auto fitted = symmetric();
  fitted["dl1"] = 0.001, fitted["dl2"] = -0.0005;
  fitted["dr1"] = 0.0006, fitted["dr2"] = 0.0003;
  const FirmwareLines lines = delta_firmware_lines(symmetric(), fitted, 250.0);
  EXPECT_EQ(lines.reprapfirmware[0].substr(0, 28), "M665 L219.000:217.500:218.00");
  // Marlin: the mean rod and the trims about it (M665 A B C)
  EXPECT_NEAR(lines.settings.rod_mean, 218 + 0.5 / 3, 1e-9);
  EXPECT_NE(lines.marlin[0].find(" A0.833 B-0.667 C-0.167"), std::string::npos);
  EXPECT_NEAR(lines.settings.radius, 168 / std::sqrt(3.0) + 0.3, 1e-9);
  ASSERT_EQ(lines.not_mapped.size(), 1u);
  EXPECT_NE(lines.not_mapped[0].find("per-tower radius offsets"), std::string::npos);
}

}  // namespace
