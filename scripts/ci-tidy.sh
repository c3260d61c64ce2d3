#!/usr/bin/env bash
# clang-tidy over the project's own sources with the check list in .clang-tidy (warnings are
# errors). Needs a configured build directory for compile_commands.json.
# Usage: scripts/ci-tidy.sh BUILD_DIR   env: JOBS (default 2)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:?usage: ci-tidy.sh BUILD_DIR}
JOBS=${JOBS:-2}
cd "$ROOT"
mapfile -t sources < <(git ls-files 'renderer/*.cpp' 'io/*.cpp' 'ui/*.cpp' 'app/*.cpp' | grep -v imgui_impl_opengl3_custom)
run-clang-tidy -quiet -p "$BUILD" -j "$JOBS" "${sources[@]}" > "$BUILD/clang-tidy.log" 2>&1 || {
  grep -E "warning:|error:" "$BUILD/clang-tidy.log" | sort -u | head -50
  echo "clang-tidy: findings above (full log: $BUILD/clang-tidy.log)" >&2
  exit 1
}
echo "clang-tidy: ${#sources[@]} files, no findings"
