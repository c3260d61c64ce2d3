#!/usr/bin/env bash
# corridor on bad input: exit status 2, exactly one "corridor: error:" line naming the file, no core.
set -u
corridor="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
printf 'NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nElementDataFile = LOCAL\nxx' > "$dir/short.mha"
printf 'NDims = 3\nDimSize = 100000 100000 100000\nElementType = MET_SHORT\nElementDataFile = LOCAL\n' > "$dir/huge.mha"
mkdir "$dir/empty"
printf -- '-1000 0 0 0 0\n-500 0.5 x 1 1\n' > "$dir/bad.tf"
printf '1 2 3\n4 5\n' > "$dir/bad_path.txt"
fail=0
check() {  # expected-name, args...
  local name="$1"; shift
  "$corridor" "$@" > "$dir/out" 2> "$dir/err"
  local status=$?
  local lines
  lines=$(grep -c '^corridor: error:' "$dir/err")
  if [ "$status" -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -q "$name" "$dir/err"; then
    echo "FAIL: corridor $* -> status $status, stderr:"; cat "$dir/err"; fail=1
  else
    echo "ok: $(cat "$dir/err")"
  fi
}
check short.mha render "$dir/short.mha" --camera 0,0,0 --look 1,0,0 -o "$dir/x.png"
check huge.mha render "$dir/huge.mha" --camera 0,0,0 --look 1,0,0 -o "$dir/x.png"
check empty render "$dir/empty" --camera 0,0,0 --look 1,0,0 -o "$dir/x.png"
check missing.nii centerline "$dir/missing.nii" -o "$dir/p.txt"
check bad.tf render --phantom colon --dims 32x32x32 --tf "$dir/bad.tf" --camera 0,0,0 --look 1,0,0 -o "$dir/x.png"
check bad_path.txt bench --phantom colon --dims 32x32x32 --path "$dir/bad_path.txt" --frames 1
exit $fail
