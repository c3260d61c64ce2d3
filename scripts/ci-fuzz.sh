#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan incl. float-cast-overflow) and runs each for
# a bounded time (at most 20000 inputs, fixed seed 1, so a CI run repeats what was run before it
# landed rather than exploring anew), starting from the seed corpus in fuzz/corpus/. Fails on the first crash, leak, UB
# report, timeout or allocation over the RSS limit; the crashing input is left in $BUILD/crashes/.
# Targets: the transfer-function, path and volume-header parsers, the whole volume loader on
# in-memory files of every format (DICOM through a temporary directory), the command line, and reading
# sessions (JSON).
# The targets build in the sanitizer stage's directory (scripts/configure-asan.sh), so the libraries
# they link (renderer, io, app core; ASan + UBSan instrumented) are the ones that stage already built.
# Each fuzzer is one process on one core: JOBS of them run at once, each with its own time budget.
# Usage: scripts/ci-fuzz.sh [seconds-per-target (default 25)]
#   env: BUILD (default build-sanitize), JOBS (2), FUZZ_TARGETS (space-separated subset; default all six)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SECONDS_EACH=${1:-25}
BUILD=${BUILD:-$ROOT/build-sanitize}
JOBS=${JOBS:-2}
read -r -a TARGETS <<< "${FUZZ_TARGETS:-fuzz_transfer_function fuzz_path_file fuzz_volume_header fuzz_load_volume fuzz_command_line fuzz_session_file}"
start=$SECONDS
"$ROOT/scripts/configure-asan.sh" "$BUILD"
ninja -C "$BUILD" -j "$JOBS" "${TARGETS[@]}"
echo "fuzz build: $((SECONDS - start)) s"
mkdir -p "$BUILD/crashes"
# VTK and GDCM are not instrumented; their one-time allocations are not ours to report as leaks.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan-suppressions.txt}
fuzz_one() {  # runs one target; its exit status is the fuzzer's
  local target=$1 corpus="$BUILD/fuzz-corpus/${1#fuzz_}"
  mkdir -p "$corpus"
  cp -n "$ROOT/fuzz/corpus/${target#fuzz_}/"* "$corpus/" 2>/dev/null || true
  "$BUILD/fuzz/$target" -max_total_time="$SECONDS_EACH" -seed=1 -runs=20000 -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$BUILD/crashes/$target-" -print_final_stats=1 "$corpus" 2> "$BUILD/$target.log"
}
start=$SECONDS
declare -A pid_of
for target in "${TARGETS[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || true; done
  echo "== $target for ${SECONDS_EACH}s"
  fuzz_one "$target" &
  pid_of[$target]=$!
done
status=0
for target in "${TARGETS[@]}"; do
  if ! wait "${pid_of[$target]}"; then
    echo "FAIL: $target found a problem:"; tail -40 "$BUILD/$target.log"; status=1
  else
    echo "== $target"
    grep -E "^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)" "$BUILD/$target.log" || tail -3 "$BUILD/$target.log"
  fi
done
echo "fuzz runs: $((SECONDS - start)) s"
exit $status
