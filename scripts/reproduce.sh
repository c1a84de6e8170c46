#!/usr/bin/env bash
# Reproduces a paper's results with the emitted kernels: CSV files, PNG plots (gnuplot) and a
# summary, printed and written to OUTPUT_DIR/summary.txt. docs/reproduce.md describes every file.
#   scripts/reproduce.sh MODEL [OUTPUT_DIR]   (MODEL: prismatic_delta or capaman; default output: results/MODEL)
set -euo pipefail
cd "$(dirname "$0")/.."
model=${1:?usage: scripts/reproduce.sh MODEL [OUTPUT_DIR]}
output=${2:-results/$model}
scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target "reproduce_$model" >/dev/null
if [ "$model" = prismatic_delta ]; then
  "build/reproduce/reproduce_$model" "models/$model.yaml" "$output"
else
  "build/reproduce/reproduce_$model" "$output"
fi
