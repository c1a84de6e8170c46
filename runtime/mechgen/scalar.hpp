// Scalar helpers for the emitted kernels: lossless constants in float and double, and the
// status conditions a kernel accumulates while it computes and decides on once, at its end
// (compute, then decide: docs/architecture.md, "How a kernel decides its status"). No
// allocation, no I/O.
//
// A kernel never tests a condition with `||` or `&&` on bools: it goes through either(),
// but_not(), finite() and decide() below, and holds its conditions as condition<T>. For float
// and double these are plain bools combined without short-circuit (so without branches); a
// SIMD scalar type supplies its own condition<T> (its comparison mask) and overloads of these
// helpers, and the same emitted code then keeps one condition per lane.
#pragma once

#include "compiler.hpp"
#include "status.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mechgen {

/// The number type of a scalar T: T itself for float and double; a SIMD scalar type
/// (mechgen/simd.hpp) names the type of its lanes.
template <typename T>
struct value_type_of {
  using type = T;
};

/// A constant printed twice, correctly rounded for double and for float, so that a float
/// kernel never converts a double at run time (and never rounds twice).
template <typename T>
constexpr T constant(double as_double, float as_float) noexcept {
  if constexpr (std::is_same_v<typename value_type_of<T>::type, float>) {
    (void)as_double;
    return as_float;
  } else {
    (void)as_float;
    return static_cast<T>(as_double);
  }
}

/// The kernels' square root (they call sqrt unqualified after `using ::mechgen::sqrt;`; a SIMD
/// scalar type's is in simd.hpp): the IEEE operation, correctly rounded, NaN for a negative
/// argument, and errno untouched. A kernel computes straight through and decides its status at
/// the end, so a pose outside the workspace does pass a negative argument; <cmath>'s sqrt would
/// then set errno (EDOM), a side effect no kernel may have, unless the build says
/// -fno-math-errno (GCC then defines __NO_MATH_ERRNO__, and its sqrt is the instruction already).
/// Otherwise: SSE2's sqrtsd / sqrtss on x86-64 (GCC and Clang), the FPU's VSQRT.F32 on a
/// Cortex-M4F and other ARM cores with single-precision VFP; elsewhere (double without a double
/// FPU, another compiler) <cmath>'s.
inline double sqrt(double x) noexcept {
#if defined(__SSE2__) && !defined(__NO_MATH_ERRNO__) && defined(__GNUC__)
  // in place, in the register x is in: no dependency on another register's upper lanes, and
  // none of the moves _mm_set_sd would add (the same operand twice reads alike in both asm
  // dialects); the VEX form where the build is AVX, so that no SSE/AVX transition is paid
#if defined(__AVX__)
  __asm__("vsqrtsd %0, %0, %0" : "+x"(x));
#else
  __asm__("sqrtsd %0, %0" : "+x"(x));
#endif
  return x;
#else
  return std::sqrt(x);
#endif
}

inline float sqrt(float x) noexcept {
#if defined(__SSE2__) && !defined(__NO_MATH_ERRNO__) && defined(__GNUC__)
#if defined(__AVX__)
  __asm__("vsqrtss %0, %0, %0" : "+x"(x));
#else
  __asm__("sqrtss %0, %0" : "+x"(x));
#endif
  return x;
#elif defined(__GNUC__) && defined(__ARM_FP) && (__ARM_FP & 4) && !defined(__NO_MATH_ERRNO__)
  float root;
  __asm__("vsqrt.f32 %0, %1" : "=t"(root) : "t"(x));
  return root;
#else
  return std::sqrt(x);
#endif
}

/// Two square roots of a kernel that neither depends on the other.
template <typename T>
struct root_pair {
  T first, second;
};

/// The roots of a and b, as sqrt(a) and sqrt(b) (the same bits). On x86-64 one SSE2 sqrtpd /
/// sqrtps for both: the square-root unit takes a pair of lanes in the time of one, and a
/// kernel's independent roots (the delta's three legs) are what bounds its throughput.
/// Elsewhere, and for a SIMD scalar type, two roots.
template <typename T>
inline root_pair<T> sqrt_pair(const T& a, const T& b) noexcept {
  return {sqrt(a), sqrt(b)};
}

#if defined(__SSE2__)
inline root_pair<double> sqrt_pair(double a, double b) noexcept {
  const __m128d roots = _mm_sqrt_pd(_mm_set_pd(b, a));
  return {_mm_cvtsd_f64(roots), _mm_cvtsd_f64(_mm_unpackhi_pd(roots, roots))};
}

