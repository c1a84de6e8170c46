#!/usr/bin/env bash
# Entry point of the embedded test (for CTest and by hand): cross-compiles the generated kernels for
# a Cortex-M4F, runs them in QEMU (mps2-an386, semihosting) and checks them against the host.
#
#   scripts/embedded/run_embedded_tests.sh --repo <repo> --build-dir <dir> [--models "a;b"]
#       [--states-dir DIR]       input rows, DIR/<model>/<kernel>.csv   (<repo>/tests/embedded/states)
#       [--tolerances FILE]      per-kernel tolerances          (<repo>/tests/embedded/tolerances.cfg)
#       [--allow-missing-states] run only the kernels that have a state table
#       [--max-rows N]           use at most the first N rows of each table (all)
#       [--measure]              also print the per-kernel cost table (Markdown) and keep it in
#                                <dir>/kernel_costs.md
#       [--skip-if-missing]      exit 77 (CTest SKIP_RETURN_CODE) when the cross toolchain or QEMU
#                                is not installed, instead of failing
#       [--qemu-timeout S]       seconds (60)   [--jobs N] build parallelism (nproc)
#       [--extra-flags "FLAGS"]  extra cross compile flags for the kernels, e.g. "-fno-math-errno"
#                                (the cross build's MECHGEN_EMBEDDED_EXTRA_FLAGS; none by default)
#
# --models is a list separated by ';', ',' or spaces; empty = every generated/<m>/<prefix>_<m>.h.
# <repo> is any folder with generated/ and runtime/: a variant made with `mechgen generate --bake
# --c-prefix P --namespace NS -o <dir>/generated` runs the same way (--repo <dir>).
# Steps: 1 host build + input tables/reference, 2 cross build, 3 QEMU exit-status self-test,
# 4 QEMU run, 5 comparison, 6 symbol check, (7 measurement). All steps run and report; the exit
# status is non-zero if any failed. Needs: cmake, a host C/C++ compiler, python3, and Debian's
# gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm.
set -u -o pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
harness="$(cd "$here/../../tests/embedded" && pwd)"

repo="" build="" models="" states="" tolerances="" allow_missing=0 measure=0 skip_missing=0 max_rows=""
qemu_timeout=60 jobs="$(nproc 2>/dev/null || echo 2)" extra_flags=""
while [ $# -gt 0 ]; do
  case "$1" in
    --repo) repo="$2"; shift 2 ;;
    --build-dir) build="$2"; shift 2 ;;
    --models) models="$2"; shift 2 ;;
    --states-dir) states="$2"; shift 2 ;;
    --tolerances) tolerances="$2"; shift 2 ;;
    --allow-missing-states) allow_missing=1; shift ;;
    --max-rows) max_rows="$2"; shift 2 ;;
    --measure) measure=1; shift ;;
    --skip-if-missing) skip_missing=1; shift ;;
    --qemu-timeout) qemu_timeout="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --extra-flags) extra_flags="$2"; shift 2 ;;
    -h|--help) sed -n '2,/^set -u/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_embedded_tests.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$repo" ] && [ -n "$build" ] || { echo "run_embedded_tests.sh: --repo and --build-dir are required" >&2; exit 2; }
repo="$(cd "$repo" && pwd)" || exit 2
mkdir -p "$build" && build="$(cd "$build" && pwd)" || exit 2
states="${states:-$repo/tests/embedded/states}"
tolerances="${tolerances:-$repo/tests/embedded/tolerances.cfg}"
[ -f "$tolerances" ] || tolerances="$harness/tolerances.cfg"

missing=""
for tool in cmake python3 arm-none-eabi-gcc arm-none-eabi-g++ arm-none-eabi-objdump qemu-system-arm; do
  command -v "$tool" >/dev/null 2>&1 || missing="$missing $tool"
done
if [ -n "$missing" ]; then
  echo "embedded: missing tools:$missing (apt-get install -y gcc-arm-none-eabi libnewlib-arm-none-eabi" \
       "libstdc++-arm-none-eabi-newlib qemu-system-arm)" >&2
  [ "$skip_missing" = 1 ] && { echo "embedded: skipped"; exit 77; }
  exit 1
fi

# Models: the given list, else every folder of generated/ with a mechgen_<m>.h.
models="$(printf '%s' "$models" | tr ',; ' '\n\n\n' | sed '/^$/d' | paste -sd ';' -)"
if [ -z "$models" ]; then
  models="$(cd "$repo/generated" 2>/dev/null && for d in */; do d="${d%/}"; ls "$d"/*_"$d".h >/dev/null 2>&1 && echo "$d"; done | paste -sd ';' -)"
fi
if [ -z "$models" ]; then
  echo "embedded: no models in $repo/generated: nothing to test"
  echo "embedded: 0 passed, 0 failed"
  exit 0
fi
echo "embedded: models: $models"

