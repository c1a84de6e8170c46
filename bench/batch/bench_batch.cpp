// The batch kernels' throughput (issue 14): the prismatic delta's inverse_kinematics and
// inverse_dynamics_task over 1024 states, double and float, the scalar kernel in a loop against
// the same kernel on SIMD lanes (runtime/mechgen/simd.hpp), through the C++ template and
// through the C ABI (a loop over <c>_<k>_d/_f against one <c>_<k>_batch_d/_f call). Built
// twice (bench/CMakeLists.txt): mechgen_bench_batch for the machine's vector ISA
// (MECHGEN_BENCH_BATCH_FLAGS, -march=x86-64-v3 unless set), mechgen_bench_batch_portable with
// the default flags (SSE2: 2 double / 4 float lanes). Each binary compiles the delta's C ABI
// itself, with its own flags, so that the scalar and the batch side share them.
//
// The states: the platform centre in the disc of radius 80 mm for z in [0, 250] mm, rates up to
// 0.3 m/s and accelerations up to 5 m/s² per axis (bench/prismatic_delta/fixture.hpp's
// workspace), all of them ok. Before timing, every batch result is compared with the scalar
// kernel's, bit for bit; a difference stops the program.
#include <mechgen/simd.hpp>  // before the kernel headers (simd.hpp says why)

#include <prismatic_delta/mechgen_prismatic_delta.h>
#include <prismatic_delta/inverse_dynamics_task.hpp>
#include <prismatic_delta/inverse_kinematics.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#ifndef MECHGEN_BENCH_BATCH_FLAGS
#define MECHGEN_BENCH_BATCH_FLAGS ""
#endif

namespace {

namespace pd = mechgen::prismatic_delta;
constexpr std::size_t states = 1024;

/// n_in values per state: x y z, then (for the dynamics) rates and accelerations.
template <typename T>
std::vector<T> make_states(std::size_t n_in) {
  std::uint64_t s = 20261221u;
  auto uniform = [&s] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0;  // [0, 1)
  };
  std::vector<T> in(states * n_in);
  for (std::size_t r = 0; r < states; ++r) {
    const double radius = 0.080 * std::sqrt(uniform()), angle = 6.283185307179586 * uniform();
    T* row = in.data() + r * n_in;
    row[0] = static_cast<T>(radius * std::cos(angle));
    row[1] = static_cast<T>(radius * std::sin(angle));
    row[2] = static_cast<T>(0.250 * uniform());
    for (std::size_t j = 3; j < n_in; ++j) row[j] = static_cast<T>((j < 6 ? 0.3 : 5.0) * (2 * uniform() - 1));
  }
  return in;
}

using BatchD = std::size_t (*)(const double*, std::size_t, const double*, double*, int*);
using BatchF = std::size_t (*)(const float*, std::size_t, const float*, float*, int*);
using ScalarD = int (*)(const double*, const double*, double*);
using ScalarF = int (*)(const float*, const float*, float*);

template <typename T>
struct CAbi;
template <>
struct CAbi<double> {
  using Scalar = ScalarD;
  using Batch = BatchD;
};
template <>
struct CAbi<float> {
  using Scalar = ScalarF;
  using Batch = BatchF;
};

/// The kernel K (a generic lambda over the scalar type) with NI inputs and NO outputs.
template <typename T, std::size_t NI, std::size_t NO, typename K>
struct Case {
  Case(K k, typename CAbi<T>::Scalar s, typename CAbi<T>::Batch b) : kernel(k), c_scalar(s), c_batch(b) {}
  K kernel;
  typename CAbi<T>::Scalar c_scalar;
  typename CAbi<T>::Batch c_batch;
  std::vector<T> in = make_states<T>(NI);
  std::vector<T> out = std::vector<T>(states * NO);
  std::vector<int> status = std::vector<int>(states);
  std::vector<T> param = std::vector<T>(mechgen_prismatic_delta_param_defaults,
                                        mechgen_prismatic_delta_param_defaults + MECHGEN_PRISMATIC_DELTA_N_PARAMS);
  pd::Params<T> p = pd::Params<T>::from_array(param.data());  // the same values as the C ABI's

