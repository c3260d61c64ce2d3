#!/usr/bin/env bash
# corridor segments through the binary: the phantom's two gas segments as a table and as JSON (exit 0);
# bad input gives one error line and exit 2.
set -u
corridor="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
"$corridor" phantom colon --dims 125x75x100 -o "$dir/p.mha" > /dev/null || { echo "FAIL: phantom"; exit 1; }
"$corridor" segments "$dir/p.mha" --json "$dir/s.json" > "$dir/out" 2> "$dir/err"
status=$?
cat "$dir/out"
if [ "$status" -ne 0 ]; then echo "FAIL: segments exit $status"; cat "$dir/err"; fail=1; fi
grep -q "2 gas segments" "$dir/out" || { echo "FAIL: expected 2 gas segments"; fail=1; }
n=$(grep -c '"volume_ml"' "$dir/s.json")
[ "$n" -eq 2 ] || { echo "FAIL: $n segments in the JSON"; fail=1; }
grep -q '"seed"' "$dir/s.json" && grep -q '"length_mm"' "$dir/s.json" || { echo "FAIL: JSON fields"; fail=1; }
check_refused() {  # args...
  "$corridor" "$@" > "$dir/out" 2> "$dir/err"
  local status=$? lines
  lines=$(grep -c '^corridor: error:' "$dir/err")
  if [ "$status" -ne 2 ] || [ "$lines" -ne 1 ]; then
    echo "FAIL: corridor $* -> status $status, stderr:"; cat "$dir/err"; fail=1
  else
    echo "ok: $(cat "$dir/err")"
  fi
}
check_refused segments "$dir/missing.mha"
check_refused segments "$dir/p.mha" --min-ml -1
check_refused phantom colon --dims 64x64x64 --spacing 1x1x1 -o "$dir/small.mha"
check_refused phantom colon --spacing 0.65x0.65 -o "$dir/x.mha"
exit $fail
