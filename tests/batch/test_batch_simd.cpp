// The batch kernels on SIMD lanes (runtime/mechgen/simd.hpp) against the scalar kernel, bit for
// bit per lane: every straight-line kernel of the prismatic delta, the rotary delta's inverse
// kinematics (acos, atan2) and the five-bar's (the status priority per lane), through the C++
// template instantiated on mechgen::lanes (the machine's width and a wider fixed one) and through the C ABI's _batch_d/_f (every kernel of
// both models: lanes or the scalar loop, whichever the C ABI chose). The rows mix, inside every
// group of lanes, states the kernel accepts with states outside the workspace, at a singular
// pose (rods horizontal, to the last bits), and with NaN or infinite inputs; n is not a multiple
// of the width (the tail). A failed state's outputs must keep the sentinel written before.
#include <mechgen/simd.hpp>  // before the kernel headers (simd.hpp says why)

#include <prismatic_delta/mechgen_prismatic_delta.h>
#include <prismatic_delta/prismatic_delta.hpp>
#include <planar_five_bar/inverse_kinematics.hpp>
#include <rotary_delta/inverse_kinematics.hpp>
#include <rotary_delta/mechgen_rotary_delta.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

// Built three times (tests/CMakeLists.txt): with the default flags, as test_batch_simd_native
// with -march=x86-64-v3 (AVX2 lanes: run_batch's AVX transposition), which skips itself on a CPU
// without AVX2 or FMA, and as test_batch_simd_avx512 with -march=x86-64-v4 (AVX-512 lanes, 8
// double / 16 float: the AVX transposition by halves), which skips itself without AVX-512.
#if defined(__AVX512F__)
#define MECHGEN_REQUIRE_ISA()                                                                          \
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512bw") ||                     \
      !__builtin_cpu_supports("avx512dq") || !__builtin_cpu_supports("avx512vl"))                      \
  GTEST_SKIP() << "built for AVX-512 (x86-64-v4), which this CPU lacks"
#elif defined(__AVX2__) || defined(__FMA__)
#define MECHGEN_REQUIRE_ISA()                                                          \
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma"))               \
  GTEST_SKIP() << "built for AVX2/FMA, which this CPU lacks"
#else
#define MECHGEN_REQUIRE_ISA() (void)0
#endif

namespace {

namespace pd = mechgen::prismatic_delta;
namespace rd = mechgen::rotary_delta;
namespace fb = mechgen::planar_five_bar;
using mechgen::Status;

constexpr std::size_t rows = 61;  // not a multiple of 2, 4 or 8: a tail for every width

/// A fixed pseudo-random sequence in [-0.5, 0.5): the same rows on every machine.
struct Sequence {
  std::uint64_t state;
  double next() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
  }
};

/// The x at which the prismatic delta's first rod is horizontal for y on that leg's centre
/// line: (x + (s_B − s_P)/2)² + (y + (s_B − s_P)√3/6)² = l² with y = −(s_B − s_P)√3/6
/// (paper 001, eq. 6, the quadratic's discriminant zero).
double delta_horizontal_rod_x() {
  const double s_B = 0.218, s_P = 0.05, l = 0.218;  // prismatic_delta.yaml's defaults
  return l - (s_B - s_P) / 2;
}
double delta_horizontal_rod_y() { return -(0.218 - 0.05) * std::sqrt(3.0) / 6; }

/// Rows of n_in values in five kinds (period 5: every group of 2, 4 or 8 lanes holds several):
/// a small random state, one ten times wider (often outside the workspace), one with a NaN or
/// an infinity in one input, and two at the delta's horizontal-rod boundary (x a few ulps either
/// side: outside, singular or just inside) when `delta_task` (inputs x, y, z first).
template <typename T>
std::vector<T> make_rows(std::size_t n_in, bool delta_task, std::uint64_t seed) {
  Sequence s{seed};
  std::vector<T> in(rows * n_in);
  for (std::size_t r = 0; r < rows; ++r) {
    T* row = in.data() + r * n_in;
    const std::size_t kind = r % 5;
    for (std::size_t j = 0; j < n_in; ++j) row[j] = static_cast<T>((kind == 1 ? 2.0 : 0.2) * s.next());
    if (kind == 2) {
      const T bad[] = {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(),
                       -std::numeric_limits<T>::infinity()};
      row[(r / 5) % n_in] = bad[(r / 5) % 3];
    }
    if (delta_task && kind >= 3 && n_in >= 3) {
      T x = static_cast<T>(delta_horizontal_rod_x());
      const int steps = static_cast<int>(r % 7) - 3 - (kind == 4 ? 200 : 0);
      for (int k = 0; k < std::abs(steps); ++k)
        x = std::nextafter(x, steps < 0 ? T(0) : T(1));
      row[0] = x;
      row[1] = static_cast<T>(delta_horizontal_rod_y());
      row[2] = T(-0.15);
    }
  }
  return in;
}

