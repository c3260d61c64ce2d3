#!/usr/bin/env bash
# Installs the Debian packages, builds Release, and runs the whole test suite (ctest), then the
# sanitizer and fuzzing stages when they exist. Exit status is non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
BUILD=${CORRIDOR_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j "$(nproc)"
./scripts/check-test-labels.sh "$BUILD"
start=$SECONDS
ctest --test-dir "$BUILD" --output-on-failure -j "$(nproc)" --timeout 600
echo "ctest stage: $((SECONDS - start)) s"
start=$SECONDS
./scripts/ci-sanitize.sh
echo "sanitizer stage: $((SECONDS - start)) s"
start=$SECONDS
./scripts/ci-fuzz.sh 20
echo "fuzzing stage: $((SECONDS - start)) s"
echo "all test stages passed"
