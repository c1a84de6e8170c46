#!/usr/bin/env bash
# Regenerates docs/embedded.md: what the generated kernels cost on a Cortex-M4F and how much float
# loses against double, every number measured by this run.
#
#   scripts/embedded/report.sh [--build-dir DIR] [--mechgen PATH] [--out FILE] [--jobs N]
#
#   --build-dir DIR  scratch folder (${TMPDIR:-/tmp}/mechgen_embedded_report); nothing is written
#                    into the repository except --out
#   --mechgen PATH   the generator (default: built from this checkout into DIR/mechgen-build)
#   --out FILE       the report (<repo>/docs/embedded.md)
#
# What it runs (every command goes to DIR/commands.log, which the report lists):
#   1. `mechgen sample` input rows for every kernel (as the ctest test: --count 8 --seed 11);
#   2. variants of generated/: "params" (generated/ itself, the Params<T> kernels) and "bake"
#      (`mechgen generate --bake` into DIR), plus, only to check that the options build and run,
#      "prefixed" (--c-prefix acme --namespace acme::kin::<model>) and "bake_prefixed" (all three);
#   3. scripts/embedded/run_embedded_tests.sh for params and bake, each with the issue's flags and
#      with -fno-math-errno, and for the prefixed variants with -fno-math-errno;
#   4. the float-versus-double sweeps on the host (mechgen_float_sweep: `mechgen sample` states,
#      and the grids of tests/embedded/sweeps.cfg; mechgen_delta_print_sweep) and the delta's
#      print-volume sweep on the target (delta_print_sweep.elf in QEMU);
#   5. scripts/embedded/report.py: sizes, stacks, static and traced cycle estimates -> the report.
# Needs what run_embedded_tests.sh needs, plus the generator's build dependencies when --mechgen
# is not given. Exit status non-zero if any step failed (the report says which).
set -u -o pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${TMPDIR:-/tmp}/mechgen_embedded_report"
mechgen="" out="$repo/docs/embedded.md" jobs="$(nproc 2>/dev/null || echo 2)"
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build="$2"; shift 2 ;;
    --mechgen) mechgen="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,/^set -u/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "report.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
mkdir -p "$build" && build="$(cd "$build" && pwd)" || exit 2
log="$build/commands.log"
: >"$log"
status=0
# run CMD...: logs the command (repository and build paths shortened) and runs it
run() {
  local text="$*"
  [ -n "$mechgen" ] && text="${text//$mechgen /mechgen }"
  printf '%s\n' "$text" | sed "s|$build|\$BUILD|g; s|$repo/||g; s|$repo|.|g; s|  *| |g" >>"$log"
  "$@"
}
note() { echo "== report: $*" >&2; }

# ---- 1. the generator and the input rows ---------------------------------------------------------
if [ -z "$mechgen" ]; then
  note "building mechgen"
  run cmake -S "$repo" -B "$build/mechgen-build" -DMECHGEN_TESTS=OFF -DMECHGEN_BENCHMARKS=OFF \
    >"$build/mechgen-build.log" 2>&1 &&
    run cmake --build "$build/mechgen-build" -j "$jobs" --target mechgen >>"$build/mechgen-build.log" 2>&1 ||
    { echo "report.sh: could not build mechgen (log: $build/mechgen-build.log)" >&2; exit 1; }
  mechgen="$build/mechgen-build/generator/mechgen"
fi
models=$(cd "$repo/generated" && for d in */; do d="${d%/}"; [ -f "$d/mechgen_$d.h" ] && echo "$d"; done)
[ -n "$models" ] || { echo "report.sh: no models in $repo/generated" >&2; exit 1; }
note "models: $(echo $models)"
states="$build/states"
rm -rf "$states"
for m in $models; do
  run "$mechgen" sample "$repo/models/$m.yaml" --every-kernel "$states/$m" --count 8 --seed 11 \
    2>>"$build/sample.log" || { echo "report.sh: mechgen sample $m failed" >&2; status=1; }
done

# ---- 2. variants ---------------------------------------------------------------------------------
# A variant is a folder with generated/ (from `mechgen generate`) and links to runtime/, bench/
# and cmake/ (the cross toolchain file, cmake/toolchain-arm-none-eabi.cmake).
# The models that generated go to <variant>/models; a failure (model, options, the generator's
# message) to <variant>/failed.txt, for the report. @MODEL@ in an option is the model's name: each
# model needs a namespace of its own (two models' kernels in one namespace, linked into one
# image, break the one-definition rule).
failed=()
make_variant() {
  local name=$1; shift
  local dir="$build/variants/$name"
  rm -rf "$dir" && mkdir -p "$dir/generated"
  ln -s "$repo/runtime" "$dir/runtime"
  ln -s "$repo/bench" "$dir/bench"
  ln -s "$repo/cmake" "$dir/cmake"
  : >"$dir/models"
  : >"$dir/failed.txt"
  for m in $models; do
    if run "$mechgen" generate "$repo/models/$m.yaml" -o "$dir/generated" "${@//@MODEL@/$m}" >"$dir/generate-$m.log" 2>&1; then
      echo "$m" >>"$dir/models"
    else
      printf '%s\t%s\t%s\n' "$m" "$*" "$(grep -v '^mechgen: wrote' "$dir/generate-$m.log" | head -3 | tr '\t\n' '  ')" \
        >>"$dir/failed.txt"
      rm -rf "$dir/generated/$m"
      echo "report.sh: mechgen generate $* failed for $m (log: $dir/generate-$m.log)" >&2
      status=1
    fi
  done
  failed+=(--failed "$name=$dir/failed.txt")
}
make_variant bake --bake
make_variant prefixed --c-prefix acme --namespace acme::kin::@MODEL@
make_variant bake_prefixed --bake --c-prefix acme --namespace acme::kin::@MODEL@

