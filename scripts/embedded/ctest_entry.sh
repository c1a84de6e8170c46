#!/usr/bin/env bash
# CTest's entry to the embedded test: writes seeded consistent input rows for every kernel of
# every model with `mechgen sample` (into the build folder), then builds, runs and compares
# the QEMU image with run_embedded_tests.sh.
#   ctest_entry.sh MECHGEN REPO BUILD_DIR MODELS(comma-separated) [extra run_embedded_tests args]
set -euo pipefail
mechgen=$1 repo=$2 build=$3 models=$4
shift 4
states="$build/states"
mkdir -p "$states"
for model in ${models//,/ }; do
  header="$repo/generated/$model/mechgen_$model.h"
  mkdir -p "$states/$model"
  for kernel in $(sed -n 's/^ *X(\([a-z0-9_]*\), [A-Z0-9_]*).*/\1/p' "$header"); do
    "$mechgen" sample "$repo/models/$model.yaml" --kernel "$kernel" --count 8 --seed 11 \
      > "$states/$model/$kernel.csv"
  done
done
exec bash "$repo/scripts/embedded/run_embedded_tests.sh" --repo "$repo" --build-dir "$build" \
  --models "$models" --states-dir "$states" "$@"
