#!/usr/bin/env bash
# Memory soak of the viewer commands (issue 13): runs one and samples its resident memory every few
# seconds, then prints the samples and the growth after the first sample taken once warm-up is over.
# Exit status 1 when it grew by more than the tolerance (default 10 MB). A benchmark, not a test.
# Usage: scripts/soak-memory.sh screenshot [virtual-seconds (600)]
#        scripts/soak-memory.sh view [real-seconds (600)]        (needs a display or xvfb-run)
# env: CORRIDOR (default build/app/corridor), SAMPLE_S (5), WARMUP_S (10), TOLERANCE_MB (10)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CORRIDOR=${CORRIDOR:-$ROOT/build/app/corridor}
MODE=${1:-screenshot}
SECONDS_RUN=${2:-600}
SAMPLE_S=${SAMPLE_S:-5}
WARMUP_S=${WARMUP_S:-10}
TOLERANCE_MB=${TOLERANCE_MB:-10}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
case "$MODE" in
  screenshot) cmd=("$CORRIDOR" screenshot --phantom colon --autopilot --seconds "$SECONDS_RUN" --grab "$out/last.png") ;;
  view)
    cmd=("$CORRIDOR" view --phantom colon --autopilot --seconds "$SECONDS_RUN")
    [ -z "${DISPLAY:-}" ] && cmd=(xvfb-run -a "${cmd[@]}") ;;
  *) echo "usage: $0 screenshot|view [seconds]" >&2; exit 2 ;;
esac
"${cmd[@]}" > "$out/stdout" 2> "$out/stderr" &
runner=$!
sleep 1
# The corridor process itself (xvfb-run starts it as a child).
pid=$(pgrep -n -P "$runner" -x corridor || echo "$runner")
start=$SECONDS
baseline=""
max=0
while kill -0 "$pid" 2> /dev/null; do
  rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2> /dev/null || echo "")
  [ -z "$rss" ] && break
  elapsed=$((SECONDS - start))
  echo "t=${elapsed}s rss=$((rss / 1024)) MB"
  if [ "$elapsed" -ge "$WARMUP_S" ]; then
    [ -z "$baseline" ] && baseline=$rss
    [ "$rss" -gt "$max" ] && max=$rss
  fi
  sleep "$SAMPLE_S"
done
wait "$runner" || { echo "corridor $MODE failed:"; cat "$out/stderr"; exit 1; }
if [ -z "$baseline" ]; then echo "run too short to measure after ${WARMUP_S}s of warm-up"; exit 0; fi
growth=$(((max - baseline) / 1024))
echo "$MODE ${SECONDS_RUN}s: resident $((baseline / 1024)) MB after warm-up, at most $((max / 1024)) MB: growth ${growth} MB (tolerance ${TOLERANCE_MB} MB)"
[ "$growth" -le "$TOLERANCE_MB" ]
