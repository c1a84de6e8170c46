// Scalar helpers for the emitted kernels: lossless constants in float and double, and the
// finiteness check that keeps NaN out of every output. No allocation, no I/O.
#pragma once

#include <cmath>
#include <type_traits>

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

}  // namespace mechgen
