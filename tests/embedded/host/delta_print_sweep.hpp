// Float error of the prismatic delta's inverse kinematics (and inverse dynamics) over the print
// volume of an Anycubic Kossel, emitted kernels against the hand-written Marlin-style closed forms
// (bench/handwritten/prismatic_delta_handwritten.hpp), on the same points in the same run.
// Used by the ctest test (test_delta_float_error.cpp) and by the report program
// (delta_print_sweep.cpp, for docs/embedded.md).
//
// Points: the platform centre P on a square grid of step `step_xy` cut to the print disc
// x² + y² <= radius², at heights z = z_lo, z_lo + step_z, ..., z_hi. The model's frame puts the
// nozzle on the bed at z = PQ = 0.030 m (the home pose), so z_lo = 0.030 m is the bed and
// z_hi = 0.330 m is 300 mm above it. The Kossel's print radius is 85 mm.
//
// Error of a float IK at a point: max over the three carts of |q_float - q_ref|, where q_ref is the
// emitted double IK (default double parameters) at the same float-rounded point: the error is what
// float arithmetic and float parameters add, not the rounding of the point itself. Both float IKs
// see the same float point; the emitted one its float Params defaults, the hand-written one
// make_invariants(Params<float>{}) (the towers computed once in float, as Marlin does).
// The hand-written IK in long double checks the reference itself.
#pragma once

#include <prismatic_delta/mechgen_prismatic_delta.h>
#include <prismatic_delta_handwritten.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>

