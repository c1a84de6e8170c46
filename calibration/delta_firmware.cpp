#include "delta_firmware.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mechgen::calibration {

namespace {

const char* const names[] = {"s_B", "s_P", "l", "PQ", "da1", "da2", "da3", "dr1", "dr2", "dr3",
                             "dl1", "dl2", "dl3", "e1",  "e2",  "e3",  "tilt_x", "tilt_y"};

constexpr double mm = 1000, pi = 3.14159265358979323846, degrees = 180 / pi;

double at(const std::map<std::string, double>& values, const std::string& name) { return values.at(name); }
double at(const std::map<std::string, double>& values, const char* base, int i) {
  return values.at(base + std::to_string(i + 1));
}

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

/// The delta radius of RRF and Marlin: the horizontal distance from a tower's rod joint to the
/// effector's, (s_B − s_P)/√3, plus the mean of the per-tower radius offsets.
double delta_radius(const std::map<std::string, double>& v) {
  return (at(v, "s_B") - at(v, "s_P")) / std::sqrt(3.0) + (at(v, "dr", 0) + at(v, "dr", 1) + at(v, "dr", 2)) / 3;
}

}  // namespace

bool is_calibrated_delta(const std::vector<std::string>& parameter_names) {
  for (const char* name : names)
    if (std::find(parameter_names.begin(), parameter_names.end(), name) == parameter_names.end()) return false;
  return true;
}

HeightDefinition calibrated_delta_height() { return {"z", "PQ"}; }

FirmwareLines delta_firmware_lines(const std::map<std::string, double>& nominal,
                                   const std::map<std::string, double>& fitted,
                                   std::optional<double> old_homed_height_mm) {
  FirmwareLines out;
  DeltaFirmwareSettings& s = out.settings;
  const double R0 = delta_radius(nominal), R = delta_radius(fitted);
  double rods = 0;
  for (int i = 0; i < 3; ++i) {
    s.rod[i] = (at(fitted, "l") + at(fitted, "dl", i)) * mm;
    rods += s.rod[i] / 3;
    s.angle[i] = at(fitted, "da", i) * degrees;
  }
  s.rod_mean = rods;
  for (int i = 0; i < 3; ++i) s.rod_trim[i] = s.rod[i] - rods;
  s.radius = R * mm;
  // Endstops. The firmware believes carriage i, homed, at H + PQ + √(L_i² − R²) + (its endstop
  // adjustment) — the height that puts the nozzle H above the bed centre — and the fit says it
  // truly is e_i higher than the nominal geometry's belief, H_old + PQ₀ + √(L₀ᵢ² − R₀²). With the
  // fitted geometry the settings must satisfy, per tower (RRF adds its adjustment to the homed
  // carriage height; Marlin moves the carriage down by minus its adjustment after homing):
  //   RRF:    H + adj_i = rhs_i      Marlin: H − adj_i = rhs_i,
  //   rhs_i = H_old + PQ₀ − PQ + √(L₀ᵢ² − R₀²) − √(L_i² − R²) + e_i.
  // RRF normalises the adjustments to mean zero; Marlin wants them all ≤ 0.
  double rhs[3];
  for (int i = 0; i < 3; ++i) {
    const double L0 = at(nominal, "l") + at(nominal, "dl", i), L = at(fitted, "l") + at(fitted, "dl", i);
    rhs[i] = (at(nominal, "PQ") - at(fitted, "PQ") + std::sqrt(L0 * L0 - R0 * R0) - std::sqrt(L * L - R * R) +
              at(fitted, "e", i) - at(nominal, "e", i)) * mm;
  }
  const double mean = (rhs[0] + rhs[1] + rhs[2]) / 3, lowest = std::min({rhs[0], rhs[1], rhs[2]});
  for (int i = 0; i < 3; ++i) {
    s.rrf_endstop[i] = rhs[i] - mean;
    s.marlin_endstop[i] = lowest - rhs[i];
  }
  s.rrf_height_change = mean;
  s.marlin_height_change = lowest;
  if (old_homed_height_mm) {
    s.rrf_homed_height = *old_homed_height_mm + mean;
    s.marlin_homed_height = *old_homed_height_mm + lowest;
  }
  s.tilt_percent[0] = at(fitted, "tilt_x") * 100;
  s.tilt_percent[1] = at(fitted, "tilt_y") * 100;

  const bool equal_rods = std::abs(s.rod_trim[0]) < 5e-4 && std::abs(s.rod_trim[1]) < 5e-4 && std::abs(s.rod_trim[2]) < 5e-4;
  std::string rrf = "M665 L" + format("%.3f", s.rod[0]);
  if (!equal_rods) rrf += ":" + format("%.3f", s.rod[1]) + ":" + format("%.3f", s.rod[2]);
  rrf += " R" + format("%.3f", s.radius);
  if (s.rrf_homed_height) rrf += " H" + format("%.3f", *s.rrf_homed_height);
  rrf += " X" + format("%.3f", s.angle[0]) + " Y" + format("%.3f", s.angle[1]) + " Z" + format("%.3f", s.angle[2]);
  out.reprapfirmware.push_back(rrf);
  out.reprapfirmware.push_back("M666 X" + format("%.3f", s.rrf_endstop[0]) + " Y" + format("%.3f", s.rrf_endstop[1]) +
                               " Z" + format("%.3f", s.rrf_endstop[2]) + " A" + format("%.3f", s.tilt_percent[0]) +
                               " B" + format("%.3f", s.tilt_percent[1]));
  std::string marlin = "M665 L" + format("%.3f", s.rod_mean) + " R" + format("%.3f", s.radius);
  if (s.marlin_homed_height) marlin += " H" + format("%.3f", *s.marlin_homed_height);
  marlin += " X" + format("%.3f", s.angle[0]) + " Y" + format("%.3f", s.angle[1]) + " Z" + format("%.3f", s.angle[2]);
  if (!equal_rods)
    marlin += " A" + format("%.3f", s.rod_trim[0]) + " B" + format("%.3f", s.rod_trim[1]) + " C" + format("%.3f", s.rod_trim[2]);
  out.marlin.push_back(marlin);
  out.marlin.push_back("M666 X" + format("%.3f", s.marlin_endstop[0]) + " Y" + format("%.3f", s.marlin_endstop[1]) +
                       " Z" + format("%.3f", s.marlin_endstop[2]));

  if (!s.rrf_homed_height)
    out.not_mapped.push_back("H (both): the homed height changes by " + format("%+.3f", s.rrf_height_change) +
                             " mm (RRF) / " + format("%+.3f", s.marlin_height_change) +
                             " mm (Marlin); give --homed-height MM (the current M665 H) for the absolute value");
  double dr_spread = 0;
  for (int i = 0; i < 3; ++i)
    dr_spread = std::max(dr_spread, std::abs(at(fitted, "dr", i) - (delta_radius(fitted) - (at(fitted, "s_B") - at(fitted, "s_P")) / std::sqrt(3.0))));
  if (dr_spread * mm >= 5e-4)
    out.not_mapped.push_back("dr1 dr2 dr3 (both): per-tower radius offsets; neither firmware has them, R takes their mean "
                             "(they differ from it by up to " + format("%.3f", dr_spread * mm) + " mm)");
  if (s.tilt_percent[0] != 0 || s.tilt_percent[1] != 0)
    out.not_mapped.push_back("tilt_x tilt_y (Marlin): Marlin's delta has no bed tilt (RRF M666 A B takes it); use bed levelling");
  return out;
}

}  // namespace mechgen::calibration
