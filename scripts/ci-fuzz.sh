#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan incl. float-cast-overflow) and runs each for
# a bounded time (at most 20000 inputs, fixed seed 1, so a CI run repeats what was run before it
# landed rather than exploring anew), starting from the seed corpus in fuzz/corpus/. Fails on the first crash, leak, UB
# report, timeout or allocation over the RSS limit; the crashing input is left in $BUILD/crashes/.
# Targets: the transfer-function, path and volume-header parsers, the whole volume loader on
# in-memory files of every format (DICOM through a temporary directory), and the command line.
# Usage: scripts/ci-fuzz.sh [seconds-per-target (default 25)]   env: BUILD (default build-fuzz), JOBS (2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SECONDS_EACH=${1:-25}
BUILD=${BUILD:-$ROOT/build-fuzz}
JOBS=${JOBS:-2}
TARGETS=(fuzz_transfer_function fuzz_path_file fuzz_volume_header fuzz_load_volume fuzz_command_line)
CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCORRIDOR_FUZZ=ON \
  -DCORRIDOR_BUILD_VIEWER=OFF -DCORRIDOR_BUILD_TESTS=OFF > "$BUILD.configure.log" 2>&1 ||
  { cat "$BUILD.configure.log"; exit 1; }
ninja -C "$BUILD" -j "$JOBS" "${TARGETS[@]}"
mkdir -p "$BUILD/crashes"
# VTK and GDCM are not instrumented; their one-time allocations are not ours to report as leaks.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan-suppressions.txt}
status=0
for target in "${TARGETS[@]}"; do
  corpus="$BUILD/corpus/${target#fuzz_}"
  mkdir -p "$corpus"
  cp -n "$ROOT/fuzz/corpus/${target#fuzz_}/"* "$corpus/" 2>/dev/null || true
  echo "== $target for ${SECONDS_EACH}s"
  if ! "$BUILD/fuzz/$target" -max_total_time="$SECONDS_EACH" -seed=1 -runs=20000 -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$BUILD/crashes/$target-" -print_final_stats=1 "$corpus" 2> "$BUILD/$target.log"; then
    echo "FAIL: $target found a problem:"; tail -40 "$BUILD/$target.log"; status=1
  else
    grep -E "^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)" "$BUILD/$target.log" || tail -3 "$BUILD/$target.log"
  fi
done
exit $status
