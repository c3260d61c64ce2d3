#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer (+ float-cast-overflow, clang) run of the reading unit
# tests (corridor_reading_tests: slices, overlays, picking, sessions, coverage; label reading-unit), with
# the same flags as scripts/ci-sanitize.sh. A tree of its own: the reading library lives under ui/, so
# this one is configured with the viewer (scripts/ci-sanitize.sh's is not), but only the reading unit
# tests are built. About 3 min of build from a primed ccache and 3 min of tests on 2 busy cores.
# Usage: scripts/ci-sanitize-reading.sh   env: BUILD (default build-asan), JOBS (default 2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-asan}
JOBS=${JOBS:-2}
CXX=${CXX:-clang++} cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCORRIDOR_SANITIZE=ON \
  "-DCMAKE_CXX_FLAGS=-fsanitize=float-cast-overflow -fno-sanitize-recover=float-cast-overflow" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=float-cast-overflow" > "$BUILD.configure.log" 2>&1 ||
  { cat "$BUILD.configure.log"; exit 1; }
ninja -C "$BUILD" -j "$JOBS" corridor_reading_tests
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_odr_violation=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan-suppressions.txt}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$BUILD"
ctest -L reading-unit --output-on-failure -j "$JOBS" --timeout 600