  void template_scalar() {
    for (std::size_t r = 0; r < states; ++r) {
      std::array<T, NI> x;
      std::memcpy(x.data(), in.data() + r * NI, sizeof x);
      std::array<T, NO> y;
      benchmark::DoNotOptimize(p);  // nothing derived from the parameters hoisted out of the loop
      status[r] = static_cast<int>(kernel(p, x, y));
      std::memcpy(out.data() + r * NO, y.data(), sizeof y);
    }
  }
  void template_batch() {
    using L = mechgen::native_lanes<T>;
    const auto pv = p.template as<L>();
    mechgen::run_batch<L::size, NI, NO>(
        states, in.data(), out.data(), status.data(),
        [&](const std::array<T, NI>& x, std::array<T, NO>& y) noexcept {
          benchmark::DoNotOptimize(p);
          return kernel(p, x, y);
        },
        [&](const std::array<L, NI>& x, std::array<L, NO>& y) noexcept {
          benchmark::DoNotOptimize(pv);
          return kernel(pv, x, y);
        });
  }
  // the parameters as an array, as a caller passes them (NULL would let the compiler fold the
  // defaults into the kernel)
  /// The kernel alone on lanes already in place (structure of arrays: what a caller whose data
  /// are per coordinate gets), without run_batch's rows-to-lanes transposition and back.
  using L = mechgen::native_lanes<T>;
  std::vector<std::array<L, NI>> soa_in;
  std::vector<std::array<L, NO>> soa_out = std::vector<std::array<L, NO>>(states / L::size);
  std::vector<mechgen::lane_status<L::size>> soa_status = std::vector<mechgen::lane_status<L::size>>(states / L::size);
  void template_lanes() {
    const auto pv = p.template as<L>();
    for (std::size_t g = 0; g < soa_in.size(); ++g) {
      benchmark::DoNotOptimize(pv);
      soa_status[g] = kernel(pv, soa_in[g], soa_out[g]);
    }
  }
  void to_lanes() {
    soa_in.resize(states / L::size);
    for (std::size_t g = 0; g < soa_in.size(); ++g)
      for (std::size_t j = 0; j < NI; ++j)
        for (std::size_t i = 0; i < L::size; ++i) soa_in[g][j].set(i, in[(g * L::size + i) * NI + j]);
  }
  void from_lanes() {
    for (std::size_t g = 0; g < soa_out.size(); ++g)
      for (std::size_t j = 0; j < NO; ++j)
        for (std::size_t i = 0; i < L::size; ++i) out[(g * L::size + i) * NO + j] = soa_out[g][j][i];
  }
  void template_lanes_rows() {  // for the check: template_lanes, its results back in rows
    template_lanes();
    from_lanes();
  }

  void c_abi_scalar() {
    for (std::size_t r = 0; r < states; ++r)
      status[r] = c_scalar(param.data(), in.data() + r * NI, out.data() + r * NO);
  }
  void c_abi_batch() { c_batch(param.data(), states, in.data(), out.data(), status.data()); }

  /// Every path against the scalar template, bit for bit; false (and a message) otherwise.
  bool agrees(const char* name) {
    template_scalar();
    const std::vector<T> want = out;
    for (const int s : status)
      if (s != 0) {
        std::printf("%s: a state of the benchmark is not ok (status %d)\n", name, s);
        return false;
      }
    to_lanes();
    void (Case::*paths[])() = {&Case::template_batch, &Case::template_lanes_rows, &Case::c_abi_scalar,
                               &Case::c_abi_batch};
    for (auto path : paths) {
      std::fill(out.begin(), out.end(), T(0));
      (this->*path)();
      if (std::memcmp(out.data(), want.data(), sizeof(T) * out.size()) != 0) {
        std::printf("%s: the batch results differ from the scalar kernel's\n", name);
        return false;
      }
    }
    return true;
  }
};

