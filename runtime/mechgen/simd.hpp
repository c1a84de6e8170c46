// A SIMD scalar type for the batch kernels: mechgen::lanes<T, N> holds N states' values of one
// temporary, and the same emitted straight-line kernel template, instantiated on it, computes N
// states at once (docs/architecture.md, "Batch kernels"). Its conditions are masks (one bit per
// lane), its status one Status per lane, and store_if_ok writes only the lanes that are ok, so a
// failed state's outputs stay untouched.
//
// Bit for bit with the scalar kernel: +, -, *, / and sqrt are IEEE operations, exact per lane in
// the vector unit as in the scalar one; the functions of the table (sin, atan2, pow, ...) are the
// std:: scalar functions applied lane by lane. (Contraction of a*b+c into an FMA is the
// compiler's choice, per expression: a build that enables FMA instructions compiles the batch
// code with -ffp-contract=off, bench/CMakeLists.txt.)
//
// Included only by batch code (the C ABI's _batch_ functions, tests, benchmarks), never by a
// kernel header, and BEFORE the kernel headers: the kernels call ::mechgen::finite, either, ...
// qualified, and a qualified call in a template sees only the overloads declared before it.
// (Included after them, an instantiation on lanes does not compile: a mask converts to no bool.)
// Needs GCC's <experimental/simd> (GCC 11 or later, C++17). The batch driver (run_batch) and its
// rows-to-lanes transposition are in batch.hpp, included at the end.
#pragma once

#include "scalar.hpp"
#include "status.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <experimental/simd>
#include <type_traits>
#include <utility>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace mechgen {

namespace stdx = std::experimental;

template <typename T, std::size_t N>
struct lanes;

/// One condition per lane: what the comparisons of lanes<T, N> return.
template <typename T, std::size_t N>
struct lane_mask {
  using simd_mask_type = typename stdx::simd<T, stdx::simd_abi::deduce_t<T, N>>::mask_type;
  simd_mask_type m;

  lane_mask() noexcept : m(false) {}
  /// Broadcast: `condition<T> outside = false;` starts every lane clear.
  lane_mask(bool b) noexcept : m(b) {}  // NOLINT: implicit on purpose, as bool's
  explicit lane_mask(const simd_mask_type& mask) noexcept : m(mask) {}

  bool operator[](std::size_t i) const noexcept { return m[i]; }

  friend lane_mask operator!(const lane_mask& a) noexcept { return lane_mask(!a.m); }
  friend lane_mask operator|(const lane_mask& a, const lane_mask& b) noexcept { return lane_mask(a.m | b.m); }
  friend lane_mask operator&(const lane_mask& a, const lane_mask& b) noexcept { return lane_mask(a.m & b.m); }
  // a domain condition such as `x >= T(-1) && x <= T(1)` (asin, acos): both sides are
  // comparisons, evaluated regardless, as for bools without side effects
  friend lane_mask operator&&(const lane_mask& a, const lane_mask& b) noexcept { return lane_mask(a.m & b.m); }
  friend lane_mask operator||(const lane_mask& a, const lane_mask& b) noexcept { return lane_mask(a.m | b.m); }
};

/// N values of T, one per state, with T's arithmetic lane by lane.
template <typename T, std::size_t N>
struct lanes {
  static_assert(std::is_floating_point_v<T>, "lanes of float or double");
  using value_type = T;
  using simd_type = stdx::simd<T, stdx::simd_abi::deduce_t<T, N>>;
  using mask_type = lane_mask<T, N>;
  static constexpr std::size_t size = N;

  simd_type v;

  lanes() noexcept : v(T(0)) {}
  /// Broadcast of a number: `T(0.5)`, `T(3)`; for float lanes a double is rounded to float once.
  template <typename U, typename = std::enable_if_t<std::is_arithmetic_v<U>>>
  lanes(U x) noexcept : v(static_cast<T>(x)) {}  // NOLINT: implicit, as a scalar T's
  explicit lanes(const simd_type& s) noexcept : v(s) {}

  T operator[](std::size_t i) const noexcept { return v[i]; }
  void set(std::size_t i, T x) noexcept { v[i] = x; }

