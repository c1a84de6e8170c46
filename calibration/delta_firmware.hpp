// The calibrated prismatic delta's parameters (models/prismatic_delta_calibrated.yaml) as the
// configuration lines of delta printer firmware: RepRapFirmware's M665/M666 and Marlin's
// M665/M666 (docs/calibration.md has the derivation). This unit, not the generator, knows that
// model's parameter names: it is the one place where they are interpreted.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mechgen::calibration {

/// Whether a model's parameters are those of the calibrated delta (every name this unit reads).
bool is_calibrated_delta(const std::vector<std::string>& parameter_names);

/// How the calibrated delta's probes are fitted: the nozzle's height above the bed is the
/// forward kinematics' output `height_output` minus the parameter `height_offset` (z − PQ).
struct HeightDefinition {
  std::string height_output;
  std::string height_offset;
};
HeightDefinition calibrated_delta_height();

/// The firmware's settings, in its units (mm, degrees, percent).
struct DeltaFirmwareSettings {
  double rod[3];            ///< diagonal rod lengths (RRF M665 L a:b:c)
  double rod_mean;          ///< Marlin M665 L
  double rod_trim[3];       ///< Marlin M665 A B C: rod[i] − rod_mean
  double radius;            ///< M665 R: (s_B − s_P)/√3 + mean(dr)
  double angle[3];          ///< M665 X Y Z: tower angle corrections, counter-clockwise [°]
  std::optional<double> rrf_homed_height, marlin_homed_height;  ///< M665 H (needs the old H)
  double rrf_height_change, marlin_height_change;               ///< H − old H
  double rrf_endstop[3];    ///< RRF M666 X Y Z (mean zero)
  double marlin_endstop[3]; ///< Marlin M666 X Y Z (all ≤ 0)
  double tilt_percent[2];   ///< RRF M666 A B
};

struct FirmwareLines {
  DeltaFirmwareSettings settings;
  std::vector<std::string> reprapfirmware, marlin;
  std::vector<std::string> not_mapped;   ///< what neither or one firmware can take, in sentences
};

/// The settings that make the firmware, configured for `nominal` (the start values: the
/// geometry the probes were taken with, all endstop adjustments zero), move like `fitted`.
/// `old_homed_height_mm` is the firmware's current M665 H; without it H is left out of the
/// lines and its change is stated instead. Both maps hold every parameter, SI units.
FirmwareLines delta_firmware_lines(const std::map<std::string, double>& nominal,
                                   const std::map<std::string, double>& fitted,
                                   std::optional<double> old_homed_height_mm);

}  // namespace mechgen::calibration
