// Fixed-size Newton iteration for the direct kinematics: no allocation, a hard iteration
// cap, and a tolerance on the step in the unknowns' own units.
#pragma once

#include "status.hpp"

#include <array>
#include <cmath>
#include <cstddef>

namespace mechgen {

/// The iteration over n unknowns in the caller's storage: u ← u − Δ until max|Δ| ≤ tolerance,
/// where `step()` fills delta from the current u and returns a Status. The generator's
/// checking evaluator runs this same loop, so that both stop on the same rule.
template <typename T, typename Step>
inline Status newton_iterate(T* u, T* delta, std::size_t n, int max_iterations, T tolerance, Step&& step) noexcept {
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    for (std::size_t i = 0; i < n; ++i) delta[i] = T(0);
    const Status status = step();
    if (status != Status::ok) return status;
    T largest = T(0);
    for (std::size_t i = 0; i < n; ++i) {
      u[i] -= delta[i];
      const T size = std::fabs(delta[i]);
      if (!(size <= largest)) largest = size;  // also catches NaN
    }
    if (largest <= tolerance) return Status::ok;
    if (!std::isfinite(largest)) return Status::non_finite;
  }
  return Status::not_converged;
}

/// Iterates u ← u − Δ(u) until max|Δ| ≤ tolerance; `step(u, delta)` returns a Status.
/// On ok, u holds the solution (the last step applied); otherwise u is unspecified.
template <typename T, std::size_t N, typename Step>
inline Status newton_solve(std::array<T, N>& u, int max_iterations, T tolerance, Step&& step) noexcept {
  std::array<T, N> delta{};
  return newton_iterate(u.data(), delta.data(), N, max_iterations, tolerance,
                        [&]() noexcept { return step(static_cast<const std::array<T, N>&>(u), delta); });
}

/// The direct kinematics from a cold start, kept in the home pose's assembly mode (the sign of
/// det Γ_dep). `converge(q, u)` runs Newton in place from u for the actuated coordinates q,
/// `det(q, u)` is det Γ_dep. First Newton from u (the model's guess); if it fails or lands where
/// det Γ_dep's sign is not home's, by continuation from home: the actuated coordinates move from
/// `home_q` to `q` in `steps` equal steps, Newton at each from the previous solution (u restarts
/// at `home_u`). Status::wrong_assembly when the end is still of the other sign; u holds the
/// solution on ok.
template <typename T, std::size_t N, std::size_t M, typename Converge, typename Determinant>
inline Status solve_in_home_assembly(const std::array<T, N>& q, const std::array<T, N>& home_q,
                                     const std::array<T, M>& home_u, std::array<T, M>& u, int steps,
                                     Converge&& converge, Determinant&& det) noexcept {
  T home_det = T(0);
  Status status = det(home_q, home_u, home_det);
  if (status != Status::ok) return status;
  if (home_det == T(0)) return converge(q, u);  // home itself is singular: no mode to keep
  auto same_mode = [&](const std::array<T, N>& at) noexcept -> Status {
    T d = T(0);
    const Status s = det(at, u, d);
    if (s != Status::ok) return s;
    return (d > T(0)) == (home_det > T(0)) && d != T(0) ? Status::ok : Status::wrong_assembly;
  };
  status = converge(q, u);
  if (status == Status::ok) status = same_mode(q);
  if (status == Status::ok || status == Status::non_finite) return status;
  u = home_u;
  std::array<T, N> along{};
  for (int k = 1; k <= steps; ++k) {
    const T s = T(k) / T(steps);
    for (std::size_t i = 0; i < N; ++i) along[i] = k == steps ? q[i] : home_q[i] + s * (q[i] - home_q[i]);
    status = converge(along, u);
    if (status != Status::ok) return status;
  }
  return same_mode(q);
}

}  // namespace mechgen
