#!/usr/bin/env bash
# coverage/run.sh - gcc --coverage build, the whole ctest suite (fuzz replay
# included), an lcov/genhtml report of src/ with line, function and branch
# coverage, and a one-line summary on stdout.  Fails when coverage falls
# below coverage/thresholds.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
# shellcheck source=coverage/thresholds
. coverage/thresholds
build=$root/build-coverage
rc=(--rc lcov_branch_coverage=1)

cmake --preset coverage >/dev/null
cmake --build --preset coverage >/dev/null
# stale .gcda files from an earlier run would break geninfo
lcov --quiet --zerocounters --directory "$build"
ctest --preset coverage >"$build/ctest.log" 2>&1 || { tail -n 30 "$build/ctest.log"; exit 1; }
lcov --quiet "${rc[@]}" --capture --directory "$build" --output-file "$build/all.info" 2>"$build/geninfo.log"
lcov --quiet "${rc[@]}" --extract "$build/all.info" "$root/src/*" --output-file "$build/src.info"
genhtml --quiet "${rc[@]}" --branch-coverage --title "frictris src/" --legend \
    --output-directory "$build/coverage-html" "$build/src.info" >/dev/null
summary=$(lcov "${rc[@]}" --summary "$build/src.info" 2>&1)
pct() { sed -n "s/^ *$1\.*: \([0-9.]*\)% (\([0-9]* of [0-9]*\).*/\1 \2/p" <<<"$summary"; }
read -r lines lines_n <<<"$(pct lines | sed 's/ \([0-9]*\) of \([0-9]*\)/ \1\/\2/')"
read -r funcs funcs_n <<<"$(pct functions | sed 's/ \([0-9]*\) of \([0-9]*\)/ \1\/\2/')"
read -r branches branches_n <<<"$(pct branches | sed 's/ \([0-9]*\) of \([0-9]*\)/ \1\/\2/')"
echo "coverage of src/: lines ${lines}% (${lines_n}), functions ${funcs}% (${funcs_n}), branches ${branches}% (${branches_n}); report: build-coverage/coverage-html/index.html"
below() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a < b) }'; }
fail=0
if below "$lines" "$LINES_MIN"; then echo "coverage: lines ${lines}% < ${LINES_MIN}%" >&2; fail=1; fi
if below "$funcs" "$FUNCTIONS_MIN"; then echo "coverage: functions ${funcs}% < ${FUNCTIONS_MIN}%" >&2; fail=1; fi
if below "$branches" "$BRANCHES_FLOOR"; then echo "coverage: branches ${branches}% < floor ${BRANCHES_FLOOR}%" >&2; fail=1; fi
if below "$branches" "$BRANCHES_AIM"; then echo "coverage: branches ${branches}% below the aim of ${BRANCHES_AIM}%" >&2; fi
exit $fail