# ---- 3. the embedded test and measurements per variant and flags ---------------------------------
model_list=$(echo $models | tr ' ' ',')
runs=()
embedded() {  # embedded NAME REPO FLAGS [MODELS-FILE]
  local name=$1 root=$2 flags=$3 model_list=$model_list
  [ -n "${4:-}" ] && model_list=$(paste -sd, "$4")
  [ -n "$model_list" ] || { echo "report.sh: no models for $name" >&2; status=1; return; }
  note "embedded test: $name"
  mkdir -p "$build/runs/$name"
  if run bash "$here/run_embedded_tests.sh" --repo "$root" --build-dir "$build/runs/$name" --models "$model_list" \
       --states-dir "$states" --extra-flags "$flags" --jobs "$jobs" >"$build/runs/$name/run.log" 2>&1; then
    runs+=(--run "$name=$build/runs/$name")
  else
    runs+=(--run "$name=$build/runs/$name")
    echo "report.sh: the embedded test failed for $name (log: $build/runs/$name/run.log)" >&2
    status=1
  fi
}
embedded params "$repo" ""
embedded params_nme "$repo" "-fno-math-errno"
embedded bake "$build/variants/bake" "" "$build/variants/bake/models"
embedded bake_nme "$build/variants/bake" "-fno-math-errno" "$build/variants/bake/models"
embedded prefixed_nme "$build/variants/prefixed" "-fno-math-errno" "$build/variants/prefixed/models"
embedded bake_prefixed_nme "$build/variants/bake_prefixed" "-fno-math-errno" "$build/variants/bake_prefixed/models"

# ---- 4. float versus double ----------------------------------------------------------------------
sweeps=()
mkdir -p "$build/sweeps"
for m in $models; do
  run "$mechgen" sample "$repo/models/$m.yaml" --count 2000 --seed 7 >"$build/sweeps/$m.sample.csv" 2>>"$build/sample.log" ||
    { echo "report.sh: mechgen sample $m failed" >&2; status=1; }
done
for variant in params bake; do
  host="$build/runs/${variant}_nme/host"
  [ -x "$host/mechgen_float_sweep" ] || { echo "report.sh: no $host/mechgen_float_sweep" >&2; status=1; continue; }
  for m in $models; do
    [ -f "$host/registry/registry_$m.c" ] || continue  # not in this variant
    f="$build/sweeps/$variant.$m.sample.tsv"
    run "$host/mechgen_float_sweep" --model "$m" --states "$build/sweeps/$m.sample.csv" >"$f" &&
      sweeps+=(--sweep "$variant:sample:$m=$f") || status=1
    grid_args=$(sed -n "s/^$m[[:space:]]\{1,\}//p" "$repo/tests/embedded/sweeps.cfg")
    if [ -n "$grid_args" ]; then
      f="$build/sweeps/$variant.$m.grid.tsv"
      # shellcheck disable=SC2086
      run "$host/mechgen_float_sweep" --model "$m" $grid_args >"$f" && sweeps+=(--sweep "$variant:grid:$m=$f") ||
        status=1
    fi
  done
  if [ -x "$host/mechgen_delta_print_sweep" ]; then
    f="$build/sweeps/$variant.delta_print.host.tsv"
    run "$host/mechgen_delta_print_sweep" >"$f" && sweeps+=(--delta "$variant:host=$f") || status=1
  fi
  elf="$build/runs/${variant}_nme/target/delta_print_sweep.elf"
  if [ -f "$elf" ]; then
    note "delta print-volume sweep on QEMU: $variant"
    f="$build/sweeps/$variant.delta_print.target.txt"
    run timeout 900 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial null \
      -semihosting-config enable=on,target=native -kernel "$elf" </dev/null >"$f" 2>&1 &&
      sweeps+=(--delta "$variant:target=$f") || { echo "report.sh: target sweep failed ($f)" >&2; status=1; }
  fi
done

# ---- 5. the report ---------------------------------------------------------------------------------
note "measuring and writing $out"
printf '%s\n' "python3 scripts/embedded/report.py ... --out ${out#$repo/}" >>"$log"
python3 "$here/report.py" --repo "$repo" --mechgen "$mechgen" --commands "$log" --out "$out" \
  "${runs[@]}" "${sweeps[@]}" "${failed[@]}" || status=1
[ "$status" = 0 ] && note "done: $out" || note "done with failures (above): $out"
exit "$status"
