// Fixed-size Newton iteration for the direct kinematics: no allocation, a hard iteration
// cap, a tolerance on the step in the unknowns' own units, and a stop as soon as the next step
// could no longer change the solution (no step spent only on confirming convergence).
#pragma once

#include "status.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace mechgen {

/// The iteration over n unknowns in the caller's storage: u ← u − Δ, where `step()` fills delta
/// from the current u and returns a Status. With d_k = max|Δ_k| (the k-th step), it stops after
/// applying Δ_k when
///  - d_k ≤ tolerance (the step rule), or
///  - k ≥ 1, d_k ≤ d_{k−1}/2 and 10 d_k³/d_{k−1}² ≤ min(tolerance, ε max|u|): Newton's quadratic
///    convergence predicts the next step d_{k+1} ≈ C d_k² with C ≈ d_k/d_{k−1}², and that
///    prediction, with a safety factor 10, is below the rounding of the unknowns (ε, the
///    scalar's machine epsilon, times their largest magnitude). The step that would follow
///    could not change u: this saves it, and the result is as accurate as under the step rule
///    alone (accurate to rounding for a quadratically convergent problem).
/// `contracted`, when given, is set to whether every step before convergence was at most half
/// the one before (d_k ≤ d_{k−1}/2 while d_k > tolerance): Newton's monotone convergence, which
/// the cold start uses to trust a solution found far from its start. The generator's checking
/// evaluator runs this same loop, so that both stop on the same rule.
template <typename T, typename Step>
inline Status newton_iterate(T* u, T* delta, std::size_t n, int max_iterations, T tolerance, Step&& step,
                             bool* contracted = nullptr) noexcept {
  if (contracted) *contracted = true;
  T previous = T(0);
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
    if (iteration > 0) {
      if (largest <= T(0.5) * previous) {
        // rounding ≤ tolerance: test against the tolerance first, so that the scale of the
        // unknowns is looked at only in the iteration that may stop (plain comparisons, no
        // std::fmax: without -ffinite-math-only that is a library call)
        const T predicted = T(10) * largest * largest * largest, previous_squared = previous * previous;
        if (predicted <= tolerance * previous_squared) {
          T scale = T(0);
          for (std::size_t i = 0; i < n; ++i) {
            const T magnitude = std::fabs(u[i]);
            if (magnitude > scale) scale = magnitude;
          }
          if (predicted <= std::numeric_limits<T>::epsilon() * scale * previous_squared) return Status::ok;
        }
      } else if (contracted) {
        *contracted = false;
      }
    }
    previous = largest;
  }
  return Status::not_converged;
}

/// Iterates u ← u − Δ(u) by newton_iterate's rule; `step(u, delta)` returns a Status.
/// On ok, u holds the solution (the last step applied); otherwise u is unspecified.
template <typename T, std::size_t N, typename Step>
inline Status newton_solve(std::array<T, N>& u, int max_iterations, T tolerance, Step&& step,
                           bool* contracted = nullptr) noexcept {
  std::array<T, N> delta{};
  return newton_iterate(
      u.data(), delta.data(), N, max_iterations, tolerance,
      [&]() noexcept { return step(static_cast<const std::array<T, N>&>(u), delta); }, contracted);
}

