// mechgen runtime: trajectory laws used to drive the kernels.
//
//  * Lissajous path of Colombo & Lentini, "Prismatic Delta Robot: A Lagrangian Approach"
//    (paper 001), eq. 18, travelled at constant speed with the law of eq. 19.
//  * Cubic point-to-point law of Carvalho & Ceccarelli, "The Inverse Dynamics of Cassino Parallel
//    Manipulator" (paper 002), eq. 2.
//
// Header-only C++17, templated on the scalar T (float or double): no heap, no exceptions, no I/O,
// no static mutable state, no Eigen. SI units: metres, seconds, radians.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace mechgen {

namespace trajectory_detail {
template <class T>
constexpr T pi = T(3.14159265358979323846264338327950288L);

template <class T>
constexpr T dot(const std::array<T, 3>& a, const std::array<T, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
}  // namespace trajectory_detail

// ---------------------------------------------------------------------------------------------
// Lissajous path, paper 001 eq. 18
// ---------------------------------------------------------------------------------------------

/// Parameters of the Lissajous path p(u) = (x0 sin(wx u + phx), y0 sin(wy u + phy), z0) of paper 001
/// eq. 18; x0, y0 [m] are the half-widths, z0 [m] the constant height (the paper's PQ: the nozzle
/// then moves on z = 0); the path is closed for u in [0, 1]. Defaults are the paper's values.
template <class T>
struct LissajousPath {
  T x0;                                   ///< [m] amplitude along X
  T y0;                                   ///< [m] amplitude along Y
  T z0;                                   ///< [m] constant height of the path
  T wx = T(6) * trajectory_detail::pi<T>;  ///< [rad] ω_x per unit of u
  T wy = T(4) * trajectory_detail::pi<T>;  ///< [rad] ω_y per unit of u
  T phx = trajectory_detail::pi<T> / T(2);  ///< [rad] φ_x
  T phy = T(0);                            ///< [rad] φ_y
};

/// A point of a path and its first two derivatives with respect to the path parameter u.
template <class T>
struct PathPoint {
  std::array<T, 3> p;    ///< [m] position p(u)
  std::array<T, 3> dp;   ///< [m] dp/du
  std::array<T, 3> ddp;  ///< [m] d²p/du²
};

/// Position, tangent and curvature vector of the Lissajous path at u (paper 001 eq. 18 and its
/// exact derivatives in u).
template <class T>
PathPoint<T> lissajous(const LissajousPath<T>& path, T u) {
  const T ax = path.wx * u + path.phx;
  const T ay = path.wy * u + path.phy;
  const T sx = std::sin(ax), cx = std::cos(ax);
  const T sy = std::sin(ay), cy = std::cos(ay);
  PathPoint<T> r{};
  r.p = {path.x0 * sx, path.y0 * sy, path.z0};
  r.dp = {path.x0 * path.wx * cx, path.y0 * path.wy * cy, T(0)};
  r.ddp = {-path.x0 * path.wx * path.wx * sx, -path.y0 * path.wy * path.wy * sy, T(0)};
  return r;
}

// ---------------------------------------------------------------------------------------------
// Constant speed along a path, paper 001 eq. 19
// ---------------------------------------------------------------------------------------------

/// Time derivatives of the path parameter: u_d [1/s], u_dd [1/s²].
template <class T>
struct PathRates {
  T u_d;
  T u_dd;
};

/// Exact path-parameter rates for constant speed v [m/s] (the law behind paper 001 eq. 19):
/// |p'| u̇ = v gives u̇ = v/|p'| and, differentiating, ü = −v² (p'·p'')/|p'|⁴; returns false
/// (and leaves `out` untouched) where the path is stationary, |p'| = 0.
template <class T>
bool constant_speed_rates(const PathPoint<T>& pt, T v, PathRates<T>& out) {
  const T n2 = trajectory_detail::dot(pt.dp, pt.dp);  // |p'|²
  if (!(n2 > T(0))) return false;
  const T n = std::sqrt(n2);
  out.u_d = v / n;
  out.u_dd = -v * v * trajectory_detail::dot(pt.dp, pt.ddp) / (n2 * n2);
  return true;
}

/// Advances the path parameter by one sample period Ts [s] at constant speed v [m/s] with the
/// second-order Taylor step of paper 001 eq. 19, u_{k+1} = u_k + Ts v/|p'| − Ts²/2 v² (p'·p'')/|p'|⁴
/// (= u + Ts u̇ + Ts²/2 ü); returns false (u unchanged) where |p'| = 0.
template <class T>
bool constant_speed_step(const LissajousPath<T>& path, T v, T Ts, T& u) {
  PathRates<T> r{};
  if (!constant_speed_rates(lissajous(path, u), v, r)) return false;
  u = u + Ts * r.u_d + T(0.5) * Ts * Ts * r.u_dd;
  return true;
}

/// Task-space position [m], velocity [m/s] and acceleration [m/s²] of a point moving on a path.
template <class T>
struct TaskSample {
  std::array<T, 3> position;
  std::array<T, 3> velocity;
  std::array<T, 3> acceleration;
};

/// Exact task-space motion at u when the Lissajous path (eq. 18) is travelled at constant speed
/// v [m/s] (eq. 19): position p, velocity p' u̇, acceleration p'' u̇² + p' ü; false where |p'| = 0.
template <class T>
bool constant_speed_sample(const LissajousPath<T>& path, T u, T v, TaskSample<T>& out) {
  const PathPoint<T> pt = lissajous(path, u);
  PathRates<T> r{};
  if (!constant_speed_rates(pt, v, r)) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    out.position[i] = pt.p[i];
    out.velocity[i] = pt.dp[i] * r.u_d;
    out.acceleration[i] = pt.ddp[i] * r.u_d * r.u_d + pt.dp[i] * r.u_dd;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Cubic point-to-point law, paper 002 eq. 2
// ---------------------------------------------------------------------------------------------

/// A rest-to-rest cubic move of one coordinate from alpha_i at t_i [s] to alpha_f at t_f [s]
/// (paper 002 eq. 2); alpha in any unit (rad for the CaPaMan cranks). Requires t_f > t_i.
template <class T>
struct CubicLaw {
  T alpha_i;
  T alpha_f;
  T t_i;
  T t_f;
};

/// Value, first and second time derivative of a coordinate.
template <class T>
struct CubicSample {
  T alpha;     ///< α
  T alpha_d;   ///< α̇ [unit/s]
  T alpha_dd;  ///< α̈ [unit/s²]
};

/// Cubic law of paper 002 eq. 2, α = αi + 3Δ/D² τ² − 2Δ/D³ τ³ with Δ = αf − αi, D = tf − ti, and
/// its exact derivatives; constant (αi before ti, αf after tf) outside [ti, tf].
///
/// The paper writes t where τ = t − ti is meant: with t itself the law starts at αi only if ti = 0.
/// α̇ vanishes at both ends; α̈ = ±6Δ/D² at the ends and jumps to 0 outside (inherent to a cubic).
/// If tf ≤ ti the move degenerates to a step at ti.
template <class T>
CubicSample<T> cubic_law(const CubicLaw<T>& law, T t) {
  const T delta = law.alpha_f - law.alpha_i;
  const T dur = law.t_f - law.t_i;
  if (t < law.t_i) return {law.alpha_i, T(0), T(0)};
  if (t > law.t_f || !(dur > T(0))) return {law.alpha_f, T(0), T(0)};
  const T tau = t - law.t_i;  // paper 002 eq. 2 writes t; τ = t − ti is what makes α(ti) = αi
  const T a2 = T(3) * delta / (dur * dur);          // coefficient of τ²
  const T a3 = T(-2) * delta / (dur * dur * dur);   // coefficient of τ³
  return {law.alpha_i + (a2 + a3 * tau) * tau * tau,  //
          (T(2) * a2 + T(3) * a3 * tau) * tau,        //
          T(2) * a2 + T(6) * a3 * tau};
}

}  // namespace mechgen
