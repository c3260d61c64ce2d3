#!/usr/bin/env bash
# Checks the test filters CI uses against the labels docs/tests.md advertises (its "Advertised labels:"
# line) and the tests the build holds:
# - every advertised label selects a test (labels are matched as ctest does: `ctest -L` takes a regular
#   expression, so `-L unit` selects the label `viewer-unit`);
# - every label a CI script filters on (`ctest -L`/`-LE` in .ci/run, scripts/ci-*.sh, scripts/run-tests.sh,
#   alternatives split at '|') is advertised;
# - every test-name filter they use (`-R`/`-E`) matches a test, so no exclusion or selection is stale;
# - scripts/run-tests.sh (what .ci/run runs) runs this check.
# Usage: scripts/check-test-labels.sh BUILD_DIR
set -euo pipefail
build=${1:?usage: check-test-labels.sh BUILD_DIR}
root=$(cd "$(dirname "$0")/.." && pwd)
status=0
fail() { echo "label check: $*" >&2; status=1; }

read -r -a advertised <<< "$(sed -n 's/^Advertised labels: //p' "$root/docs/tests.md" | tr -d '`')"
[ "${#advertised[@]}" -gt 0 ] || { echo "label check: no 'Advertised labels:' line in docs/tests.md" >&2; exit 1; }

count_tests() {  # ctest selection arguments -> number of tests selected in the build
  ctest --test-dir "$build" -N "$@" | sed -n 's/^Total Tests: //p'
}

for label in "${advertised[@]}"; do
  count=$(count_tests -L "$label")
  if [ "${count:-0}" -eq 0 ]; then
    fail "ctest -L $label selects no test"
  else
    echo "label check: ctest -L $label selects $count tests"
  fi
done

# The CI scripts' ctest lines (continuations joined, comments left out), then their filter arguments.
ci_files=("$root/.ci/run" "$root"/scripts/ci-*.sh "$root/scripts/run-tests.sh")
filters=$(for f in "${ci_files[@]}"; do
  sed -e ':a' -e '/\\$/N; s/\\\n//; ta' "$f" | grep -v '^[[:space:]]*#' | grep -E '(^|[[:space:]])ctest[[:space:]]' |
    grep -oE "[[:space:]](-L|-LE|-R|-E|--label-regex|--label-exclude|--tests-regex|--exclude-regex)[ =]('[^']*'|\"[^\"]*\"|[^[:space:]'\"]+)" |
    sed -e 's/^[[:space:]]*//' -e "s|^|${f#"$root"/} |" || true
done)
while read -r file option value; do
  [ -n "${file:-}" ] || continue
  value=${value#[\'\"]}
  value=${value%[\'\"]}
  case "$option" in
    -L | -LE | --label-regex | --label-exclude)
      IFS='|' read -r -a labels <<< "$value"
      echo "label check: $file: $option '$value'"
      for label in "${labels[@]}"; do
        case " ${advertised[*]} " in
          *" $label "*) ;;
          *) fail "$file filters on label '$label' ($option '$value'), which docs/tests.md does not advertise" ;;
        esac
      done ;;
    *)
      count=$(count_tests -R "$value")
      if [ "${count:-0}" -eq 0 ]; then
        fail "$file: test-name filter $option '$value' matches no test"
      else
        echo "label check: $file: $option '$value' matches $count tests"
      fi ;;
  esac
done <<< "$filters"

grep -q 'scripts/check-test-labels.sh' "$root/scripts/run-tests.sh" ||
  fail "scripts/run-tests.sh does not run scripts/check-test-labels.sh"
exit $status
