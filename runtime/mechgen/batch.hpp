// The batch driver of the C ABI's _batch_ functions (run_batch) and the transposition it moves
// rows with, rows to lanes and back (docs/architecture.md, "Batch kernels"). The lanes are
// simd.hpp's, which includes this file at its end: include either.
#pragma once

#include "simd.hpp"

#include <array>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>

namespace mechgen {
// -- rows to lanes and back: the batch driver's transposition --
//
// A group of W rows of N values, contiguous (row i's value j at i * N + j), is the W × N matrix
// whose columns are the N lanes<T, W> of the kernel. The generic way copies every value through
// a buffer in lane order and loads it as a vector: W * N scalar stores, then N vector loads that
// each wait for W stores the CPU cannot forward to one load (a store-forwarding stall; about the
// kernel's own cost on the AMD EPYC of bench/README.md). Where the lanes are a whole SSE or AVX
// register, rows_lanes<T, W> transposes in registers instead, by blocks of W columns: W rows of
// W values by unaligned vector loads (AVX: by 128-bit halves, load_rows), the W × W transpose by
// unpack and shuffle instructions, the columns out as lanes (and the reverse for the outputs).
// Pure data movement: the values keep their bits.

namespace detail {

/// The register transposition of W × W blocks, where it applies (`available`): the lanes are one
/// SSE2 register (2 double / 4 float) or one AVX register (4 / 8) and the build enables it.
template <typename T, std::size_t W, typename = void>
struct rows_lanes {
  static constexpr bool available = false;
};

#if defined(__SSE2__)
/// Lanes 0 .. k-1 of x to p (k < 2): the stores of a row that ends before the register does.
inline void store_first(double* p, __m128d x, std::size_t k) noexcept {
  if (k == 1) _mm_store_sd(p, x);
}
inline void store_first(float* p, __m128 x, std::size_t k) noexcept {
  if (k >= 2) _mm_storel_pi(reinterpret_cast<__m64*>(p), x);
  if (k == 1) _mm_store_ss(p, x);
  if (k == 3) _mm_store_ss(p + 2, _mm_movehl_ps(x, x));
}

template <>
struct rows_lanes<double, 2> {
  static constexpr bool available = true, halves = false;
  using reg = __m128d;
  static reg load(const double* p) noexcept { return _mm_loadu_pd(p); }
  /// Values 0 .. k-1 from p (k < 2), reading nothing beyond them (the last row of the batch).
  static reg load_first(const double* p, std::size_t) noexcept { return _mm_load_sd(p); }
  static void store(double* p, reg x) noexcept { _mm_storeu_pd(p, x); }
  static void store_first(double* p, reg x, std::size_t k) noexcept { detail::store_first(p, x, k); }
  static void transpose(reg* r) noexcept {
    const reg t0 = _mm_unpacklo_pd(r[0], r[1]), t1 = _mm_unpackhi_pd(r[0], r[1]);
    r[0] = t0;
    r[1] = t1;
  }
};

template <>
struct rows_lanes<float, 4> {
  static constexpr bool available = true, halves = false;
  using reg = __m128;
  static reg load(const float* p) noexcept { return _mm_loadu_ps(p); }
  static reg load_first(const float* p, std::size_t k) noexcept {
    if (k == 1) return _mm_load_ss(p);
    // (movq: 8 bytes without a double's alignment, which a float pointer does not have)
    const reg two = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
    return k == 2 ? two : _mm_movelh_ps(two, _mm_load_ss(p + 2));
  }
  static void store(float* p, reg x) noexcept { _mm_storeu_ps(p, x); }
  static void store_first(float* p, reg x, std::size_t k) noexcept { detail::store_first(p, x, k); }
  static void transpose(reg* r) noexcept { _MM_TRANSPOSE4_PS(r[0], r[1], r[2], r[3]); }
};
#endif

#if defined(__AVX__)
template <>
struct rows_lanes<double, 4> {
  static constexpr bool available = true, halves = true;
  using reg = __m256d;
  // by 128-bit halves (load_rows says why; whole-row loads and vperm2f128 were slower)
  using half = __m128d;
  static half load_half(const double* p, std::ptrdiff_t k) noexcept {
    return k >= 2 ? _mm_loadu_pd(p) : k == 1 ? _mm_load_sd(p) : _mm_setzero_pd();
  }
  static void store_half(double* p, half x, std::ptrdiff_t k) noexcept {
    if (k >= 2) _mm_storeu_pd(p, x);
    if (k == 1) _mm_store_sd(p, x);
  }
  static reg combine(half lo, half hi) noexcept { return _mm256_insertf128_pd(_mm256_castpd128_pd256(lo), hi, 1); }
  static half lo(reg x) noexcept { return _mm256_castpd256_pd128(x); }
  static half hi(reg x) noexcept { return _mm256_extractf128_pd(x, 1); }
  /// The 2 × 2 transposes within each 128-bit half of v[0], v[1].
  static void lane_transpose(reg* v) noexcept {
    const reg t0 = _mm256_unpacklo_pd(v[0], v[1]), t1 = _mm256_unpackhi_pd(v[0], v[1]);
    v[0] = t0;
    v[1] = t1;
  }
};

template <>
struct rows_lanes<float, 8> {
  static constexpr bool available = true, halves = true;
  using reg = __m256;
  using half = __m128;
  static half load_half(const float* p, std::ptrdiff_t k) noexcept {
    return k >= 4 ? _mm_loadu_ps(p) : k >= 1 ? rows_lanes<float, 4>::load_first(p, static_cast<std::size_t>(k)) : _mm_setzero_ps();
  }
  static void store_half(float* p, half x, std::ptrdiff_t k) noexcept {
    if (k >= 4) _mm_storeu_ps(p, x);
    else if (k >= 1) detail::store_first(p, x, static_cast<std::size_t>(k));
  }
  static reg combine(half lo, half hi) noexcept { return _mm256_insertf128_ps(_mm256_castps128_ps256(lo), hi, 1); }
  static half lo(reg x) noexcept { return _mm256_castps256_ps128(x); }
  static half hi(reg x) noexcept { return _mm256_extractf128_ps(x, 1); }
  /// The 4 × 4 transposes within each 128-bit half of v[0] .. v[3].
  static void lane_transpose(reg* v) noexcept {
    const reg t0 = _mm256_unpacklo_ps(v[0], v[1]), t1 = _mm256_unpacklo_ps(v[2], v[3]);
    const reg t2 = _mm256_unpackhi_ps(v[0], v[1]), t3 = _mm256_unpackhi_ps(v[2], v[3]);
    v[0] = _mm256_shuffle_ps(t0, t1, 0x44);
    v[1] = _mm256_shuffle_ps(t0, t1, 0xEE);
    v[2] = _mm256_shuffle_ps(t2, t3, 0x44);
    v[3] = _mm256_shuffle_ps(t2, t3, 0xEE);
  }
};
#endif

/// Whether lanes<T, W> can go to and from rows_lanes' register (the lanes are that register:
/// not a fixed_size simd made of several).
template <typename T, std::size_t W, typename = void>
struct register_lanes : std::false_type {};
template <typename T, std::size_t W>
struct register_lanes<T, W, std::enable_if_t<rows_lanes<T, W>::available>>
    : std::bool_constant<std::is_constructible_v<typename rows_lanes<T, W>::reg, typename lanes<T, W>::simd_type> &&
                         std::is_constructible_v<typename lanes<T, W>::simd_type, typename rows_lanes<T, W>::reg>> {};

/// Lanes that are one AVX-512 register (8 double / 16 float): moved as two groups of W/2 rows by
/// the AVX transposition above, the two halves joined into one register per lane vector (and
/// split again for the outputs), one insert or extract each.
template <typename T, std::size_t W, typename = void>
struct split_lanes : std::false_type {};
template <typename T>
struct wide_register;  // the register and its halves, with AVX-512F

#if defined(__AVX512F__)
// (The masked forms with every lane selected, the same instructions: GCC 12's unmasked insert,
// extract and 512-to-256 cast pass an undefined source that -Wuninitialized reports, as for
// sqrt above.)
template <>
struct wide_register<double> {
  static constexpr std::size_t width = 8;
  using reg = __m512d;
  using half = __m256d;
  static reg join(half lo, half hi) noexcept {
    const reg low = _mm512_castpd256_pd512(lo);
    return _mm512_mask_insertf64x4(low, static_cast<__mmask8>(0xFF), low, hi, 1);
  }
  static half lo(reg x) noexcept { return _mm512_mask_extractf64x4_pd(_mm256_setzero_pd(), static_cast<__mmask8>(0xF), x, 0); }
  static half hi(reg x) noexcept { return _mm512_mask_extractf64x4_pd(_mm256_setzero_pd(), static_cast<__mmask8>(0xF), x, 1); }
  static reg load(const double* p) noexcept { return _mm512_loadu_pd(p); }
  static void store(double* p, reg x) noexcept { _mm512_storeu_pd(p, x); }
  /// Lane i of a (index < 8) or b (index − 8): vpermt2pd.
  static reg pick(reg a, const long long* index, reg b) noexcept { return _mm512_permutex2var_pd(a, _mm512_load_si512(index), b); }
  /// picked, with the lanes of mask taken from a by index: vpermpd under a mask.
  static reg pick_into(reg picked, unsigned mask, reg a, const long long* index) noexcept {
    return _mm512_mask_permutexvar_pd(picked, static_cast<__mmask8>(mask), _mm512_load_si512(index), a);
  }
  static reg merge(reg picked, unsigned mask, reg x) noexcept { return _mm512_mask_mov_pd(picked, static_cast<__mmask8>(mask), x); }
};
template <>
struct wide_register<float> {
  static constexpr std::size_t width = 16;
  using reg = __m512;
  using half = __m256;
  // (by the double forms: the float ones, insertf32x8, need AVX-512DQ)
  static reg join(half lo, half hi) noexcept {
    return _mm512_castpd_ps(wide_register<double>::join(_mm256_castps_pd(lo), _mm256_castps_pd(hi)));
  }
  static half lo(reg x) noexcept { return _mm256_castpd_ps(wide_register<double>::lo(_mm512_castps_pd(x))); }
  static half hi(reg x) noexcept { return _mm256_castpd_ps(wide_register<double>::hi(_mm512_castps_pd(x))); }
  static reg load(const float* p) noexcept { return _mm512_loadu_ps(p); }
  static void store(float* p, reg x) noexcept { _mm512_storeu_ps(p, x); }
  static reg pick(reg a, const int* index, reg b) noexcept { return _mm512_permutex2var_ps(a, _mm512_load_si512(index), b); }
  static reg pick_into(reg picked, unsigned mask, reg a, const int* index) noexcept {
    return _mm512_mask_permutexvar_ps(picked, static_cast<__mmask16>(mask), _mm512_load_si512(index), a);
  }
  static reg merge(reg picked, unsigned mask, reg x) noexcept { return _mm512_mask_mov_ps(picked, static_cast<__mmask16>(mask), x); }
};
template <typename T, std::size_t W>
struct split_lanes<T, W, std::enable_if_t<W == wide_register<T>::width>>
    : std::bool_constant<register_lanes<T, W / 2>::value> {};
#endif

/// Rows of at most 4 values on AVX-512 lanes (the delta's kinematics: 3 in, 3 out): the group's
/// W·N values are N whole registers, one load or store each, and every lane vector is picked
/// from them by permutes (permute_rows), 2 per vector for N = 3 instead of the two AVX
/// transpositions' half-row loads, inserts and shuffles (AVX-512 float inverse kinematics on
/// the AMD EPYC: docs/performance.md). Wider rows keep the transpositions, whose cost per value
/// does not grow with N as the permutes' does.
template <typename T, std::size_t W, std::size_t N, typename = void>
struct permuted_rows : std::false_type {};
// (defined with AVX-512F below; called only where permuted_rows holds)
template <typename T, std::size_t W, std::size_t N>
void load_permuted(const T* p, std::array<lanes<T, W>, N>& x) noexcept;
template <typename T, std::size_t W, std::size_t N>
void store_permuted(const std::array<lanes<T, W>, N>& y, T* q) noexcept;

#if defined(__AVX512F__)
template <typename T, std::size_t W, std::size_t N>
struct permuted_rows<T, W, N, std::enable_if_t<W == wide_register<T>::width && (N <= 4)>>
    : std::bool_constant<std::is_constructible_v<typename wide_register<T>::reg, typename lanes<T, W>::simd_type> &&
                         std::is_constructible_v<typename lanes<T, W>::simd_type, typename wide_register<T>::reg>> {};

/// The permutes between N registers of rows and N lane vectors, either way: destination d's lane
/// i is source s's element at pos, where (rows to lanes) the flat value i·N + d sits in row
/// register s = flat / W at pos = flat % W, or (lanes to rows) row register d's value i, the flat
/// value d·W + i, is lane pos = flat / N of lane vector s = flat % N. The sources go by pairs,
/// 2k and 2k + 1, each pair one two-source permute (index pos, + W for the odd source) merged
/// where mask[d][k] has the lanes it supplies.
template <typename T, std::size_t N, bool ToLanes>
struct permute_plan {
  static constexpr std::size_t W = wide_register<T>::width;
  static constexpr std::size_t pairs = (N + 1) / 2;
  using index_type = std::conditional_t<sizeof(T) == 8, long long, int>;  // vpermt2pd / vpermt2ps elements
  struct table {
    alignas(64) index_type index[N][pairs][W];
    unsigned mask[N][pairs];
  };
  static constexpr table make() noexcept {
    table t{};
    for (std::size_t d = 0; d < N; ++d)
      for (std::size_t i = 0; i < W; ++i) {
        const std::size_t flat = ToLanes ? i * N + d : d * W + i;
        const std::size_t source = ToLanes ? flat / W : flat % N, pos = ToLanes ? flat % W : flat / N;
        t.index[d][source / 2][i] = static_cast<index_type>(pos + (source % 2) * W);
        t.mask[d][source / 2] |= 1u << i;
      }
    return t;
  }
  static constexpr table plan = make();
};

template <typename T, std::size_t N, bool ToLanes>
inline void permute_rows(const typename wide_register<T>::reg* from, typename wide_register<T>::reg* to) noexcept {
  using R = wide_register<T>;
  using P = permute_plan<T, N, ToLanes>;
  for (std::size_t d = 0; d < N; ++d) {
    // the first pair sets every lane (those of other pairs are overwritten below)
    typename R::reg picked = R::pick(from[0], P::plan.index[d][0], from[N > 1 ? 1 : 0]);
    for (std::size_t k = 1; k < P::pairs; ++k)
      picked = 2 * k + 1 < N ? R::merge(picked, P::plan.mask[d][k], R::pick(from[2 * k], P::plan.index[d][k], from[2 * k + 1]))
                             : R::pick_into(picked, P::plan.mask[d][k], from[2 * k], P::plan.index[d][k]);
    to[d] = picked;
  }
}

template <typename T, std::size_t W, std::size_t N>
inline void load_permuted(const T* p, std::array<lanes<T, W>, N>& x) noexcept {
  using R = wide_register<T>;
  typename R::reg rows[N], vectors[N];
  for (std::size_t s = 0; s < N; ++s) rows[s] = R::load(p + s * W);
  permute_rows<T, N, true>(rows, vectors);
  for (std::size_t j = 0; j < N; ++j) x[j].v = typename lanes<T, W>::simd_type(vectors[j]);
}

template <typename T, std::size_t W, std::size_t N>
inline void store_permuted(const std::array<lanes<T, W>, N>& y, T* q) noexcept {
  using R = wide_register<T>;
  typename R::reg vectors[N], rows[N];
  for (std::size_t j = 0; j < N; ++j) vectors[j] = static_cast<typename R::reg>(y[j].v);
  permute_rows<T, N, false>(vectors, rows);
  for (std::size_t s = 0; s < N; ++s) R::store(q + s * W, rows[s]);
}
#endif

/// The column blocks of a row of N values: [0, W), [W, 2W), ..., and when W does not divide N a
/// last one ending at N, [N − W, N), overlapping the one before (its shared columns are loaded
/// twice, or stored twice with the same values). N < W: the one block [0, W), of which N columns
/// are the row's (load_rows, store_rows say how they stay inside the group).
template <std::size_t W, std::size_t N>
constexpr std::size_t block_count = N < W ? 1 : (N + W - 1) / W;
template <std::size_t W, std::size_t N>
constexpr std::size_t block_start(std::size_t b) {
  return N < W ? 0 : (b + 1) * W <= N ? b * W : N - W;
}

/// Rows p[0 .. W*N) to the lanes x, per column block. By whole registers (SSE): W row loads and
/// one W × W transpose. By halves (AVX): register b·H + i (H = W/2 values a half) is row i's
/// half b below row i + H's (a 128-bit load and an insert from memory, which the CPU does
/// without the shuffle unit that the cross-half permutes of a whole-register transpose need),
/// then H × H transposes within the halves. With N < W, a row's load also takes the next rows'
/// first values (in the group, not used); a load that would pass the group's end takes only the
/// values before it.
template <typename T, std::size_t W, std::size_t N, std::size_t... B>
inline void load_rows(const T* p, std::array<lanes<T, W>, N>& x, std::index_sequence<B...>) noexcept {
  using R = rows_lanes<T, W>;
  constexpr std::ptrdiff_t end = static_cast<std::ptrdiff_t>(W * N);
  auto block = [&](std::size_t j0) {
    typename R::reg r[W];
    if constexpr (R::halves) {
      constexpr std::size_t H = W / 2;
      for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t i = 0; i < H; ++i) {
          const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(i * N + j0 + b * H), below = at + static_cast<std::ptrdiff_t>(H * N);
          // (a half beyond a short row's values is not needed: not loaded; nor is a pointer
          // past the group formed for a half that reads nothing)
          const bool none = N < W && b * H >= N;
          const std::ptrdiff_t k_at = none ? 0 : end - at, k_below = none ? 0 : end - below;
          r[b * H + i] = R::combine(R::load_half(k_at > 0 ? p + at : p, k_at), R::load_half(k_below > 0 ? p + below : p, k_below));
        }
      R::lane_transpose(r);
      R::lane_transpose(r + H);
    } else {
      for (std::size_t i = 0; i < W; ++i)
        r[i] = N >= W || i * N + W <= W * N ? R::load(p + i * N + j0) : R::load_first(p + i * N, N);
      R::transpose(r);
    }
    for (std::size_t k = 0; k < W && j0 + k < N; ++k) x[j0 + k].v = typename lanes<T, W>::simd_type(r[k]);
  };
  (block(block_start<W, N>(B)), ...);
}

/// The lanes y to rows q[0 .. W*N), every row (its status ok), the reverse of load_rows. With
/// N < W the rows go in order, a store's extra values (zeros) overwritten by the next rows' own;
/// a store that would pass the group's end writes only the values before it: nothing outside
/// the group is written.
template <typename T, std::size_t W, std::size_t N, std::size_t... B>
inline void store_rows(T* q, const std::array<lanes<T, W>, N>& y, std::index_sequence<B...>) noexcept {
  using R = rows_lanes<T, W>;
  constexpr std::ptrdiff_t end = static_cast<std::ptrdiff_t>(W * N);
  auto block = [&](std::size_t j0) {
    typename R::reg r[W];
    for (std::size_t k = 0; k < W; ++k)
      r[k] = j0 + k < N ? static_cast<typename R::reg>(y[j0 + k].v) : static_cast<typename R::reg>(lanes<T, W>(T(0)).v);
    if constexpr (R::halves) {
      constexpr std::size_t H = W / 2;
      R::lane_transpose(r);
      R::lane_transpose(r + H);
      for (std::size_t i = 0; i < W; ++i)      // rows in order
        for (std::size_t b = 0; b < 2; ++b) {  // and the halves of each
          if (N < W && b * H >= N) continue;   // none of the row's values
          const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(i * N + j0 + b * H);
          const typename R::reg& v = r[b * H + i % H];
          R::store_half(q + at, i < H ? R::lo(v) : R::hi(v), end - at);
        }
    } else {
      R::transpose(r);
      for (std::size_t i = 0; i < W; ++i) {
        if (N >= W || i * N + W <= W * N)
          R::store(q + i * N + j0, r[i]);
        else
          R::store_first(q + i * N, r[i], N);
      }
    }
  };
  (block(block_start<W, N>(B)), ...);
}

/// W rows of N values at p to lanes: for an AVX-512 register and short rows by permutes, else the
/// register transpose where it applies (by two halves for an AVX-512 register), else through a buffer in lane order (W * N scalar copies, then one vector load per lane vector).
template <typename T, std::size_t W, std::size_t N>
inline void rows_to_lanes(const T* p, std::array<lanes<T, W>, N>& x) noexcept {
  if constexpr (permuted_rows<T, W, N>::value) {
    load_permuted<T, W, N>(p, x);
  } else if constexpr (register_lanes<T, W>::value) {
    load_rows<T, W, N>(p, x, std::make_index_sequence<block_count<W, N>>());
  } else if constexpr (split_lanes<T, W>::value) {
    constexpr std::size_t V = W / 2;
    using R = wide_register<T>;
    std::array<lanes<T, V>, N> lo, hi;
    load_rows<T, V, N>(p, lo, std::make_index_sequence<block_count<V, N>>());
    load_rows<T, V, N>(p + V * N, hi, std::make_index_sequence<block_count<V, N>>());
    for (std::size_t j = 0; j < N; ++j)
      x[j].v = typename lanes<T, W>::simd_type(R::join(static_cast<typename R::half>(lo[j].v), static_cast<typename R::half>(hi[j].v)));
  } else {
    alignas(64) T buffer[W * N];
    for (std::size_t i = 0; i < W; ++i)
      for (std::size_t j = 0; j < N; ++j) buffer[j * W + i] = p[i * N + j];
    for (std::size_t j = 0; j < N; ++j) x[j].v.copy_from(buffer + j * W, stdx::element_aligned);
  }
}

/// The lanes y to W rows of N values at q, every row (all W statuses ok).
template <typename T, std::size_t W, std::size_t N>
inline void lanes_to_rows(const std::array<lanes<T, W>, N>& y, T* q) noexcept {
  if constexpr (permuted_rows<T, W, N>::value) {
    store_permuted<T, W, N>(y, q);
  } else if constexpr (register_lanes<T, W>::value) {
    store_rows<T, W, N>(q, y, std::make_index_sequence<block_count<W, N>>());
  } else if constexpr (split_lanes<T, W>::value) {
    constexpr std::size_t V = W / 2;
    using R = wide_register<T>;
    std::array<lanes<T, V>, N> lo, hi;
    for (std::size_t j = 0; j < N; ++j) {
      const typename R::reg r = static_cast<typename R::reg>(y[j].v);
      lo[j].v = typename lanes<T, V>::simd_type(R::lo(r));
      hi[j].v = typename lanes<T, V>::simd_type(R::hi(r));
    }
    store_rows<T, V, N>(q, lo, std::make_index_sequence<block_count<V, N>>());
    store_rows<T, V, N>(q + V * N, hi, std::make_index_sequence<block_count<V, N>>());
  } else {
    alignas(64) T buffer[W * N];
    for (std::size_t j = 0; j < N; ++j) y[j].v.copy_to(buffer + j * W, stdx::element_aligned);
    for (std::size_t i = 0; i < W; ++i)
      for (std::size_t j = 0; j < N; ++j) q[i * N + j] = buffer[j * W + i];
  }
}

}  // namespace detail

