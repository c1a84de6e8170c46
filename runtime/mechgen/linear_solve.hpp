// Fixed-size Gaussian elimination with partial pivoting, for the linear systems the kernels
// do not invert symbolically (larger than 3×3), and the check of the pivots that the
// generator planned for them (generator/plan/sparse_elimination.hpp): solve_linear is then the
// fallback. No allocation; the matrix is row-major.
#pragma once

#include "compiler.hpp"
#include "status.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

/// Define as 1 (before including the kernels) to solve every linear system by solve_linear,
/// Gaussian elimination with partial pivoting, instead of the elimination the generator planned
/// for it: slower, the same results to rounding. The planned eliminations fall back to it anyway
/// where a pivot is too small; a test builds the CaPaMan kernels with it to cover that path.
#ifndef MECHGEN_GENERAL_SOLVE
#define MECHGEN_GENERAL_SOLVE 0
#endif

namespace mechgen {

/// Solves the n×n row-major system A x = b in place: `b` becomes x, `a` is overwritten.
/// Returns Status::singular when a pivot is exactly zero or when A's Hadamard ratio
/// |det A| / ∏ ‖row_i‖ (det A = ± the product of the pivots) is at most √ε, the threshold of
/// mechgen::ill_conditioned (scalar.hpp) that the kernels' own divisors use, and
/// Status::non_finite on inf or NaN. The generator's checking evaluator solves with it too.
template <typename T>
inline Status solve_linear_in_place(T* a, T* b, const std::size_t n) noexcept {
  // the squared ratio, accumulated as ∏ (pivot_k² / ‖row_k‖²) so that it neither overflows nor
  // underflows where the product of the pivots alone would
  T ratio = T(1);
  std::array<T, 64> row_norms{};  // the kernels' systems are far smaller
  if (n > row_norms.size()) return Status::non_finite;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) row_norms[i] += a[i * n + j] * a[i * n + j];
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t pivot = k;
    T largest = std::fabs(a[k * n + k]);
    for (std::size_t i = k + 1; i < n; ++i) {
      const T size = std::fabs(a[i * n + k]);
      if (size > largest) largest = size, pivot = i;
    }
    if (!std::isfinite(largest)) return Status::non_finite;
    if (largest == T(0)) return Status::singular;
    if (pivot != k) {
      for (std::size_t j = k; j < n; ++j) {
        const T t = a[k * n + j];
        a[k * n + j] = a[pivot * n + j];
        a[pivot * n + j] = t;
      }
      const T t = b[k];
      b[k] = b[pivot];
      b[pivot] = t;
    }
    ratio *= a[k * n + k] * a[k * n + k] / row_norms[k];  // (pivots and rows pair in any order)
    const T inverse = T(1) / a[k * n + k];
    for (std::size_t i = k + 1; i < n; ++i) {
      // The kernels' systems (Γ_dep, its transpose) are mostly structural zeros: a row with
      // nothing below the pivot needs no update, and skipping it changes no result.
      if (a[i * n + k] == T(0)) continue;
      const T factor = a[i * n + k] * inverse;
      for (std::size_t j = k + 1; j < n; ++j) a[i * n + j] -= factor * a[k * n + j];
      b[i] -= factor * b[k];
    }
    a[k * n + k] = inverse;  // kept for the back substitution
  }
  if (!(ratio > std::numeric_limits<T>::epsilon())) return Status::singular;
  for (std::size_t k = n; k-- > 0;) {
    T sum = b[k];
    for (std::size_t j = k + 1; j < n; ++j) sum -= a[k * n + j] * b[j];
    b[k] = sum * a[k * n + k];
  }
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(b[k])) return Status::non_finite;
  return Status::ok;
}

/// The same for a fixed size, as the kernels call it.
template <typename T, std::size_t N>
inline Status solve_linear(std::array<T, N * N>& a, std::array<T, N>& b) noexcept {
  return solve_linear_in_place(a.data(), b.data(), N);
}

/// How much larger than a planned pivot another entry of its column may be (threshold partial
/// pivoting, as sparse LU codes do it with a threshold of 1/10). The generator's planner and
/// its evaluator use the same constant.
inline constexpr int pivot_growth_limit = 10;

/// The run-time check of a pivot chosen at generation time: the pivot is not zero and no other
/// entry of its column is more than pivot_growth_limit times larger. When it fails, the kernel
/// solves by solve_linear.
template <typename T, typename... Others>
MECHGEN_ALWAYS_INLINE bool pivot_acceptable(T pivot, Others... others) noexcept {
  if constexpr (sizeof...(Others) == 0) {
    return pivot != T(0);
  } else {
    const T bound = T(pivot_growth_limit) * std::fabs(pivot);
    return pivot != T(0) && ((std::fabs(others) <= bound) && ...);
  }
}

/// Operation counts of solve_linear for size n (pivot comparisons and swaps not counted).
constexpr int solve_linear_multiplications(int n) {
  int m = 0;
  for (int k = 0; k < n; ++k) m += (n - k - 1) * (1 + (n - k - 1) + 1);
  return m + n * (n - 1) / 2 + n;
}
constexpr int solve_linear_additions(int n) {
  int a = 0;
  for (int k = 0; k < n; ++k) a += (n - k - 1) * ((n - k - 1) + 1);
  return a + n * (n - 1) / 2;
}

}  // namespace mechgen
