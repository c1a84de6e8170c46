#!/usr/bin/env bash
# The main job: install what is missing, build (Release), regenerate every model in models/
# into generated/, rebuild with the fresh kernels, and check every model (derivation,
# operation counts, optimised and compiled kernels against GiNaC at random states).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMECHGEN_TESTS=OFF -DMECHGEN_BENCHMARKS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target mechgen >/dev/null
build/generator/mechgen generate models/*.yaml
cmake -S . -B build >/dev/null   # pick up any new folder in generated/
# check runs the compiled kernels from their shared libraries (build/kernels/libmechgen_<model>.so)
cmake --build build -j"$(nproc)" --target mechgen mechgen_shared_kernels >/dev/null
build/generator/mechgen check models/*.yaml
