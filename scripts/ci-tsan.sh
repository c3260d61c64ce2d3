#!/usr/bin/env bash
# ThreadSanitizer build of the viewer's thread-using core (the render worker thread, the scan loader
# thread, Auto mode) with the renderer it drives, run over the viewer's unit and scan-loading tests.
# TBB is not instrumented, so it runs on one thread here (tests/support/tsan_serial_tbb.cpp); the
# project's own threads still run concurrently.
# Usage: scripts/ci-tsan.sh   env: BUILD (default build-tsan), JOBS (default 2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-tsan}
JOBS=${JOBS:-2}
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCORRIDOR_TSAN=ON \
  > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
ninja -C "$BUILD" -j "$JOBS" corridor_viewer_unit_tests corridor_viewer_scan_tests
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
cd "$BUILD"
# The chest-CT end-to-end load is left to the main stage: under TSan with TBB on one thread it
# outlasts its own load timeout.
ctest -L 'viewer-unit|viewer-scan' -E 'ChestCt' --output-on-failure -j "$JOBS" --timeout 600
