#!/usr/bin/env bash
# Configures the one clang ASan + UBSan (+ float-cast-overflow) build that both the sanitizer stage
# (scripts/ci-sanitize.sh: the tests) and the fuzz stage (scripts/ci-fuzz.sh: the libFuzzer targets)
# build in, so CI configures and compiles the shared libraries once. The viewer is off.
# Debug keeps assertions; -O1 (the optimisation ASan's documentation recommends) keeps the Debug
# tests' transfer-table builds and renders from dominating the stage's time.
# float-cast-overflow is not part of CORRIDOR_SANITIZE's -fsanitize=undefined: with it a NaN or huge
# double converted to an integer is reported, not silently wrapped.
# Usage: scripts/configure-asan.sh BUILD_DIR   (the cmake output goes to BUILD_DIR.configure.log)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:?usage: configure-asan.sh BUILD_DIR}
CXX=${CXX:-clang++} cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCORRIDOR_SANITIZE=ON \
  -DCORRIDOR_FUZZ=ON -DCORRIDOR_BUILD_VIEWER=OFF "-DCMAKE_CXX_FLAGS_DEBUG=-g -O1" \
  "-DCMAKE_CXX_FLAGS=-fsanitize=float-cast-overflow -fno-sanitize-recover=float-cast-overflow" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=float-cast-overflow" > "$BUILD.configure.log" 2>&1 ||
  { cat "$BUILD.configure.log"; exit 1; }
