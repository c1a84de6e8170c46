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

}  // namespace mechgen