template <typename T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <typename T>
constexpr T sentinel() {
  return static_cast<T>(-12345.678);
}

/// Every status's count over the rows, for the coverage checks.
using Counts = std::map<Status, int>;

/// The kernel on lanes<T, W>: per lane the scalar kernel's status, its outputs bit for bit where
/// ok, the sentinel elsewhere.
template <typename T, std::size_t W, std::size_t NI, std::size_t NO, typename P, typename K>
Counts check_template(const char* name, const P& params, const std::vector<T>& in, K kernel) {
  using L = mechgen::lanes<T, W>;
  const auto pv = params.template as<L>();
  Counts counts;
  for (std::size_t row = 0; row + W <= rows; row += W) {
    std::array<L, NI> x;
    for (std::size_t j = 0; j < NI; ++j)
      for (std::size_t i = 0; i < W; ++i) x[j].set(i, in[(row + i) * NI + j]);
    std::array<L, NO> y;
    for (L& v : y) v = L(sentinel<T>());
    const mechgen::lane_status<W> status = kernel(pv, x, y);
    for (std::size_t i = 0; i < W; ++i) {
      std::array<T, NI> xs;
      for (std::size_t j = 0; j < NI; ++j) xs[j] = in[(row + i) * NI + j];
      std::array<T, NO> ys;
      ys.fill(sentinel<T>());
      const Status want = kernel(params, xs, ys);
      ++counts[want];
      EXPECT_EQ(status[i], want) << name << " W=" << W << " row " << row + i;
      for (std::size_t j = 0; j < NO; ++j)
        EXPECT_TRUE(same_bits(y[j][i], ys[j]))
            << name << " W=" << W << " row " << row + i << " output " << j << ": " << y[j][i] << " vs " << ys[j]
            << (want == Status::ok ? "" : " (a failed lane was written)");
    }
  }
  return counts;
}

/// Both widths (the machine's and a fixed wider one) in T.
template <typename T, std::size_t NI, std::size_t NO, typename P, typename K>
Counts check_both_widths(const char* name, const P& params, bool delta_task, K kernel) {
  const std::vector<T> in = make_rows<T>(NI, delta_task, 11u + NI);
  Counts counts = check_template<T, mechgen::native_lanes<T>::size, NI, NO>(name, params, in, kernel);
  check_template<T, 32 / sizeof(T), NI, NO>(name, params, in, kernel);
  return counts;
}

#define KERNEL(ns, k) [](const auto& p, const auto& x, auto& y) { return ns::k(p, x, y); }
#define CHECK_DELTA(k, task)                                                                            \
  check_both_widths<T, pd::k##_input_count, pd::k##_output_count>(#k, pd::Params<T>{}, task, KERNEL(pd, k))

template <typename T>
void check_delta_templates() {
  // the kernels whose inputs start with the task coordinates x, y, z get the boundary rows
  const Counts ik = CHECK_DELTA(inverse_kinematics, true);
  const Counts idt = CHECK_DELTA(inverse_dynamics_task, true);
  CHECK_DELTA(closure, false);
  CHECK_DELTA(energy, false);
  CHECK_DELTA(forward_acceleration, false);
  CHECK_DELTA(forward_dynamics, false);
  CHECK_DELTA(forward_velocity, false);
  CHECK_DELTA(inverse_acceleration, true);
  CHECK_DELTA(inverse_dynamics, false);
  CHECK_DELTA(inverse_kinematics_sensitivity, true);
  CHECK_DELTA(inverse_velocity, true);
  CHECK_DELTA(jacobians, false);
  CHECK_DELTA(mass_matrix, false);
  CHECK_DELTA(power, false);
  CHECK_DELTA(rod_tension, false);
  CHECK_DELTA(singularity, false);
  CHECK_DELTA(static_forces, false);
  // the rows reach every outcome of the two kernels the issue names
  for (const Status s : {Status::ok, Status::outside_workspace, Status::non_finite})
    EXPECT_GT(ik.count(s) ? ik.at(s) : 0, 0) << "inverse_kinematics never " << mechgen::to_string(s);
  for (const Status s : {Status::ok, Status::outside_workspace, Status::singular, Status::non_finite})
    EXPECT_GT(idt.count(s) ? idt.at(s) : 0, 0) << "inverse_dynamics_task never " << mechgen::to_string(s);
}

