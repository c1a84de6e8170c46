// Scalar helpers for the emitted kernels: lossless constants in float and double, the
// finiteness check that keeps NaN out of every output, and the status of a failed check. No
// allocation, no I/O.
#pragma once

#include "status.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

// Off the hot path: the compiler places it out of line and predicts its call as not taken.
#if defined(__GNUC__)
#define MECHGEN_COLD __attribute__((cold, noinline))
#else
#define MECHGEN_COLD
#endif

namespace mechgen {

/// A constant printed twice, correctly rounded for double and for float, so that a float
/// kernel never converts a double at run time (and never rounds twice).
template <typename T>
constexpr T constant(double as_double, float as_float) noexcept {
  if constexpr (std::is_same_v<T, float>) {
    (void)as_double;
    return as_float;
  } else {
    (void)as_float;
    return static_cast<T>(as_double);
  }
}

/// True when every argument is finite (neither infinite nor NaN).
template <typename... Ts>
inline bool finite(Ts... values) noexcept {
  return (std::isfinite(values) && ...);
}

/// The status a kernel returns when one of its checks fails: non_finite when an input is not
/// finite (a NaN or an infinity fails the checks downstream of it without meaning a workspace
/// limit or a singularity), otherwise the failed check's own status. Decided here, after the
/// check, so that the hot path pays nothing for it.
template <typename T, std::size_t N>
MECHGEN_COLD Status failed_check(Status check, const std::array<T, N>& in) noexcept {
  for (const T& value : in)
    if (!std::isfinite(value)) return Status::non_finite;
  return check;
}

/// The same, for kernels that also take parameters (Params<T>::all_finite).
template <typename T, std::size_t N, typename Parameters>
MECHGEN_COLD Status failed_check(Status check, const std::array<T, N>& in, const Parameters& p) noexcept {
  if (!p.all_finite()) return Status::non_finite;
  return failed_check(check, in);
}

}  // namespace mechgen