inline root_pair<float> sqrt_pair(float a, float b) noexcept {
  // a and b side by side by one unpack of their broadcasts (_mm_set_ps would zero the upper lanes
  // through the integer unit)
  const __m128 roots = _mm_sqrt_ps(_mm_unpacklo_ps(_mm_set1_ps(a), _mm_set1_ps(b)));
  return {_mm_cvtss_f32(roots), _mm_cvtss_f32(_mm_shuffle_ps(roots, roots, 1))};
}
#endif

/// The type of a status condition for the scalar T: what T's comparisons return.
template <typename T>
struct condition_of {
  using type = bool;
};
template <typename T>
using condition = typename condition_of<T>::type;

/// a or b, both evaluated (no branch).
constexpr bool either(bool a, bool b) noexcept { return a | b; }

/// a and not b, both evaluated (no branch): a domain failure that counts only where no earlier
/// divisor was singular (its argument may be the inf or NaN of that division).
constexpr bool but_not(bool a, bool b) noexcept { return a & !b; }

/// Whether the condition holds (for a SIMD mask: in any lane).
constexpr bool any(bool c) noexcept { return c; }

/// Whether the condition holds in every lane (for float and double: whether it holds).
constexpr bool all(bool c) noexcept { return c; }

/// True when every argument is finite (neither infinite nor NaN), with one comparison: x − x
/// is +0 for a finite x and NaN for an infinite or NaN one, and a sum of those is 0 only when
/// every term is (summed pairwise, so that the chain stays short).
template <typename T>
MECHGEN_ALWAYS_INLINE T nan_unless_finite(T x) noexcept {
  return x - x;
}
template <typename T, typename... Ts>
MECHGEN_ALWAYS_INLINE T nan_unless_finite(T x, T y, Ts... rest) noexcept {
  if constexpr (sizeof...(rest) == 0) {
    return (x - x) + (y - y);
  } else {
    return ((x - x) + (y - y)) + nan_unless_finite(rest...);
  }
}
template <typename T, typename... Ts>
MECHGEN_ALWAYS_INLINE auto finite(T x, Ts... rest) noexcept {
  return nan_unless_finite(x, rest...) == T(0);
}

/// The conditioning threshold of every divisor that is a Jacobian's determinant or pivot: the
/// kernel returns `singular` where the scale-free ratio r = |value| / √scale (Hadamard's ratio
/// |det A| / ∏ ‖row_i‖, or a diagonal pivot over its row's norm) is at most √ε, ε the machine
/// epsilon of T (√ε = 1.5e-8 in double, 3.5e-4 in float). Above it the row-equilibrated
/// matrix has a condition number κ ≤ n^(n/2) / r, so the solution keeps about half of T's
/// digits (κ ε ≤ n^(n/2) √ε); below it the amplification 1/r exceeds what T can resolve
/// (docs/architecture.md). Tested as value² ≤ ε · scale, without a root; false on NaN (a NaN
/// reaches the outputs and is `non_finite`, or was caused by an earlier condition).
template <typename T>
inline bool ill_conditioned(T value, T scale) noexcept {
  return value * value <= std::numeric_limits<T>::epsilon() * scale;
}

/// What a kernel returns for the scalar T: a Status (a SIMD scalar supplies one per lane).
template <typename T>
struct status_of_type {
  using type = Status;
};
template <typename T>
using status_of = typename status_of_type<T>::type;

/// Status::ok (for a SIMD scalar: in every lane).
template <typename T>
constexpr status_of<T> status_ok() noexcept {
  return Status::ok;
}

/// The kernel's status from its accumulated conditions: ok on the hot path (one branch, taken
/// almost always); otherwise, in priority order, outside_workspace, singular, non_finite.
template <typename C>
inline Status decide(C outside, C singular, C results_finite) noexcept {
  if (MECHGEN_LIKELY(!any(either(either(outside, singular), !results_finite)))) return Status::ok;
  if (any(outside)) return Status::outside_workspace;
  if (any(singular)) return Status::singular;
  return Status::non_finite;
}

/// The same for a kernel without domain or divisor checks: ok, or non_finite.
inline Status decide(bool results_finite) noexcept { return results_finite ? Status::ok : Status::non_finite; }

/// target = value where the status is ok (the cold path's write; a SIMD scalar writes the ok
/// lanes and leaves the others untouched).
template <typename T>
inline void store_if_ok(Status status, T& target, const T& value) noexcept {
  if (status == Status::ok) target = value;
}

}  // namespace mechgen