TEST(BatchSimd, DeltaTemplateDouble) {
  MECHGEN_REQUIRE_ISA();
  check_delta_templates<double>();
}
TEST(BatchSimd, DeltaTemplateFloat) {
  MECHGEN_REQUIRE_ISA();
  check_delta_templates<float>();
}

template <typename T>
void check_rotary_ik() {
  const Counts c = check_both_widths<T, rd::inverse_kinematics_input_count, rd::inverse_kinematics_output_count>(
      "rotary_delta/inverse_kinematics", rd::Params<T>{}, false, KERNEL(rd, inverse_kinematics));
  // (a NaN input fails a root's or acos's domain check here: outside_workspace, not non_finite)
  for (const Status s : {Status::ok, Status::outside_workspace})
    EXPECT_GT(c.count(s) ? c.at(s) : 0, 0) << "rotary inverse_kinematics never " << mechgen::to_string(s);
}

TEST(BatchSimd, RotaryInverseKinematicsDouble) {
  MECHGEN_REQUIRE_ISA();
  check_rotary_ik<double>();
}
TEST(BatchSimd, RotaryInverseKinematicsFloat) {
  MECHGEN_REQUIRE_ISA();
  check_rotary_ik<float>();
}

/// The priority per lane: the five-bar with its pivots 1 m apart (d = 0.5) and P on a pivot is
/// both singular (that leg's √(A² + B²) = 0, a divisor) and out of the other leg's reach, and
/// the scalar kernel says outside_workspace (tests/planar_five_bar/test_singular.cpp); with the
/// default pivots the same point is only singular. Those lanes beside ok, out-of-reach and NaN
/// ones.
template <typename T>
void check_five_bar_priority() {
  for (const bool wide_pivots : {true, false}) {
    fb::Params<T> p;
    if (wide_pivots) p.d = T(0.5);
    Sequence s{3u};
    std::vector<T> in(rows * 2);
    for (std::size_t r = 0; r < rows; ++r) {
      T* row = in.data() + r * 2;
      const std::size_t kind = r % 5;
      row[0] = kind == 0 ? -p.d : kind == 1 ? p.d : static_cast<T>((kind == 4 ? 2.0 : 0.2) * s.next());
      row[1] = kind <= 1 ? T(0) : static_cast<T>(0.3 + 0.2 * s.next());  // above the pivots: in reach
      if (kind == 3) row[r % 2] = std::numeric_limits<T>::quiet_NaN();
    }
    const Counts c = check_template<T, mechgen::native_lanes<T>::size, 2, 2>(
        "planar_five_bar/inverse_kinematics", p, in, KERNEL(fb, inverse_kinematics));
    check_template<T, 32 / sizeof(T), 2, 2>("planar_five_bar/inverse_kinematics", p, in, KERNEL(fb, inverse_kinematics));
    // (with the pivots 1 m apart hardly any point is in both legs' reach: no ok lanes there)
    const std::vector<Status> reached = wide_pivots ? std::vector<Status>{Status::outside_workspace}
                                                    : std::vector<Status>{Status::ok, Status::singular};
    for (const Status st : reached)
      EXPECT_GT(c.count(st) ? c.at(st) : 0, 0) << "five-bar never " << mechgen::to_string(st);
  }
}

TEST(BatchSimd, FiveBarPriorityDouble) {
  MECHGEN_REQUIRE_ISA();
  check_five_bar_priority<double>();
}
TEST(BatchSimd, FiveBarPriorityFloat) {
  MECHGEN_REQUIRE_ISA();
  check_five_bar_priority<float>();
}

