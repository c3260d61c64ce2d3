#!/bin/sh
# The findings demonstration end to end: docs/reading/finding_demo.events run in the reading layout on
# the built-in phantom leaves a session with one measured, pedunculated finding and the study at C2;
# `corridor findings` on that session writes the HTML, its images and a JSON with every key the
# report promises (docs/reading/findings_report.md).
# Usage: finding_demo_test.sh CORRIDOR REPO_ROOT OUT_DIR
set -eu
corridor=$1 root=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
session=$out/demo.json
"$corridor" screenshot --phantom colon --reading --session "$session" --window 1024x640 \
  --camera 129.82,53.13,104.26 --look 118.05,45.97,108.15 --up 0,0,1 \
  --script "$root/docs/reading/finding_demo.events" --grab "$out/demo.png" --threads 2
test -f "$session" || { echo "FAIL: the script left no session"; exit 1; }
grep -q '"morphology": "pedunculated"' "$session" || { echo "FAIL: no pedunculated finding in the session"; exit 1; }
grep -q '"c_rads": "C2"' "$session" || { echo "FAIL: the study is not C2"; exit 1; }
grep -Eq '"size_mm": [1-9]' "$session" || { echo "FAIL: the finding was not measured"; exit 1; }
"$corridor" findings "$session" --html "$out/demo-report.html" --json "$out/demo-report.json" --size 128 --threads 2
json=$out/demo-report.json
for key in findings segment distance_from_rectum_mm size_mm morphology c_rads images view_3d slice_2d study bookmarks \
           patient_frame e_rads; do
  grep -q "\"$key\"" "$json" || { echo "FAIL: $json has no \"$key\""; exit 1; }
done
grep -Eq '"segment": "(rectum|sigmoid|descending|splenic flexure|transverse|hepatic flexure|ascending|cecum)"' "$json" ||
  { echo "FAIL: the finding has no colon segment"; exit 1; }
grep -Eq '"distance_from_rectum_mm": [0-9]' "$json" || { echo "FAIL: no distance from the rectum"; exit 1; }
for image in $(grep -E '"(view_3d|slice_2d)":' "$json" | sed 's/.*: "\(.*\)".*/\1/'); do
  test -s "$image" || { echo "FAIL: image $image does not exist"; exit 1; }
done
grep -q 'report-finding-1-3d.png' "$out/demo-report.html" || { echo "FAIL: the page does not show its images"; exit 1; }
# A damaged copy of the session is refused with one line, exit 2, nothing written.
sed 's/"pedunculated"/"polypoid"/' "$session" > "$out/damaged.json"
set +e
"$corridor" findings "$out/damaged.json" --html "$out/damaged.html" > "$out/damaged.log" 2>&1
status=$?
set -e
test $status -eq 2 || { echo "FAIL: a damaged session exited $status"; exit 1; }
test "$(wc -l < "$out/damaged.log")" -eq 1 || { echo "FAIL: more than one line for a damaged session"; cat "$out/damaged.log"; exit 1; }
grep -q "morphology must be" "$out/damaged.log" || { cat "$out/damaged.log"; exit 1; }
test ! -e "$out/damaged.html" || { echo "FAIL: a report was written for a damaged session"; exit 1; }
# A session of another scan (its voxel hash changed) is refused before anything is written.
sed 's/"voxel_hash": "[0-9a-f]*"/"voxel_hash": "0123456789abcdef"/' "$session" > "$out/other.json"
set +e
"$corridor" findings "$out/other.json" --html "$out/other.html" > "$out/other.log" 2>&1
status=$?
set -e
test $status -eq 2 || { echo "FAIL: another scan's session exited $status"; cat "$out/other.log"; exit 1; }
grep -q "^corridor: error: session file '.*other.json': .*no report written" "$out/other.log" ||
  { cat "$out/other.log"; exit 1; }
test "$(wc -l < "$out/other.log")" -eq 1 || { echo "FAIL: more than one line"; cat "$out/other.log"; exit 1; }
test ! -e "$out/other.html" || { echo "FAIL: a report was written for another scan's session"; exit 1; }
echo "finding demo: $(grep -E '"segment"' "$json" | head -1 | sed 's/^ *//') $(grep -E '"distance_from_rectum_mm"' "$json" | head -1 | sed 's/^ *//')"