  friend lanes operator+(const lanes& a, const lanes& b) noexcept { return lanes(a.v + b.v); }
  friend lanes operator-(const lanes& a, const lanes& b) noexcept { return lanes(a.v - b.v); }
  friend lanes operator*(const lanes& a, const lanes& b) noexcept { return lanes(a.v * b.v); }
  friend lanes operator/(const lanes& a, const lanes& b) noexcept { return lanes(a.v / b.v); }
  friend lanes operator-(const lanes& a) noexcept { return lanes(-a.v); }
  friend lanes operator+(const lanes& a) noexcept { return a; }
  lanes& operator+=(const lanes& b) noexcept { return *this = *this + b; }
  lanes& operator-=(const lanes& b) noexcept { return *this = *this - b; }
  lanes& operator*=(const lanes& b) noexcept { return *this = *this * b; }
  lanes& operator/=(const lanes& b) noexcept { return *this = *this / b; }

  friend mask_type operator<(const lanes& a, const lanes& b) noexcept { return mask_type(a.v < b.v); }
  friend mask_type operator<=(const lanes& a, const lanes& b) noexcept { return mask_type(a.v <= b.v); }
  friend mask_type operator>(const lanes& a, const lanes& b) noexcept { return mask_type(a.v > b.v); }
  friend mask_type operator>=(const lanes& a, const lanes& b) noexcept { return mask_type(a.v >= b.v); }
  friend mask_type operator==(const lanes& a, const lanes& b) noexcept { return mask_type(a.v == b.v); }
  friend mask_type operator!=(const lanes& a, const lanes& b) noexcept { return mask_type(a.v != b.v); }
};

/// The machine's own width: 2 double / 4 float lanes with SSE2 (x86-64's baseline), 4 / 8 with
/// AVX2 (-march=x86-64-v3).
template <typename T>
using native_lanes = lanes<T, stdx::native_simd<T>::size()>;

template <typename T, std::size_t N>
struct value_type_of<lanes<T, N>> {
  using type = T;
};

template <typename T, std::size_t N>
struct condition_of<lanes<T, N>> {
  using type = lane_mask<T, N>;
};

/// One status per lane: what a kernel instantiated on lanes<T, N> returns.
template <std::size_t N>
struct lane_status {
  std::array<Status, N> lane;

  lane_status() noexcept { lane.fill(Status::ok); }
  /// Broadcast: status_ok<lanes<T, N>>() is ok in every lane.
  lane_status(Status s) noexcept { lane.fill(s); }  // NOLINT: implicit, as Status's

  Status operator[](std::size_t i) const noexcept { return lane[i]; }
};

template <typename T, std::size_t N>
struct status_of_type<lanes<T, N>> {
  using type = lane_status<N>;
};

// -- the math of the emitted kernels (found by argument-dependent lookup: the kernels call
// them unqualified after `using std::sqrt;` ...) --

/// Vectorised: IEEE square root, correctly rounded in every lane as the scalar one.
template <typename T, std::size_t N>
inline lanes<T, N> sqrt(const lanes<T, N>& x) noexcept {
#if defined(__AVX512F__)
  // A whole AVX-512 register: the masked root with every lane selected, the same instruction.
  // (GCC 12's _mm512_sqrt_pd, which stdx::sqrt calls, passes _mm512_undefined_pd() as the
  // unused source, and -Wuninitialized reports it wherever it is inlined: GCC bug 105593.)
  // (lanes of 8 double or 16 float are one register when AVX-512F is enabled)
  if constexpr (std::is_same_v<T, double> && N == 8) {
    const __m512d r = static_cast<__m512d>(x.v);
    return lanes<T, N>(typename lanes<T, N>::simd_type(_mm512_mask_sqrt_pd(r, static_cast<__mmask8>(0xFF), r)));
  } else if constexpr (std::is_same_v<T, float> && N == 16) {
    const __m512 r = static_cast<__m512>(x.v);
    return lanes<T, N>(typename lanes<T, N>::simd_type(_mm512_mask_sqrt_ps(r, static_cast<__mmask16>(0xFFFF), r)));
  }
#endif
  return lanes<T, N>(stdx::sqrt(x.v));
}

/// Exact: clears the sign bit of every lane.
template <typename T, std::size_t N>
inline lanes<T, N> fabs(const lanes<T, N>& x) noexcept {
  return lanes<T, N>(stdx::abs(x.v));
}

namespace detail {

template <typename T, std::size_t N, typename F>
inline lanes<T, N> per_lane(const lanes<T, N>& x, F f) noexcept {
  lanes<T, N> r;
  for (std::size_t i = 0; i < N; ++i) r.set(i, f(x[i]));
  return r;
}

template <typename T, std::size_t N, typename F>
inline lanes<T, N> per_lane(const lanes<T, N>& x, const lanes<T, N>& y, F f) noexcept {
  lanes<T, N> r;
  for (std::size_t i = 0; i < N; ++i) r.set(i, f(x[i], y[i]));
  return r;
}

}  // namespace detail