namespace mechgen_embedded::delta_print_sweep {

struct Volume {
  double radius = 0.085;  ///< [m] print radius (Anycubic Kossel)
  double step_xy = 0.001; ///< [m] grid step in x and y
  double z_lo = 0.030;    ///< [m] platform centre height with the nozzle on the bed (z = PQ)
  double z_hi = 0.330;    ///< [m] 300 mm above the bed
  double step_z = 0.010;  ///< [m]
};

/// Error statistics of one float kernel over the sweep [µm, or N for forces].
struct Error {
  double max = 0;        ///< largest error
  double rms = 0;        ///< root mean square over points (each point: max over the outputs)
  double at[3] = {0, 0, 0};  ///< the point of the largest error [m]
  std::size_t worse_than_other = 0;  ///< points where this kernel's error exceeds the other's
};

struct IkResult {
  std::size_t points = 0;       ///< points swept (all reachable)
  std::size_t unreachable = 0;  ///< points where a kernel returned a status (should be 0)
  Error emitted;                ///< emitted float IK (mechgen_prismatic_delta_inverse_kinematics_f) [µm]
  Error marlin;                 ///< hand-written Marlin-style float IK [µm]
  double reference_check_um = 0;  ///< max |emitted double − hand-written long double| [µm]
};

/// Calls f(x, y, z) for every point of the volume.
template <class F>
void for_each_point(const Volume& v, F&& f) {
  const long n_xy = std::lround(v.radius / v.step_xy);
  const long n_z = std::lround((v.z_hi - v.z_lo) / v.step_z);
  for (long k = 0; k <= n_z; ++k)
    for (long i = -n_xy; i <= n_xy; ++i)
      for (long j = -n_xy; j <= n_xy; ++j) {
        const double x = static_cast<double>(i) * v.step_xy, y = static_cast<double>(j) * v.step_xy;
        if (x * x + y * y > v.radius * v.radius * (1 + 1e-12)) continue;
        f(x, y, v.z_lo + static_cast<double>(k) * v.step_z);
      }
}

/// v rounded to float. Through a volatile: Debian's GCC 12.2 at -O2/-O3 (SLP vectorizer) was seen
/// to store the unrounded doubles for `const double pd[] = {pf[0], pf[1], ...}` built from
/// `const float pf[] = {float(x), float(y), ...}`, so that the reference ran on other points.
inline float to_float(double v) {
  volatile float f = static_cast<float>(v);
  return f;
}

inline void finish(Error& e, double sum2, std::size_t n) { e.rms = n ? std::sqrt(sum2 / static_cast<double>(n)) : 0; }

/// The IK sweep: emitted float IK and Marlin-style float IK against the emitted double IK.
inline IkResult sweep_ik(const Volume& v = Volume{}) {
  namespace hw = handwritten::prismatic_delta;
  const hw::Invariants<float> kf = hw::make_invariants(hw::Params<float>{});
  const hw::Invariants<long double> kl = hw::make_invariants(hw::Params<long double>{});
  IkResult r;
  double sum2_e = 0, sum2_m = 0;
  for_each_point(v, [&](double x, double y, double z) {
    const float pf[3] = {to_float(x), to_float(y), to_float(z)};
    const double pd[3] = {static_cast<double>(pf[0]), static_cast<double>(pf[1]), static_cast<double>(pf[2])};
    const long double pl[3] = {static_cast<long double>(pf[0]), static_cast<long double>(pf[1]),
                               static_cast<long double>(pf[2])};
    double q_ref[3];
    float q_emitted[3], q_marlin[3];
    long double q_ld[3];
    if (mechgen_prismatic_delta_inverse_kinematics_d(nullptr, pd, q_ref) != 0 ||
        mechgen_prismatic_delta_inverse_kinematics_f(nullptr, pf, q_emitted) != 0 ||
        !hw::inverse_kinematics(kf, pf, q_marlin) || !hw::inverse_kinematics(kl, pl, q_ld)) {
      ++r.unreachable;
      return;
    }
    double e_emitted = 0, e_marlin = 0;
    for (int i = 0; i < 3; ++i) {
      e_emitted = std::max(e_emitted, 1e6 * std::fabs(static_cast<double>(q_emitted[i]) - q_ref[i]));
      e_marlin = std::max(e_marlin, 1e6 * std::fabs(static_cast<double>(q_marlin[i]) - q_ref[i]));
      r.reference_check_um =
          std::max(r.reference_check_um, static_cast<double>(1e6L * std::fabs(static_cast<long double>(q_ref[i]) - q_ld[i])));
    }
    ++r.points;
    sum2_e += e_emitted * e_emitted;
    sum2_m += e_marlin * e_marlin;
    if (e_emitted > e_marlin) ++r.emitted.worse_than_other;
    if (e_marlin > e_emitted) ++r.marlin.worse_than_other;
    if (e_emitted > r.emitted.max) r.emitted = {e_emitted, 0, {pd[0], pd[1], pd[2]}, r.emitted.worse_than_other};
    if (e_marlin > r.marlin.max) r.marlin = {e_marlin, 0, {pd[0], pd[1], pd[2]}, r.marlin.worse_than_other};
  });
  finish(r.emitted, sum2_e, r.points);
  finish(r.marlin, sum2_m, r.points);
  return r;
}

struct DynamicsResult {
  std::size_t points = 0, unreachable = 0;
  double v_max = 0, a_max = 0;  ///< [m/s], [m/s²] bounds of the random task rates
  Error emitted;   ///< emitted float inverse_dynamics_task, max over Q1..Q3 [N]
  Error marlin;    ///< hand-written float inverse_dynamics_task, max over Q1..Q3 [N]
  double max_q = 0;  ///< largest |Q| of the reference [N]
};

/// The inverse-dynamics sweep over the same volume (coarser grid): at each point a task velocity
/// and acceleration drawn uniformly in balls of radius v_max and a_max (seeded), actuator forces Q
/// of the emitted float inverse_dynamics_task and of the hand-written float one against the emitted
/// double kernel at the same float-rounded state.
inline DynamicsResult sweep_dynamics(const Volume& v, double v_max, double a_max, unsigned seed = 5) {
  namespace hw = handwritten::prismatic_delta;
  const hw::Invariants<float> kf = hw::make_invariants(hw::Params<float>{});
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto ball = [&](double radius, double* out) {
    double n2 = 0;
    for (int i = 0; i < 3; ++i) out[i] = normal(rng), n2 += out[i] * out[i];
    const double s = radius * std::cbrt(unit(rng)) / std::sqrt(n2);
    for (int i = 0; i < 3; ++i) out[i] *= s;
  };
  DynamicsResult r;
  r.v_max = v_max, r.a_max = a_max;
  double sum2_e = 0, sum2_m = 0;
  for_each_point(v, [&](double x, double y, double z) {
    double vel[3], acc[3];
    ball(v_max, vel);
    ball(a_max, acc);
    const double s[9] = {x, y, z, vel[0], vel[1], vel[2], acc[0], acc[1], acc[2]};
    float sf[9];
    double sd[9];
    for (int i = 0; i < 9; ++i) sf[i] = to_float(s[i]), sd[i] = static_cast<double>(sf[i]);
    double out_d[6];
    float out_f[6], q_hw[3], lambda_hw[3];
    if (mechgen_prismatic_delta_inverse_dynamics_task_d(nullptr, sd, out_d) != 0 ||
        mechgen_prismatic_delta_inverse_dynamics_task_f(nullptr, sf, out_f) != 0 ||
        !hw::inverse_dynamics_task(kf, sf, sf + 3, sf + 6, q_hw, lambda_hw)) {
      ++r.unreachable;
      return;
    }
    double e_emitted = 0, e_marlin = 0;
    for (int i = 0; i < 3; ++i) {
      e_emitted = std::max(e_emitted, std::fabs(static_cast<double>(out_f[i]) - out_d[i]));
      e_marlin = std::max(e_marlin, std::fabs(static_cast<double>(q_hw[i]) - out_d[i]));
      r.max_q = std::max(r.max_q, std::fabs(out_d[i]));
    }
    ++r.points;
    sum2_e += e_emitted * e_emitted;
    sum2_m += e_marlin * e_marlin;
    if (e_emitted > e_marlin) ++r.emitted.worse_than_other;
    if (e_marlin > e_emitted) ++r.marlin.worse_than_other;
    if (e_emitted > r.emitted.max) r.emitted = {e_emitted, 0, {sd[0], sd[1], sd[2]}, r.emitted.worse_than_other};
    if (e_marlin > r.marlin.max) r.marlin = {e_marlin, 0, {sd[0], sd[1], sd[2]}, r.marlin.worse_than_other};
  });
  finish(r.emitted, sum2_e, r.points);
  finish(r.marlin, sum2_m, r.points);
  return r;
}

}  // namespace mechgen_embedded::delta_print_sweep
