#!/usr/bin/env bash
# Per-kernel costs on the Cortex-M4F as a Markdown table on stdout: flash bytes, stack bytes
# (.su, static call tree, measured on QEMU), instruction counts, static cycle estimate from the
# ARM Cortex-M4 TRM timings, and instructions executed on QEMU (-icount).
#
#   scripts/embedded/measure_kernels.sh --repo <repo> --build-dir <dir> [--models "a;b"] [...]
#
# Takes the arguments of run_embedded_tests.sh (it runs the whole pipeline with --measure, its log
# going to stderr), then prints <dir>/kernel_costs.md. Exit status 0 when the table was made, even
# if a test failed (the log says which).
set -u -o pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build=""
args=("$@")
while [ $# -gt 0 ]; do
  case "$1" in --build-dir) build="$2"; shift 2 ;; *) shift ;; esac
done
[ -n "$build" ] || { echo "measure_kernels.sh: --build-dir is required" >&2; exit 2; }
rm -f "$build/kernel_costs.md"
"$here/run_embedded_tests.sh" "${args[@]}" --measure >&2
rc=$?
[ -s "$build/kernel_costs.md" ] || { echo "measure_kernels.sh: no table was produced (exit $rc)" >&2; exit 1; }
[ "$rc" = 0 ] || echo "measure_kernels.sh: warning: the embedded test failed (exit $rc); table made anyway" >&2
cat "$build/kernel_costs.md"