// -- the batch driver the C ABI's _batch_ functions call --

/// n states of rows of NI inputs (in) and NO outputs (out), contiguous: whole groups of the
/// width by `vector` (the kernel on lanes<T, W>), the rest by `scalar` (the kernel on T). A
/// row's status into status[row]; its outputs only when ok. Returns how many rows failed.
template <std::size_t W, std::size_t NI, std::size_t NO, typename T, typename Scalar, typename Vector>
inline std::size_t run_batch(std::size_t n, const T* in, T* out, int* status, Scalar scalar, Vector vector) noexcept {
  using L = lanes<T, W>;
  std::size_t failed = 0;
  const std::size_t whole = n - n % W;  // the rows in whole groups of W
  for (std::size_t row = 0; row < whole; row += W) {
    std::array<L, NI> x;
    detail::rows_to_lanes<T, W, NI>(in + row * NI, x);
    std::array<L, NO> y;
    const lane_status<W> s = vector(x, y);
    // the statuses as they are (Status is an int: one copy), and whether any lane failed by an OR
    // of the codes (ok is 0); the count only then. (A loop of int stores and compares was
    // vectorised by GCC from the returned status spilled by halves: a store-forwarding stall.)
    static_assert(sizeof(Status) == sizeof(int) && static_cast<int>(Status::ok) == 0, "Status as the C ABI's int");
    std::memcpy(status + row, s.lane.data(), W * sizeof(int));
    int any_failed = 0;
    for (std::size_t i = 0; i < W; ++i) any_failed |= static_cast<int>(s[i]);
    // lanes back to rows; a failed row's outputs are not written
    T* rows_out = out + row * NO;
    if (MECHGEN_LIKELY(any_failed == 0)) {
      detail::lanes_to_rows<T, W, NO>(y, rows_out);
    } else {
      for (std::size_t i = 0; i < W; ++i) {
        failed += s[i] != Status::ok;
        if (s[i] == Status::ok)
          for (std::size_t j = 0; j < NO; ++j) rows_out[i * NO + j] = y[j][i];
      }
    }
  }
  for (std::size_t row = whole; row < n; ++row) {
    std::array<T, NI> x;
    for (std::size_t j = 0; j < NI; ++j) x[j] = in[row * NI + j];
    std::array<T, NO> y{};
    const int code = static_cast<int>(scalar(x, y));
    status[row] = code;
    failed += code != 0;
    if (code == 0)
      for (std::size_t j = 0; j < NO; ++j) out[row * NO + j] = y[j];
  }
  return failed;
}

}  // namespace mechgen