/// The direct kinematics from a cold start, kept in the home pose's assembly mode: the solution
/// reached from home by continuation in the actuated coordinates, without crossing det Γ_dep = 0.
/// `converge(q, u, contracted)` runs Newton in place from u for the actuated coordinates q (and
/// says whether it converged monotonically, newton_iterate), `det(q, u, d)` is det Γ_dep, and
/// `home_start(u)` gives the continuation its start at home_q (the model's guess there).
/// The mode is the sign of det Γ_dep at the model's declared home pose (home_q, home_u) with the
/// caller's parameters: constants, so that a compiler folds what does not depend on them.
///  1. Newton from u (the model's guess). A solution reached with every step at most half the
///     one before and with det Γ_dep of home's sign is returned at once: the fast path, no
///     extra work beyond the two determinants.
///  2. Otherwise, continuation from home: the actuated coordinates go from `home_q` to `q` along
///     the straight line, q(t) = home_q + t (q − home_q), starting at home_start's solution and a
///     step of t of 1/2. Newton runs at each q(t) from the last accepted solution; the step is
///     accepted when that Newton converges monotonically and det Γ_dep keeps home's sign, and the
///     next step is then twice as long; a rejected step is halved. Below a step of 2⁻¹⁰, or after
///     64 Newton solves, the continuation gives up: with Newton's status when it failed,
///     Status::wrong_assembly when the sign changed, Status::not_converged otherwise.
///  3. When step 1 had converged in home's sign too but to another solution than the
///     continuation's (farther than 100 × tolerance apart), the actuated coordinates have two
///     solutions of home's sign within reach and the kernel cannot tell which is meant:
///     Status::wrong_assembly.
/// Status::non_finite from step 1 (a NaN or infinite input) is returned as it is.
/// u holds the solution on ok.
template <typename T, std::size_t N, std::size_t M, typename Converge, typename Determinant, typename HomeStart>
inline Status solve_in_home_assembly(const std::array<T, N>& q, const std::array<T, N>& home_q,
                                     const std::array<T, M>& home_u, std::array<T, M>& u, T tolerance,
                                     Converge&& converge, Determinant&& det, HomeStart&& home_start) noexcept {
  // Newton first, then both determinants: the two are independent, so that the processor
  // overlaps their evaluation.
  bool contracted = true;
  const Status direct_status = converge(q, u, contracted);
  T home_det = T(0);
  Status status = det(home_q, home_u, home_det);
  if (status != Status::ok) return status;
  if (home_det == T(0)) return direct_status;  // home itself is singular: no mode to keep
  auto same_mode = [&](const std::array<T, N>& at, const std::array<T, M>& v) noexcept -> Status {
    T d = T(0);
    const Status s = det(at, v, d);
    if (s != Status::ok) return s;
    return (d > T(0)) == (home_det > T(0)) && d != T(0) ? Status::ok : Status::wrong_assembly;
  };
  status = direct_status;
  if (status == Status::ok) status = same_mode(q, u);
  if ((status == Status::ok && contracted) || status == Status::non_finite) return status;
  const bool direct_in_mode = status == Status::ok;
  const std::array<T, M> direct = u;
  // 2. the continuation from home
  constexpr int max_solves = 64;
  const T min_step = T(1) / T(1024);
  std::array<T, M> accepted{}, trial{};
  status = home_start(accepted);
  if (status != Status::ok) return status;
  std::array<T, N> along{};
  T t = T(0), step = T(0.5);
  Status failure = Status::not_converged;
  int solves = 0;
  while (t < T(1)) {
    if (step < min_step || solves == max_solves) return failure;
    const T next = t + step >= T(1) ? T(1) : t + step;
    for (std::size_t i = 0; i < N; ++i) along[i] = next == T(1) ? q[i] : home_q[i] + next * (q[i] - home_q[i]);
    trial = accepted;
    ++solves;
    Status s = converge(along, trial, contracted);
    if (s == Status::ok) s = same_mode(along, trial);
    if (s == Status::ok && contracted) {
      accepted = trial;
      t = next;
      step = step + step;
    } else {
      failure = s == Status::ok ? Status::not_converged : s;
      step = step / T(2);
    }
  }
  // 3. two solutions of home's sign: no way to tell which is meant
  if (direct_in_mode)
    for (std::size_t i = 0; i < M; ++i)
      if (!(std::fabs(direct[i] - accepted[i]) <= T(100) * tolerance)) return Status::wrong_assembly;
  u = accepted;
  return Status::ok;
}

}  // namespace mechgen
