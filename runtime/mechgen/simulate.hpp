// mechgen runtime: fixed-step integration of a mechanism's motion over its actuated coordinates.
//
// The state is the actuated coordinates q and their rates q̇ (a closed chain has as many degrees
// of freedom as actuators); an acceleration function q̈ = f(t, q, q̇) — for a mechanism, the
// generated forward_dynamics_joint kernel with the actuator forces of a callback — returns a
// Status, and a step that meets a non-ok status leaves the state as it was and returns it. The
// dependent coordinates are not integrated: after each step the caller solves them from q by
// (warm-started) forward kinematics, so the state never drifts off the closure.
//
// Two integrators:
//  * classical Runge–Kutta (RK4): four evaluations per step, global error O(h⁴);
//  * semi-implicit (symplectic) Euler: q̇ ← q̇ + h f(t, q, q̇), then q ← q + h q̇ (the new rate).
//    One evaluation per step, global error O(h). For a constant mass matrix and forces that do
//    not depend on q̇ it is symplectic and the energy error stays bounded (it oscillates, O(h),
//    without drift); a configuration-dependent mass matrix makes it merely first order.
//
// Also here, for the actuator forces: linear interpolation in a time table and a PD law.
// Header-only C++17, templated on the scalar T (float or double): no heap, no exceptions, no I/O,
// no static mutable state — usable on a microcontroller.
#pragma once

#include "status.hpp"

#include <array>
#include <cmath>
#include <cstddef>