/// run_batch's rows-to-lanes transposition and back (simd.hpp: in registers where the lanes are
/// one SSE or AVX register, else through a buffer), for NI inputs and NO outputs below, at and
/// above the width and not multiples of it, with a synthetic kernel whose every output mixes two
/// inputs (output j = x[j % NI] · (j + 1) + x[(j + 1) % NI], exact to compare) and that fails the
/// rows whose first input is negative (every third group all ok, the others mixed). Every n up
/// to three groups and a tail: the statuses, the ok rows' outputs bit for bit, the failed rows'
/// and everything after the last row untouched; the input vector has exactly n rows (a read
/// past it is a sanitizer's heap-buffer-overflow).
template <typename T, std::size_t W, std::size_t NI, std::size_t NO>
void check_run_batch() {
  using L = mechgen::lanes<T, W>;
  auto value = [](std::size_t r, std::size_t j) {
    // the first input negative in rows 1 and 2 of every group of the first and third kind
    const bool fail = j == 0 && (r / W) % 3 != 1 && r % W % 3 != 0;
    return static_cast<T>((fail ? -1.0 : 1.0) * (1.0 + 0.001 * static_cast<double>(r) + 0.25 * static_cast<double>(j)));
  };
  auto scalar = [](const std::array<T, NI>& x, std::array<T, NO>& y) noexcept {
    if (x[0] < T(0)) return Status::outside_workspace;
    for (std::size_t j = 0; j < NO; ++j) y[j] = x[j % NI] * static_cast<T>(j + 1) + x[(j + 1) % NI];
    return Status::ok;
  };
  auto vector = [](const std::array<L, NI>& x, std::array<L, NO>& y) noexcept {
    mechgen::lane_status<W> s;
    for (std::size_t i = 0; i < W; ++i) s.lane[i] = x[0][i] < T(0) ? Status::outside_workspace : Status::ok;
    for (std::size_t j = 0; j < NO; ++j) mechgen::store_if_ok(s, y[j], x[j % NI] * L(static_cast<T>(j + 1)) + x[(j + 1) % NI]);
    return s;
  };
  constexpr std::size_t guard = 2 * W + 1;  // output values after the last row, never written
  for (std::size_t n = 0; n <= 3 * W + 1; ++n) {
    std::vector<T> in(n * NI);
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t j = 0; j < NI; ++j) in[r * NI + j] = value(r, j);
    std::vector<T> out(n * NO + guard, sentinel<T>());
    std::vector<int> status(n, -1);
    const std::size_t failed =
        mechgen::run_batch<W, NI, NO>(n, in.empty() ? nullptr : in.data(), out.data(), status.data(), scalar, vector);
    std::size_t counted = 0;
    for (std::size_t r = 0; r < n; ++r) {
      std::array<T, NI> x;
      for (std::size_t j = 0; j < NI; ++j) x[j] = in[r * NI + j];
      std::array<T, NO> want;
      want.fill(sentinel<T>());
      const int code = static_cast<int>(scalar(x, want));
      counted += code != 0;
      EXPECT_EQ(status[r], code) << "W=" << W << " NI=" << NI << " NO=" << NO << " n=" << n << " row " << r;
      for (std::size_t j = 0; j < NO; ++j)
        EXPECT_TRUE(same_bits(out[r * NO + j], want[j]))
            << "W=" << W << " NI=" << NI << " NO=" << NO << " n=" << n << " row " << r << " output " << j << ": "
            << out[r * NO + j] << " vs " << want[j];
    }
    for (std::size_t k = n * NO; k < out.size(); ++k)
      EXPECT_TRUE(same_bits(out[k], sentinel<T>())) << "W=" << W << " NI=" << NI << " NO=" << NO << " n=" << n
                                                    << ": written after the last row, at " << k;
    EXPECT_EQ(failed, counted) << "W=" << W << " NI=" << NI << " NO=" << NO << " n=" << n;
  }
}

