// The timing loop every benchmark of every model shares: one benchmark iteration runs a kernel
// variant over a whole batch of states (so the timer's overhead is spread over batch_size calls),
// and afterwards checks every output against the emitted double kernel, so that a variant that
// fails or computes something else is reported as an error instead of being timed.
//
// Names follow `<model>/<kernel>/<variant>`; scripts/bench/report.py groups by these three parts.
// Variants: emitted_double, emitted_float, handwritten_double, handwritten_float, reference,
// generic_numeric (and any new one: the report prints the columns it finds).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace bench {

/// States per benchmark iteration. Inputs and outputs of the largest kernel (18 + 6 doubles)
/// then take 192 KiB: they stay in L2, the same for every variant.
inline constexpr std::size_t batch_size = 1024;

/// Seed of every fixture's states (a fixture may add its own offset).
inline constexpr unsigned long long seed = 20240607ull;

/// Norm-wise relative difference max_j |a_j − b_j| / max(max_j |b_j|, tiny) of two outputs.
template <class T, std::size_t N>
double relative_difference(const std::array<T, N>& a, const std::array<double, N>& b) {
  double scale = 1e-300, worst = 0;
  for (std::size_t j = 0; j < N; ++j) scale = std::max(scale, std::fabs(b[j]));
  for (std::size_t j = 0; j < N; ++j) worst = std::max(worst, std::fabs(static_cast<double>(a[j]) - b[j]));
  return worst / scale;
}

/// Times `call(context, in[i], out[i]) -> bool (true: ok)` over the batch.
///
/// `context` (parameters, invariants or a numeric model) is a local copy passed through
/// DoNotOptimize before every call: its asm barrier clobbers memory, so the compiler can neither
/// hoist what a call derives from the parameters out of the batch loop, nor merge or skip work
/// between calls, nor drop the stores of the outputs. Each call therefore pays its whole cost, as
/// in firmware where calls are separated by other work; the CPU may still overlap consecutive
/// independent calls, the same for every variant. The status is used (counted), as a caller would.
///
/// Afterwards every output is compared with `expected` (the emitted double kernel); a failed
/// status or a difference above `tolerance` turns the run into an error. Counters: `per_call`
/// (seconds per call, CPU time) and `max_rel_diff` (largest norm-wise relative difference).
template <class T, std::size_t N, class Context, class In, class Call>
void time_batch(benchmark::State& state, Context context, const std::vector<In>& in,
                const std::vector<std::array<double, N>>& expected, double tolerance, Call&& call) {
  std::vector<std::array<T, N>> out(in.size());
  // warm-up pass, untimed: first-touch of the outputs, lazy statics of the variant
  for (std::size_t i = 0; i < in.size(); ++i) call(context, in[i], out[i]);
  std::size_t failed = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      benchmark::DoNotOptimize(context);
      failed += call(context, in[i], out[i]) ? 0 : 1;
    }
    benchmark::ClobberMemory();
  }
  const auto calls = static_cast<double>(in.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(in.size()));
  state.counters["per_call"] = benchmark::Counter(calls, benchmark::Counter::kIsIterationInvariantRate |
                                                             benchmark::Counter::kInvert);
  if (failed != 0) {
    const std::string message = std::to_string(failed) + " calls without Status::ok";
    state.SkipWithError(message.c_str());
    return;
  }
  double worst = 0;
  std::size_t worst_at = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double d = relative_difference(out[i], expected[i]);
    if (!(d <= worst)) worst = d, worst_at = i;  // also catches NaN
  }
  state.counters["max_rel_diff"] = worst;
  if (!(worst <= tolerance)) {
    char message[160];
    std::snprintf(message, sizeof message,
                  "differs from emitted double by %.3g (tolerance %.1g) at state %zu", worst, tolerance, worst_at);
    state.SkipWithError(message);
  }
}

/// Registers `fn(benchmark::State&)` as `<model>/<kernel>/<variant>`. `what` says in a few words
/// what the variant computes; it becomes the benchmark's label (the report lists it).
template <class Fn>
void add_benchmark(const std::string& model, const std::string& kernel, const std::string& variant,
                   const std::string& what, Fn&& fn) {
  const std::string name = model + "/" + kernel + "/" + variant;
  benchmark::RegisterBenchmark(name.c_str(), [what, fn = std::forward<Fn>(fn)](benchmark::State& state) {
    fn(state);
    state.SetLabel(what);
  })->Unit(benchmark::kMicrosecond);
}

}  // namespace bench
