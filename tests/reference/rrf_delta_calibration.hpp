// RepRapFirmware's published delta auto-calibration (6 and 7 factors), re-implemented here from
// its description to compare `mechgen calibrate` with on the same probes. Followed:
// RepRapFirmware (Duet3D), src/Movement/Kinematics/LinearDeltaKinematics.cpp,
// LinearDeltaKinematics::DoAutoCalibration, ComputeDerivative and Adjust (the older
// DeltaParameters::ComputeDerivative / DoDeltaCalibration are the same method):
//  * factors: the three endstop corrections, the delta radius, the angle corrections of towers
//    X and Y (Z's stays), and for 7 factors the diagonal rod length (one for all towers);
//  * each derivative of the height is a central difference with a perturbation of 0.2 (mm or
//    degrees) — the endstop ones by moving that carriage by ±0.2 mm;
//  * the step solves the normal equations (DᵀD) v = −Dᵀ r by Gauss–Jordan; the endstop part of
//    the step moves the carriages' believed positions (RRF adjusts the endstops so that the
//    homed carriage heights change by exactly v_i, and the stored probe motor positions with
//    them); radius, angles and rod length change by their v;
//  * RRF stops after 2 iterations; `max_iterations` lets the comparison run it to convergence.
// The kinematics are the independent reference's (calibrated_delta_reference.hpp), in long
// double: this measures the method, not the firmware's float arithmetic. Heights in metres.
#pragma once

#include "calibrated_delta_reference.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <vector>

namespace reference::rrf_calibration {

namespace cd = reference::calibrated_delta;

/// RRF's factors in its units: endstop corrections e (mm; our carriage offsets e_i), delta
/// radius R (mm), angle corrections of towers X and Y (degrees), diagonal rod L (mm).
struct Factors {
  double endstop[3] = {0, 0, 0};
  double radius = 0, angle_x = 0, angle_y = 0, diagonal = 0;
};

/// The reference geometry of `start` (for everything RRF does not fit) with RRF's factors.
inline cd::Geometry geometry(const cd::Geometry& start, const Factors& f) {
  cd::Geometry g = start;
  g.s_B = static_cast<cd::real>(f.radius / 1000) * std::sqrt(3.0L) + g.s_P;  // R = (s_B − s_P)/√3
  g.da[0] = static_cast<cd::real>(f.angle_x) * cd::pi / 180;
  g.da[1] = static_cast<cd::real>(f.angle_y) * cd::pi / 180;
  g.l = static_cast<cd::real>(f.diagonal / 1000);
  for (int i = 0; i < 3; ++i) g.e[i] = static_cast<cd::real>(f.endstop[i] / 1000);
  return g;
}

inline Factors factors_of(const cd::Geometry& g) {
  Factors f;
  f.radius = static_cast<double>((g.s_B - g.s_P) / std::sqrt(3.0L) * 1000);
  f.angle_x = static_cast<double>(g.da[0] * 180 / cd::pi);
  f.angle_y = static_cast<double>(g.da[1] * 180 / cd::pi);
  f.diagonal = static_cast<double>(g.l * 1000);
  for (int i = 0; i < 3; ++i) f.endstop[i] = static_cast<double>(g.e[i] * 1000);
  return f;
}

struct Result {
  Factors factors;
  int iterations = 0;          ///< Gauss–Newton steps taken
  double rms_before = 0, rms_after = 0;  ///< of the height residuals [m]
  bool ok = false;
};

/// Residuals r_k = nozzle height at the probe's carriages − the measured height [m].
inline bool residuals(const cd::Geometry& g, const std::vector<cd::Probe>& probes, Eigen::VectorXd& r) {
  r.resize(static_cast<Eigen::Index>(probes.size()));
  for (std::size_t k = 0; k < probes.size(); ++k) {
    cd::real h;
    if (!cd::nozzle_height(g, probes[k].q, h)) return false;
    r[static_cast<Eigen::Index>(k)] = static_cast<double>(h - probes[k].height);
  }
  return true;
}

/// The 6- or 7-factor calibration from the geometry the probes were taken with. Stops after
/// `max_iterations` steps, or earlier when every step component is below `step_tolerance`
/// times (|factor| + 1) in the factor's unit (the same rule as the mechgen fit, in mm and °).
inline Result calibrate(const cd::Geometry& start, const std::vector<cd::Probe>& probes, int factors,
                        int max_iterations = 2, double step_tolerance = 0) {
  Result result;
  Factors f = factors_of(start);
  const Eigen::Index m = static_cast<Eigen::Index>(probes.size()), n = factors;
  Eigen::VectorXd r;
  if (!residuals(geometry(start, f), probes, r)) return result;
  result.rms_before = std::sqrt(r.squaredNorm() / static_cast<double>(m));
  constexpr double perturb = 0.2;  // mm or degrees, as RRF
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    Eigen::MatrixXd D(m, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      Factors hi = f, lo = f;
      switch (j) {
        case 0: case 1: case 2: hi.endstop[j] += perturb, lo.endstop[j] -= perturb; break;
        case 3: hi.radius += perturb, lo.radius -= perturb; break;
        case 4: hi.angle_x += perturb, lo.angle_x -= perturb; break;
        case 5: hi.angle_y += perturb, lo.angle_y -= perturb; break;
        default: hi.diagonal += perturb, lo.diagonal -= perturb; break;
      }
      Eigen::VectorXd r_hi, r_lo;
      if (!residuals(geometry(start, hi), probes, r_hi) || !residuals(geometry(start, lo), probes, r_lo)) return result;
      D.col(j) = (r_hi - r_lo) / (2 * perturb);  // metres of height per mm or degree
    }
    const Eigen::MatrixXd normal = D.transpose() * D;
    const Eigen::VectorXd v = normal.fullPivLu().solve(-D.transpose() * r);  // Gauss–Jordan's solution
    for (int i = 0; i < 3; ++i) f.endstop[i] += v[i];
    f.radius += v[3], f.angle_x += v[4], f.angle_y += v[5];
    if (n == 7) f.diagonal += v[6];
    ++result.iterations;
    if (!residuals(geometry(start, f), probes, r)) return result;
    bool small = true;
    const double value[7] = {f.endstop[0], f.endstop[1], f.endstop[2], f.radius, f.angle_x, f.angle_y, f.diagonal};
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::abs(v[j]) > step_tolerance * (std::abs(value[j]) + 1)) small = false;
    if (small) break;
  }
  result.factors = f;
  result.rms_after = std::sqrt(r.squaredNorm() / static_cast<double>(m));
  result.ok = true;
  return result;
}

}  // namespace reference::rrf_calibration
