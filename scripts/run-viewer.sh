#!/usr/bin/env bash
# Installs the Debian packages, builds Release, and runs the main job: the viewer on the built-in
# synthetic colon. Without a display (or a viewer build) it flies through headless instead and writes
# PNG frames to out/flythrough/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
BUILD=${CORRIDOR_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j "$(nproc)" --target corridor
if [ -n "${DISPLAY:-}" ] && "$BUILD/app/corridor" view --help >/dev/null 2>&1; then
  exec "$BUILD/app/corridor" view "$@"
fi
echo "no display: headless fly-through of the synthetic colon to out/flythrough/"
exec "$BUILD/app/corridor" flythrough --phantom colon --frames 24 -o out/flythrough "$@"
