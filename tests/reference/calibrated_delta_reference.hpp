// Independent reference for the calibrated prismatic delta (models/prismatic_delta_calibrated.yaml)
// and a synthetic probe generator that makes probe data the way a delta printer does. Written by
// hand from the geometry (three spheres of rod length about the carriages' joints, shifted by the
// platform's joint pattern), in long double; no generated code, nothing of the generator.
//
// Conventions (docs/calibration.md, the model file's header):
//  * tower i stands at angle θ_i + da_i, θ = 210°, 330°, 90°, radius s_B/√3 + dr_i; rods l + dl_i;
//  * the firmware's carriage position q_i puts the carriage's joint at height q_i + e_i;
//  * the bed is the plane Z = tilt_x X + tilt_y Y; the platform centre is at (x, y, Z) with
//    z = Z − tilt_x x − tilt_y y its height above the bed, the nozzle PQ below it: the nozzle's
//    height above the bed is z − PQ.
// Indices 0..2 here are the model's 1..3. SI units, angles in radians.
#pragma once

#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace reference::calibrated_delta {

using real = long double;
using Vec3 = std::array<real, 3>;

struct Geometry {
  real s_B = 0.218L, s_P = 0.050L, l = 0.218L, PQ = 0.030L;
  std::array<real, 3> da{}, dr{}, dl{}, e{};
  real tilt_x = 0, tilt_y = 0;
};

inline constexpr real pi = 3.141592653589793238462643383279502884L;

/// Where tower i's carriage joint (at q = −e) and platform joint i differ horizontally: the
/// carriage joint's (x, y) minus the platform joint's offset from the platform centre.
inline std::array<real, 2> tower_offset(const Geometry& g, int i) {
  const real nominal_angle[3] = {7 * pi / 6, 11 * pi / 6, pi / 2};
  const real radius = g.s_B / std::sqrt(3.0L) + g.dr[i];
  const real angle = nominal_angle[i] + g.da[i];
  // the platform joints form the same pattern as the nominal towers, circumradius s_P/√3
  const real platform = g.s_P / std::sqrt(3.0L);
  return {radius * std::cos(angle) - platform * std::cos(nominal_angle[i]),
          radius * std::sin(angle) - platform * std::sin(nominal_angle[i])};
}

/// The platform centre's Z in the tower frame for task coordinates (x, y, z above the bed).
inline real platform_Z(const Geometry& g, real x, real y, real z) { return z + g.tilt_x * x + g.tilt_y * y; }

/// Inverse kinematics: the firmware carriage positions for the platform centre at (x, y, z);
/// false when a tower cannot reach. The joint sits √(L² − horizontal²) above the platform joint.
inline bool carriages(const Geometry& g, real x, real y, real z, Vec3& q) {
  const real Z = platform_Z(g, x, y, z);
  for (int i = 0; i < 3; ++i) {
    const auto t = tower_offset(g, i);
    const real L = g.l + g.dl[i];
    const real horizontal2 = (x - t[0]) * (x - t[0]) + (y - t[1]) * (y - t[1]);
    if (horizontal2 >= L * L) return false;
    q[i] = Z + std::sqrt(L * L - horizontal2) - g.e[i];
  }
  return true;
}

