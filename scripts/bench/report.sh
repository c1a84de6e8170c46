#!/usr/bin/env bash
# Regenerates docs/performance.md: configures and builds mechgen and mechgen_bench (Release) in
# build/ (or $MECHGEN_BUILD_DIR), then runs scripts/bench/report.py, which runs the benchmarks, times
# `mechgen generate` per model, reads the op counts and writes the report. Extra arguments go to
# report.py (e.g. --min-time 0.05 --repetitions 3 for a quick look). Takes a few minutes.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${MECHGEN_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DMECHGEN_BENCHMARKS=ON >/dev/null
cmake --build "$build" -j"$(nproc)" --target mechgen mechgen_bench >/dev/null
# bench/batch (issue 14's batch throughput): only where the compiler accepts its flags
cmake --build "$build" -j"$(nproc)" --target mechgen_bench_batch mechgen_bench_batch_portable mechgen_bench_batch_avx512 >/dev/null ||
  echo "report.sh: bench/batch was not built; the report says so" >&2
exec python3 scripts/bench/report.py --build-dir "$build" "$@"
