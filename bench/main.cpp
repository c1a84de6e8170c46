// The benchmark binary's entry point: Google Benchmark's own, plus context the report needs
// (batch size, seed, how the kernels were compiled). Each model's benchmarks register themselves
// from their own translation unit (bench/<model>/bench_<model>.cpp).
#include "bench_config.hpp"
#include "support/harness.hpp"

#include <benchmark/benchmark.h>

#include <string>

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("mechgen_batch_size", std::to_string(bench::batch_size));
  benchmark::AddCustomContext("mechgen_seed", std::to_string(bench::seed));
  benchmark::AddCustomContext("mechgen_compiler", MECHGEN_BENCH_COMPILER);
  benchmark::AddCustomContext("mechgen_cxx_flags", MECHGEN_BENCH_CXX_FLAGS);
  benchmark::AddCustomContext("mechgen_models", MECHGEN_BENCH_MODELS);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