/// Forward kinematics by trilateration: the platform centre C satisfies |C − c_i| = L_i with
/// c_i = (t_i, q_i + e_i), the three spheres' centres; C is the intersection below the centres.
/// Returns (x, y, z above the bed); false when the spheres do not meet.
inline bool platform(const Geometry& g, const Vec3& q, Vec3& task) {
  std::array<Vec3, 3> c;
  std::array<real, 3> L;
  for (int i = 0; i < 3; ++i) {
    const auto t = tower_offset(g, i);
    c[i] = {t[0], t[1], q[i] + g.e[i]};
    L[i] = g.l + g.dl[i];
  }
  auto sub = [](const Vec3& a, const Vec3& b) { return Vec3{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto scale = [](const Vec3& a, real s) { return Vec3{a[0] * s, a[1] * s, a[2] * s}; };
  auto cross = [](const Vec3& a, const Vec3& b) {
    return Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  // the textbook trilateration: an orthonormal frame (ex, ey, ez) on the three centres
  const Vec3 d21 = sub(c[1], c[0]);
  const real d = std::sqrt(dot(d21, d21));
  const Vec3 ex = scale(d21, 1 / d);
  const Vec3 d31 = sub(c[2], c[0]);
  const real i_ = dot(ex, d31);
  Vec3 ey = sub(d31, scale(ex, i_));
  const real ey_norm = std::sqrt(dot(ey, ey));
  ey = scale(ey, 1 / ey_norm);
  Vec3 ez = cross(ex, ey);
  if (ez[2] > 0) ez = scale(ez, -1);  // the root below the centres
  const real j_ = dot(ey, d31);
  const real a = (L[0] * L[0] - L[1] * L[1] + d * d) / (2 * d);
  const real b = (L[0] * L[0] - L[2] * L[2] + i_ * i_ + j_ * j_ - 2 * i_ * a) / (2 * j_);
  const real h2 = L[0] * L[0] - a * a - b * b;
  if (!(h2 >= 0)) return false;
  const real h = std::sqrt(h2);
  Vec3 C;
  for (int k = 0; k < 3; ++k) C[k] = c[0][k] + a * ex[k] + b * ey[k] + h * ez[k];
  task = {C[0], C[1], C[2] - g.tilt_x * C[0] - g.tilt_y * C[1]};
  return true;
}

/// The nozzle's height above the bed at carriage positions q.
inline bool nozzle_height(const Geometry& g, const Vec3& q, real& height) {
  Vec3 task;
  if (!platform(g, q, task)) return false;
  height = task[2] - g.PQ;
  return true;
}

/// Probe points (x, y) of the nozzle on a disc of radius r: the centre and rings, like the
/// patterns delta firmware probes (7: the centre and 6 on the rim at the towers' angles and
/// between them; 10: 7 plus 3 at half the radius in front of the towers; 16: the centre, 12 on
/// the rim every 30°, 3 at half the radius; other counts: the centre and rings of 6k points).
inline std::vector<std::array<real, 2>> probe_points(int count, real r) {
  std::vector<std::array<real, 2>> points{{0, 0}};
  auto ring = [&](int n, real radius, real start) {
    for (int k = 0; k < n; ++k) {
      const real a = start + 2 * pi * k / n;
      points.push_back({radius * std::cos(a), radius * std::sin(a)});
    }
  };
  if (count == 7) ring(6, r, pi / 2);
  else if (count == 10) ring(6, r, pi / 2), ring(3, r / 2, pi / 2);
  else if (count == 16) ring(12, r, pi / 2), ring(3, r / 2, pi / 2);
  else
    for (int k = 1; static_cast<int>(points.size()) < count; ++k) ring(6 * k, r * k / 4, pi / 2);
  points.resize(count);
  return points;
}

struct Probe {
  Vec3 q;         ///< firmware carriage positions when the probe triggered
  real height;    ///< the nozzle's height above the bed then, as the probe reports it
};

/// What a printer records when it probes: the firmware, believing `nominal`, moves the nozzle
/// above (x, y) and lowers it — all three carriages together, which lowers the true nozzle along
/// Z by the same amount — until the nozzle of the `truth` geometry touches the bed. The probe
/// then holds the carriage positions; height 0 (a nozzle-contact probe). With noise > 0 the
/// trigger is early or late by a Gaussian error of that standard deviation [m]: the carriages
/// stop that much off, the recorded height is still 0. False when a point is unreachable.
inline bool make_probes(const Geometry& nominal, const Geometry& truth, int count, real radius, real noise,
                        unsigned seed, std::vector<Probe>& probes) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> error(0.0, 1.0);
  probes.clear();
  for (const auto& xy : probe_points(count, radius)) {
    Vec3 q;
    if (!carriages(nominal, xy[0], xy[1], nominal.PQ, q)) return false;  // nozzle nominally on the bed
    real height;
    if (!nozzle_height(truth, q, height)) return false;
    // lowering every carriage by `height` lowers the true platform by exactly that much
    real shift = height;
    for (int iteration = 0; iteration < 4; ++iteration) {  // exact already; re-checked to rounding
      Vec3 lowered{q[0] - shift, q[1] - shift, q[2] - shift};
      real h;
      if (!nozzle_height(truth, lowered, h)) return false;
      shift += h;
    }
    const real trigger_error = noise > 0 ? noise * static_cast<real>(error(random)) : 0;
    probes.push_back({{q[0] - shift + trigger_error, q[1] - shift + trigger_error, q[2] - shift + trigger_error}, 0});
  }
  return true;
}

}  // namespace reference::calibrated_delta
