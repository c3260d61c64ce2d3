#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer (+ float-cast-overflow, clang) build of the loader, parser and renderer tests (and
# the corridor binary for the command-line bad-input test) and the scene module's tests, run with
# ctest -L 'io|renderer|scene-unit|reading-unit'. The
# renderer tests cover the ray kernels' unaligned 4-byte gradient loads and table lookups. Only those
# targets are built, without the viewer, to stay within a few minutes on 2 cores.
# Usage: scripts/ci-sanitize.sh   env: BUILD (default build-sanitize), JOBS (default 2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-sanitize}
JOBS=${JOBS:-2}
# clang, with -fsanitize=float-cast-overflow on top of CORRIDOR_SANITIZE's ASan + UBSan (which does
# not include it): a NaN or huge double converted to an integer is reported, not silently wrapped.
# Debug keeps assertions; -O1 (the optimisation ASan's documentation recommends) keeps the Debug
# tests' transfer-table builds and renders from dominating the stage's time.
CXX=${CXX:-clang++} cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCORRIDOR_SANITIZE=ON \
  -DCORRIDOR_BUILD_VIEWER=OFF "-DCMAKE_CXX_FLAGS_DEBUG=-g -O1" \
  "-DCMAKE_CXX_FLAGS=-fsanitize=float-cast-overflow -fno-sanitize-recover=float-cast-overflow" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=float-cast-overflow" > "$BUILD.configure.log" 2>&1 ||
  { cat "$BUILD.configure.log"; exit 1; }
ninja -C "$BUILD" -j "$JOBS" corridor_parser_tests corridor_io_tests corridor_renderer_tests corridor_scene_tests \
  corridor_reading_tests corridor
# VTK and GDCM are not instrumented; their one-time allocations are not ours to report as leaks.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_odr_violation=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan-suppressions.txt}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$BUILD"
ctest -L 'io|renderer|scene-unit|reading-unit' --output-on-failure -j "$JOBS" --timeout 600
