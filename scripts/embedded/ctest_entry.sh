#!/usr/bin/env bash
# CTest's entry to the embedded test: writes seeded consistent input rows for every kernel of
# every model with `mechgen sample` (into the build folder), then builds, runs and compares
# the QEMU image with run_embedded_tests.sh.
#   ctest_entry.sh MECHGEN REPO BUILD_DIR MODELS(comma-separated) [extra run_embedded_tests args]
set -euo pipefail
mechgen=$1 repo=$2 build=$3 models=$4
shift 4
states="$build/states"
for model in ${models//,/ }; do
  # one derivation per model writes every kernel's rows (the same as --kernel K for each)
  "$mechgen" sample "$repo/models/$model.yaml" --every-kernel "$states/$model" --count 8 --seed 11
done
exec bash "$repo/scripts/embedded/run_embedded_tests.sh" --repo "$repo" --build-dir "$build" \
  --models "$models" --states-dir "$states" "$@"
