#!/usr/bin/env bash
# Fuzz the loader (and derive() on what loads) with libFuzzer + ASan + UBSan.
#   scripts/fuzz/run.sh [SECONDS] [extra libFuzzer flags...]
# Builds build-fuzz/ with clang++-14, runs on a scratch copy of tests/fuzz/corpus/ (the committed
# seeds stay as they are), and prints the executions. Findings land in build-fuzz/findings/;
# each one fixed becomes a file in tests/models/hostile/. MECHGEN_FUZZ_LOADER_ONLY=1 skips derive().
# A unit is a hang after 30 s: derive() of the deepest definition chains the limits admit takes
# about 1 s in Release and up to 24 s under ASan on a loaded 2-core machine.
set -euo pipefail
seconds=${1:-60}
shift || true
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$root/build-fuzz
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DMECHGEN_TESTS=ON -DMECHGEN_FUZZ=ON -DMECHGEN_BENCHMARKS=OFF -DMECHGEN_EMBEDDED_TESTS=OFF >/dev/null
cmake --build "$build" --target fuzz_loader -j2
mkdir -p "$build/corpus" "$build/findings"
cp -n "$root"/tests/fuzz/corpus/* "$build/corpus/" 2>/dev/null || true
# CLN's static caches are never freed: no leak detection
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
"$build/tests/fuzz_loader" "$build/corpus" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 \
  -max_len=8192 -artifact_prefix="$build/findings/" -print_final_stats=1 "$@" 2>&1 | tee "$build/fuzz.log" |
  grep -E "^#[0-9]+ +(INITED|DONE|pulse)|stat::|ERROR|SUMMARY|Test unit written|deadly|timeout" || true
echo "findings: $(ls "$build/findings" | wc -l) (in $build/findings)"