template <typename T, std::size_t NI, std::size_t NO, typename K>
Case<T, NI, NO, K>* make_case(K kernel, typename CAbi<T>::Scalar s, typename CAbi<T>::Batch b) {
  return new Case<T, NI, NO, K>(kernel, s, b);  // lives as long as the program
}

template <typename C>
void register_case(const std::string& name, C* c) {
  auto add = [&](const std::string& path, void (C::*run)()) {
    benchmark::RegisterBenchmark((name + "/" + path).c_str(), [c, run](benchmark::State& state) {
      for (auto _ : state) {
        (c->*run)();
        benchmark::DoNotOptimize(c->out.data());
      benchmark::DoNotOptimize(c->soa_out.data());
        benchmark::ClobberMemory();
      }
      state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(states));
    });
  };
  add("template_scalar", &C::template_scalar);
  add("template_batch", &C::template_batch);
  add("template_lanes", &C::template_lanes);
  add("c_abi_scalar", &C::c_abi_scalar);
  add("c_abi_batch", &C::c_abi_batch);
}

#define KERNEL(k) [](const auto& p, const auto& x, auto& y) { return pd::k(p, x, y); }

}  // namespace

int main(int argc, char** argv) {
  // built for a vector ISA the running CPU may lack: say so instead of an illegal instruction
#if defined(__AVX512F__)
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512bw") ||
      !__builtin_cpu_supports("avx512dq") || !__builtin_cpu_supports("avx512vl")) {
    std::printf("skipped: this benchmark was built with %s, and this CPU has no AVX-512\n", MECHGEN_BENCH_BATCH_FLAGS);
    return 0;
  }
#elif defined(__AVX2__) || defined(__FMA__)
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) {
    std::printf("skipped: mechgen_bench_batch was built with %s, and this CPU has no AVX2/FMA\n",
                MECHGEN_BENCH_BATCH_FLAGS);
    return 0;
  }
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("mechgen_batch_flags", MECHGEN_BENCH_BATCH_FLAGS);
  benchmark::AddCustomContext("mechgen_lanes_double", std::to_string(mechgen::native_lanes<double>::size));
  benchmark::AddCustomContext("mechgen_lanes_float", std::to_string(mechgen::native_lanes<float>::size));
  benchmark::AddCustomContext("mechgen_states", std::to_string(states));

  auto* ik_d = make_case<double, 3, 3>(KERNEL(inverse_kinematics), mechgen_prismatic_delta_inverse_kinematics_d,
                                       mechgen_prismatic_delta_inverse_kinematics_batch_d);
  auto* ik_f = make_case<float, 3, 3>(KERNEL(inverse_kinematics), mechgen_prismatic_delta_inverse_kinematics_f,
                                      mechgen_prismatic_delta_inverse_kinematics_batch_f);
  auto* idt_d = make_case<double, 9, 6>(KERNEL(inverse_dynamics_task), mechgen_prismatic_delta_inverse_dynamics_task_d,
                                        mechgen_prismatic_delta_inverse_dynamics_task_batch_d);
  auto* idt_f = make_case<float, 9, 6>(KERNEL(inverse_dynamics_task), mechgen_prismatic_delta_inverse_dynamics_task_f,
                                       mechgen_prismatic_delta_inverse_dynamics_task_batch_f);
  if (!ik_d->agrees("inverse_kinematics double") || !ik_f->agrees("inverse_kinematics float") ||
      !idt_d->agrees("inverse_dynamics_task double") || !idt_f->agrees("inverse_dynamics_task float"))
    return 1;
  register_case("inverse_kinematics/double", ik_d);
  register_case("inverse_kinematics/float", ik_f);
  register_case("inverse_dynamics_task/double", idt_d);
  register_case("inverse_dynamics_task/float", idt_f);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
