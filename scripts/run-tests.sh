#!/usr/bin/env bash
# Installs the Debian packages, builds Release, and runs the whole test suite: the format check,
# ctest (after checking that every advertised label selects a test), clang-tidy, then the
# sanitizer (ASan/UBSan), ThreadSanitizer and fuzzing stages. Exit status is non-zero on any failure.
# Under CI (CI=true) compiler warnings are errors.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
stage() { echo "$1 stage: $((SECONDS - start)) s"; }
start=$SECONDS
./scripts/check-format.sh
stage format
BUILD=${CORRIDOR_BUILD_DIR:-build}
WERROR=OFF
[ "${CI:-}" = "true" ] && WERROR=ON
start=$SECONDS
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCORRIDOR_WERROR=$WERROR
cmake --build "$BUILD" -j "$(nproc)"
stage build
./scripts/check-test-labels.sh "$BUILD"
start=$SECONDS
ctest --test-dir "$BUILD" --output-on-failure -j "$(nproc)" --timeout 600
stage ctest
start=$SECONDS
./scripts/ci-tidy.sh "$BUILD"
stage clang-tidy
start=$SECONDS
./scripts/ci-sanitize.sh
stage sanitizer
start=$SECONDS
./scripts/ci-tsan.sh
stage thread-sanitizer
start=$SECONDS
./scripts/ci-fuzz.sh 12
stage fuzzing
echo "all test stages passed"
