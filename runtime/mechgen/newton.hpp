// Fixed-size Newton iteration for the direct kinematics: no allocation, a hard iteration
// cap, and a tolerance on the step in the unknowns' own units.
#pragma once

#include "status.hpp"

#include <array>
#include <cmath>

namespace mechgen {

/// Iterates u ← u − Δ(u) until max|Δ| ≤ tolerance; `step(u, delta)` returns a Status.
/// On ok, u holds the solution (the last step applied); otherwise u is unspecified.
template <typename T, std::size_t N, typename Step>
inline Status newton_solve(std::array<T, N>& u, int max_iterations, T tolerance, Step&& step) noexcept {
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    std::array<T, N> delta{};
    const Status status = step(u, delta);
    if (status != Status::ok) return status;
    T largest = T(0);
    for (std::size_t i = 0; i < N; ++i) {
      u[i] -= delta[i];
      const T size = std::fabs(delta[i]);
      if (!(size <= largest)) largest = size;  // also catches NaN
    }
    if (largest <= tolerance) return Status::ok;
    if (!std::isfinite(largest)) return Status::non_finite;
  }
  return Status::not_converged;
}

}  // namespace mechgen
