#!/usr/bin/env bash
# Installs the Debian packages, builds Release, and runs the whole test suite (ctest), then the
# sanitizer and fuzzing stages when they exist. Exit status is non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
BUILD=${CORRIDOR_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j "$(nproc)"
ctest --test-dir "$BUILD" --output-on-failure -j "$(nproc)" --timeout 600
[ -x scripts/ci-sanitize.sh ] && ./scripts/ci-sanitize.sh
[ -x scripts/ci-fuzz.sh ] && ./scripts/ci-fuzz.sh
echo "all test stages passed"