// The table's other functions lane by lane with the scalar std:: function: bit for bit the
// scalar kernel's (a vector libm would round differently).
#define MECHGEN_SIMD_PER_LANE_1(f)                                                             \
  template <typename T, std::size_t N>                                                         \
  inline lanes<T, N> f(const lanes<T, N>& x) noexcept {                                        \
    return detail::per_lane(x, [](T a) noexcept { return static_cast<T>(std::f(a)); });        \
  }
#define MECHGEN_SIMD_PER_LANE_2(f)                                                             \
  template <typename T, std::size_t N>                                                         \
  inline lanes<T, N> f(const lanes<T, N>& x, const lanes<T, N>& y) noexcept {                  \
    return detail::per_lane(x, y, [](T a, T b) noexcept { return static_cast<T>(std::f(a, b)); }); \
  }
MECHGEN_SIMD_PER_LANE_1(sin)
MECHGEN_SIMD_PER_LANE_1(cos)
MECHGEN_SIMD_PER_LANE_1(tan)
MECHGEN_SIMD_PER_LANE_1(asin)
MECHGEN_SIMD_PER_LANE_1(acos)
MECHGEN_SIMD_PER_LANE_1(atan)
MECHGEN_SIMD_PER_LANE_1(exp)
MECHGEN_SIMD_PER_LANE_1(log)
MECHGEN_SIMD_PER_LANE_2(atan2)
MECHGEN_SIMD_PER_LANE_2(pow)
#undef MECHGEN_SIMD_PER_LANE_1
#undef MECHGEN_SIMD_PER_LANE_2

// -- the status helpers of scalar.hpp, per lane --

template <typename T, std::size_t N>
inline lane_mask<T, N> either(const lane_mask<T, N>& a, const lane_mask<T, N>& b) noexcept {
  return a | b;
}

template <typename T, std::size_t N>
inline lane_mask<T, N> but_not(const lane_mask<T, N>& a, const lane_mask<T, N>& b) noexcept {
  return a & !b;
}

/// In any lane.
template <typename T, std::size_t N>
inline bool any(const lane_mask<T, N>& c) noexcept {
  return stdx::any_of(c.m);
}

/// In every lane.
template <typename T, std::size_t N>
inline bool all(const lane_mask<T, N>& c) noexcept {
  return stdx::all_of(c.m);
}

/// Per lane: every argument is finite there.
template <typename T, std::size_t N, typename... Rest>
inline lane_mask<T, N> finite(const lanes<T, N>& first, const Rest&... rest) noexcept {
  return lane_mask<T, N>((stdx::isfinite(first.v) & ... & stdx::isfinite(rest.v)));
}

/// Per lane, the scalar test (scalar.hpp): value² ≤ ε · scale, false on NaN.
template <typename T, std::size_t N>
inline lane_mask<T, N> ill_conditioned(const lanes<T, N>& value, const lanes<T, N>& scale) noexcept {
  return value * value <= lanes<T, N>(std::numeric_limits<T>::epsilon()) * scale;
}

/// Per lane, the scalar decision: outside_workspace, then singular, then non_finite, else ok.
template <typename T, std::size_t N>
inline lane_status<N> decide(const lane_mask<T, N>& outside, const lane_mask<T, N>& singular,
                             const lane_mask<T, N>& results_finite) noexcept {
  lane_status<N> s;
  for (std::size_t i = 0; i < N; ++i)
    s.lane[i] = outside[i]             ? Status::outside_workspace
                : singular[i]          ? Status::singular
                : !results_finite[i]   ? Status::non_finite
                                       : Status::ok;
  return s;
}

/// The same for a kernel without domain or divisor checks: per lane ok, or non_finite.
template <typename T, std::size_t N>
inline lane_status<N> decide(const lane_mask<T, N>& results_finite) noexcept {
  lane_status<N> s;
  for (std::size_t i = 0; i < N; ++i) s.lane[i] = results_finite[i] ? Status::ok : Status::non_finite;
  return s;
}

/// The lanes of `value` whose status is ok into `out`; the others keep their value.
template <typename T, std::size_t N>
inline void store_if_ok(const lane_status<N>& status, lanes<T, N>& out, const lanes<T, N>& value) noexcept {
  for (std::size_t i = 0; i < N; ++i)
    if (status[i] == Status::ok) out.set(i, value[i]);
}

/// Lane i of the status, for a caller that does not know whether it holds lanes.
template <std::size_t N>
inline Status lane_of(const lane_status<N>& s, std::size_t i) noexcept {
  return s[i];
}

}  // namespace mechgen

// rows to lanes and back, and run_batch
#include "batch.hpp"