status=0
step() { echo; echo "== embedded: $*"; }
fail() { echo "FAIL embedded: $*"; status=1; }

# ---- 1. host program: input tables + host double reference ----------------------------------
step "1/6 host build and reference results"
host_ok=0
if cmake -S "$harness/host" -B "$build/host" -DMECHGEN_REPO_ROOT="$repo" -DMECHGEN_MODELS="$models" \
     >"$build/host-configure.log" 2>&1 &&
   cmake --build "$build/host" -j "$jobs" >"$build/host-build.log" 2>&1; then
  extra=()
  [ "$allow_missing" = 1 ] && extra+=(--allow-missing-states)
  [ -n "$max_rows" ] && extra+=(--max-rows "$max_rows")
  if "$build/host/mechgen_embedded_host" --states-dir "$states" --out-inputs "$build/inputs.c" \
       --out-expected "$build/host_results.txt" "${extra[@]}"; then
    host_ok=1
  else
    fail "host program could not build the input tables (above)"
  fi
else
  cat "$build/host-configure.log" "$build/host-build.log" 2>/dev/null | tail -40
  fail "host build failed (logs: $build/host-configure.log, $build/host-build.log)"
fi

# ---- 2. cross build ------------------------------------------------------------------------
step "2/6 cross build (arm-none-eabi, Cortex-M4F)"
inputs_arg=""
[ "$host_ok" = 1 ] && inputs_arg="$build/inputs.c"
target_ok=0
if cmake -S "$harness" -B "$build/target" -DCMAKE_TOOLCHAIN_FILE="$repo/cmake/toolchain-arm-none-eabi.cmake" \
     -DMECHGEN_REPO_ROOT="$repo" -DMECHGEN_MODELS="$models" -DMECHGEN_EMBEDDED_INPUTS="$inputs_arg" \
     -DMECHGEN_EMBEDDED_EXTRA_FLAGS="$extra_flags" \
     >"$build/target-configure.log" 2>&1 &&
   cmake --build "$build/target" -j "$jobs" >"$build/target-build.log" 2>&1; then
  target_ok=1
  echo "built $build/target/mechgen_qemu.elf and the kernels-only images"
else
  grep -E "error|Error|warning" "$build/target-configure.log" "$build/target-build.log" | head -40
  fail "cross build failed (logs: $build/target-configure.log, $build/target-build.log)"
fi

qemu() {
  timeout --kill-after=5 "$qemu_timeout" qemu-system-arm -M mps2-an386 -nographic -monitor none -serial null \
    -semihosting-config enable=on,target=native -kernel "$build/target/mechgen_qemu.elf" "$@" </dev/null
}

if [ "$target_ok" = 1 ]; then
  # ---- 3. the exit status really comes through (a failing run must fail the test) -----------
  step "3/6 QEMU exit-status self-test"
  qemu -append --selftest-fail >"$build/qemu_selftest.txt" 2>&1
  rc=$?
  if [ "$rc" = 1 ]; then echo "ok: a failing image makes QEMU exit 1"
  else fail "QEMU exited $rc for an image that returned 1 (semihosting exit status lost)"; fi

  # ---- 4. the run ------------------------------------------------------------------------
  step "4/6 QEMU run (mps2-an386)"
  start=$(date +%s%N)
  qemu >"$build/qemu_output.txt" 2>&1
  rc=$?
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  echo "QEMU exit status $rc after ${ms} ms; $(grep -c '^R ' "$build/qemu_output.txt") result lines in $build/qemu_output.txt"
  if [ "$rc" != 0 ]; then
    tail -15 "$build/qemu_output.txt"
    [ "$rc" = 124 ] && fail "QEMU timed out after ${qemu_timeout}s" || fail "QEMU run exited $rc"
  fi

  # ---- 5. comparison with the host ---------------------------------------------------------
  step "5/6 target vs host"
  if [ "$host_ok" = 1 ]; then
    python3 "$here/compare_results.py" --expected "$build/host_results.txt" --target "$build/qemu_output.txt" \
      --tolerances "$tolerances" || fail "target results differ from the host (above)"
  else
    fail "no host reference to compare with"
  fi

  # ---- 6. symbols of the kernels-only images ----------------------------------------------
  step "6/6 kernels-only images: forbidden symbols"
  python3 "$here/check_symbols.py" --build-dir "$build/target" || fail "forbidden symbols (above)"

  if [ "$measure" = 1 ]; then
    step "measurement"
    python3 "$here/measure_kernels.py" --build-dir "$build/target" --qemu-output "$build/qemu_output.txt" \
      | tee "$build/kernel_costs.md" || fail "measurement failed"
  fi
fi

echo
if [ "$status" = 0 ]; then echo "embedded: 1 passed, 0 failed"; else echo "embedded: 0 passed, 1 failed"; fi
exit "$status"