template <typename T, std::size_t W>
void check_run_batch_shapes() {
  // below, at and above W, and between its multiples: every block layout of the transposition
  check_run_batch<T, W, 1, 1>();
  check_run_batch<T, W, 2, 3>();
  check_run_batch<T, W, 3, 3>();
  check_run_batch<T, W, 3, 2>();
  check_run_batch<T, W, 4, 5>();
  check_run_batch<T, W, 6, 3>();
  check_run_batch<T, W, 7, 8>();
  check_run_batch<T, W, 9, 6>();
  check_run_batch<T, W, 8, 9>();
  check_run_batch<T, W, 6, 18>();
  check_run_batch<T, W, 17, 16>();
}

#if defined(__AVX512F__)
// what test_batch_simd_avx512 is for: the native width takes the transposition by halves
static_assert(mechgen::detail::split_lanes<double, mechgen::native_lanes<double>::size>::value &&
                  mechgen::detail::split_lanes<float, mechgen::native_lanes<float>::size>::value,
              "AVX-512 lanes go through two AVX transpositions");
// and rows of up to 4 values by permutes (check_run_batch_shapes has 1, 2, 3 and 4, then 5 and more)
static_assert(mechgen::detail::permuted_rows<float, 16, 3>::value && mechgen::detail::permuted_rows<double, 8, 4>::value &&
                  !mechgen::detail::permuted_rows<float, 16, 5>::value && !mechgen::detail::permuted_rows<float, 8, 3>::value,
              "AVX-512 lanes of short rows go by permutes");
#endif

// the machine's width (the register transposition where it applies), half of it when that is
// still a register (an SSE one under AVX), and fixed wider ones (the buffer)
TEST(BatchSimd, RunBatchDouble) {
  MECHGEN_REQUIRE_ISA();
  check_run_batch_shapes<double, mechgen::native_lanes<double>::size>();
  check_run_batch_shapes<double, 2>();
  check_run_batch_shapes<double, 4>();
  check_run_batch_shapes<double, 8>();
}
TEST(BatchSimd, RunBatchFloat) {
  MECHGEN_REQUIRE_ISA();
  check_run_batch_shapes<float, mechgen::native_lanes<float>::size>();
  check_run_batch_shapes<float, 4>();
  check_run_batch_shapes<float, 8>();
  check_run_batch_shapes<float, 16>();
}

/// Through the C ABI: every kernel of the model, batch against the scalar entry point, rows
/// prefilled with the sentinel; the count returned is the number of failed rows.
template <typename T, typename Batch, typename Scalar>
void check_c_abi(const mechgen_model_info& m, const mechgen_kernel_info& k, Batch batch, Scalar scalar) {
  const std::size_t ni = static_cast<std::size_t>(k.n_in), no = static_cast<std::size_t>(k.n_out);
  const bool task = std::string(m.name) == "prismatic_delta" && ni >= 3 && std::string(k.input_names[0]) == "x";
  const std::vector<T> in = make_rows<T>(ni, task, 5u + ni);
  std::vector<T> out(rows * no, sentinel<T>()), one(no);
  std::vector<int> status(rows, -1);
  const std::size_t failed = batch(nullptr, rows, in.data(), out.data(), status.data());
  std::size_t counted = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    for (T& v : one) v = sentinel<T>();
    const int want = scalar(nullptr, in.data() + r * ni, one.data());
    EXPECT_EQ(status[r], want) << m.name << "/" << k.name << " row " << r;
    for (std::size_t j = 0; j < no; ++j)
      EXPECT_TRUE(same_bits(out[r * no + j], one[j])) << m.name << "/" << k.name << " row " << r << " output " << j;
    counted += want != 0;
  }
  EXPECT_EQ(failed, counted) << m.name << "/" << k.name;
}

void check_model(const mechgen_model_info& m) {
  for (int i = 0; i < m.n_kernels; ++i) {
    const mechgen_kernel_info& k = m.kernels[i];
    check_c_abi<double>(m, k, k.run_batch_d, k.run_d);
    check_c_abi<float>(m, k, k.run_batch_f, k.run_f);
  }
}

TEST(BatchSimd, CAbiPrismaticDelta) {
  MECHGEN_REQUIRE_ISA();
  check_model(mechgen_prismatic_delta_model);
}
TEST(BatchSimd, CAbiRotaryDelta) {
  MECHGEN_REQUIRE_ISA();
  check_model(mechgen_rotary_delta_model);
}

}  // namespace