namespace mechgen {

/// The integrated state: time [s], actuated coordinates q and their rates q̇.
template <typename T, std::size_t N>
struct MotionState {
  T t = T(0);
  std::array<T, N> q{};
  std::array<T, N> q_d{};
};

enum class Integrator {
  rk4,                  ///< classical Runge–Kutta, order 4
  semi_implicit_euler,  ///< symplectic Euler (velocity first), order 1
};

/// A short lower-case name, as the CLI spells it in --integrator.
constexpr const char* to_string(Integrator integrator) noexcept {
  return integrator == Integrator::rk4 ? "rk4" : "semi_implicit_euler";
}

namespace simulate_detail {

template <typename T, std::size_t N>
inline bool all_finite(const std::array<T, N>& values) noexcept {
  for (const T v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

/// out = base + scale · slope, element by element.
template <typename T, std::size_t N>
inline void axpy(const std::array<T, N>& base, T scale, const std::array<T, N>& slope, std::array<T, N>& out) noexcept {
  for (std::size_t i = 0; i < N; ++i) out[i] = base[i] + scale * slope[i];
}

}  // namespace simulate_detail

/// One RK4 step of length h on y = (q, q̇), y' = (q̇, f): `acceleration(t, q, q_d, q_dd)` fills
/// q_dd and returns a Status. On ok the state is advanced to t + h; otherwise it is unchanged
/// and the first non-ok status is returned (Status::non_finite when the new state is not finite).
template <typename T, std::size_t N, typename Acceleration>
inline Status rk4_step(MotionState<T, N>& state, T h, Acceleration&& acceleration) noexcept {
  using simulate_detail::axpy;
  const std::array<T, N>& q = state.q;
  const std::array<T, N>& v = state.q_d;
  const T half = h / T(2);
  // Stage k: position slope = the stage's rate, rate slope = its acceleration.
  std::array<T, N> a1{}, a2{}, a3{}, a4{}, q_stage{}, v2{}, v3{}, v4{};
  Status status = acceleration(state.t, q, v, a1);
  if (status != Status::ok) return status;
  axpy(q, half, v, q_stage);
  axpy(v, half, a1, v2);
  status = acceleration(state.t + half, static_cast<const std::array<T, N>&>(q_stage),
                        static_cast<const std::array<T, N>&>(v2), a2);
  if (status != Status::ok) return status;
  axpy(q, half, v2, q_stage);
  axpy(v, half, a2, v3);
  status = acceleration(state.t + half, static_cast<const std::array<T, N>&>(q_stage),
                        static_cast<const std::array<T, N>&>(v3), a3);
  if (status != Status::ok) return status;
  axpy(q, h, v3, q_stage);
  axpy(v, h, a3, v4);
  status = acceleration(state.t + h, static_cast<const std::array<T, N>&>(q_stage),
                        static_cast<const std::array<T, N>&>(v4), a4);
  if (status != Status::ok) return status;
  MotionState<T, N> next;
  const T sixth = h / T(6);
  for (std::size_t i = 0; i < N; ++i) {
    next.q[i] = q[i] + sixth * (v[i] + T(2) * v2[i] + T(2) * v3[i] + v4[i]);
    next.q_d[i] = v[i] + sixth * (a1[i] + T(2) * a2[i] + T(2) * a3[i] + a4[i]);
  }
  next.t = state.t + h;
  if (!simulate_detail::all_finite(next.q) || !simulate_detail::all_finite(next.q_d)) return Status::non_finite;
  state = next;
  return Status::ok;
}

/// One semi-implicit (symplectic) Euler step: q̇ ← q̇ + h f(t, q, q̇), then q ← q + h q̇ with the
/// new rate. Same contract as rk4_step.
template <typename T, std::size_t N, typename Acceleration>
inline Status semi_implicit_euler_step(MotionState<T, N>& state, T h, Acceleration&& acceleration) noexcept {
  std::array<T, N> a{};
  const Status status = acceleration(state.t, static_cast<const std::array<T, N>&>(state.q),
                                     static_cast<const std::array<T, N>&>(state.q_d), a);
  if (status != Status::ok) return status;
  MotionState<T, N> next;
  for (std::size_t i = 0; i < N; ++i) {
    next.q_d[i] = state.q_d[i] + h * a[i];
    next.q[i] = state.q[i] + h * next.q_d[i];
  }
  next.t = state.t + h;
  if (!simulate_detail::all_finite(next.q) || !simulate_detail::all_finite(next.q_d)) return Status::non_finite;
  state = next;
  return Status::ok;
}

/// One step of the chosen integrator.
template <typename T, std::size_t N, typename Acceleration>
inline Status integrate_step(Integrator integrator, MotionState<T, N>& state, T h, Acceleration&& acceleration) noexcept {
  return integrator == Integrator::rk4 ? rk4_step(state, h, acceleration)
                                       : semi_implicit_euler_step(state, h, acceleration);
}

/// `steps` steps of length h; after each, `after_step(state)` returns a Status (a mechanism
/// solves its dependent coordinates there, and may log). The time after step k is t₀ + k·h,
/// not a running sum of h (which would be off by k rounding errors). Stops at the first non-ok
/// status and returns it; `state` then holds the last state that was ok.
template <typename T, std::size_t N, typename Acceleration, typename AfterStep>
inline Status integrate(Integrator integrator, MotionState<T, N>& state, T h, long steps, Acceleration&& acceleration,
                        AfterStep&& after_step) noexcept {
  const T t_start = state.t;
  for (long k = 0; k < steps; ++k) {
    const MotionState<T, N> before = state;
    Status status = integrate_step(integrator, state, h, acceleration);
    state.t = t_start + static_cast<T>(k + 1) * h;
    if (status == Status::ok) status = after_step(static_cast<const MotionState<T, N>&>(state));
    if (status != Status::ok) {
      state = before;
      return status;
    }
  }
  return Status::ok;
}

// ---------------------------------------------------------------------------------------------
// Actuator forces
// ---------------------------------------------------------------------------------------------

/// Linear interpolation in a time table held by the caller: `rows` rows of 1 + N values, row
/// major, time first, times strictly increasing. Before the first time the first row's values
/// hold, after the last time the last row's (zero-order hold at both ends). Returns
/// Status::non_finite for a non-finite t and Status::singular for an empty table; `out` is
/// written only on ok. Binary search: O(log rows).
template <typename T, std::size_t N>
inline Status interpolate_table(const T* table, std::size_t rows, T t, std::array<T, N>& out) noexcept {
  constexpr std::size_t stride = N + 1;
  if (rows == 0) return Status::singular;
  if (!std::isfinite(t)) return Status::non_finite;
  const T* first = table;
  const T* last = table + (rows - 1) * stride;
  if (rows == 1 || t <= first[0]) {
    for (std::size_t i = 0; i < N; ++i) out[i] = first[1 + i];
    return Status::ok;
  }
  if (t >= last[0]) {
    for (std::size_t i = 0; i < N; ++i) out[i] = last[1 + i];
    return Status::ok;
  }
  std::size_t low = 0, high = rows - 1;  // table[low] ≤ t < table[high]
  while (high - low > 1) {
    const std::size_t middle = low + (high - low) / 2;
    if (table[middle * stride] <= t) low = middle;
    else high = middle;
  }
  const T* a = table + low * stride;
  const T* b = table + high * stride;
  const T w = (t - a[0]) / (b[0] - a[0]);
  for (std::size_t i = 0; i < N; ++i) out[i] = a[1 + i] + w * (b[1 + i] - a[1 + i]);
  return Status::ok;
}

/// PD law toward a reference motion: Q_i = kp_i (q_ref_i − q_i) + kd_i (q̇_ref_i − q̇_i), plus a
/// feed-forward term (e.g. the static forces at the reference, so that it holds without error).
template <typename T, std::size_t N>
struct PdGains {
  std::array<T, N> kp{};  ///< [N/m or N·m/rad] stiffness per actuated coordinate
  std::array<T, N> kd{};  ///< [N·s/m or N·m·s/rad] damping per actuated coordinate
};

template <typename T, std::size_t N>
inline void pd_control(const PdGains<T, N>& gains, const std::array<T, N>& q_ref, const std::array<T, N>& q_d_ref,
                       const std::array<T, N>& feed_forward, const std::array<T, N>& q, const std::array<T, N>& q_d,
                       std::array<T, N>& force) noexcept {
  for (std::size_t i = 0; i < N; ++i)
    force[i] = feed_forward[i] + gains.kp[i] * (q_ref[i] - q[i]) + gains.kd[i] * (q_d_ref[i] - q_d[i]);
}

}  // namespace mechgen
