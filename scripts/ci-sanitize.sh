#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer (+ float-cast-overflow, clang) build of the loader, parser and renderer tests
# and the scene module's tests, run with
# ctest -L 'io|renderer|scene-unit|reading-unit'. The
# renderer tests cover the ray kernels' unaligned 4-byte gradient loads and table lookups; every lane
# of every packet gather is checked against ASan's shadow memory (CORRIDOR_CHECK_GATHERS), on the SSE4,
# AVX2 and AVX-512 packets this build compiles (not Highway's EMU128 fallback: renderer/CMakeLists.txt). Only those
# targets are built, without the viewer, to stay within a few minutes on 2 cores. The build directory
# (scripts/configure-asan.sh) is the one the fuzz stage builds its targets in afterwards.
# Usage: scripts/ci-sanitize.sh   env: BUILD (default build-sanitize), JOBS (default 2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-$ROOT/build-sanitize}
JOBS=${JOBS:-2}
start=$SECONDS
"$ROOT/scripts/configure-asan.sh" "$BUILD"
ninja -C "$BUILD" -j "$JOBS" corridor_parser_tests corridor_io_tests corridor_renderer_tests corridor_scene_tests \
  corridor_reading_tests
echo "sanitizer build: $((SECONDS - start)) s"
# VTK and GDCM are not instrumented; their one-time allocations are not ours to report as leaks.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_odr_violation=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan-suppressions.txt}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$BUILD"
start=$SECONDS
# The three colon-path cases on whole phantoms (31 s of one core under ASan) and the supine-prone pair of
# whole phantoms run in the Release ctest stage;
# the colon path's other cases run here. The three command-line scripts (corridor_cli_bad_input,
# corridor_cli_segments, corridor_cli_durability) run in the Release stage only, so the corridor binary is
# not built here: the readers, the durable writer and the session reader they reach run here through the
# io and reading gtests, and under the fuzzers. The segment naming of the phantom's polyps (the same
# whole-phantom path search) runs in the Release stage only, too.
ctest -L 'io|renderer|scene-unit|reading-unit' --output-on-failure -j "$JOBS" --timeout 600 \
  -E '^ColonPath\.(PhantomRunsRectumToCecumAndLeavesTheGasPocketOut|ACollapsedSectionSplitsTheColonAndTheGapIsJumped|CleansedTaggedPhantomIsJoinedAcrossItsCollapsedSection)$|^SupineProne\.|^ColonSegments\.EachPhantomPolypIsNamedAsItsConstructionSays$|^corridor_cli_(bad_input|segments|durability)$'
echo "sanitizer tests: $((SECONDS - start)) s"
