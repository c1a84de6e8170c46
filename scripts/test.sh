#!/usr/bin/env bash
# The whole test suite: install what is missing, build (Release) and run every test, then
# build again with AddressSanitizer + UndefinedBehaviorSanitizer and run every test there.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc)
# the benchmarks are not part of the suite (scripts/bench/report.sh configures them back on)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMECHGEN_TESTS=ON -DMECHGEN_BENCHMARKS=OFF >/dev/null
cmake --build build -j"$jobs"
(cd build && ctest -j"$jobs" --output-on-failure)
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DMECHGEN_SANITIZE=ON -DMECHGEN_BENCHMARKS=OFF \
      -DMECHGEN_EMBEDDED_TESTS=OFF >/dev/null
cmake --build build-sanitize -j"$jobs"
(cd build-sanitize && ctest -j"$jobs" --output-on-failure)
