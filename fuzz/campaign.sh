#!/usr/bin/env bash
# campaign.sh [-runs N] [-minimize] BUILD_DIR SECONDS [TARGET...] - a libFuzzer campaign.
#
# Runs every target (default: scene map loads dynamics) for SECONDS each, or
# until N executions with -runs N (whichever comes first), starting from
# fuzz/corpus/TARGET (with fuzz/TARGET.dict where there is one), then
# merges the new inputs that add coverage into fuzz/corpus/TARGET; with
# -minimize, the corpus is rebuilt from scratch as the smallest set of its
# old and new inputs that keeps the coverage (after the meaning of the
# bytes has changed, old inputs are mostly redundant).
# Crashes, leaks, timeouts and out-of-memory inputs go to
# fuzz/crashes/TARGET/ (not committed: minimise one with
# `fuzz_TARGET -minimize_crash=1 FILE`, fix the bug, and keep it under
# fuzz/regressions/TARGET/, which ctest replays).  Prints one line per target:
# executions, executions per second, coverage (libFuzzer's "cov", edges),
# features, corpus size before and after, crashes.  Exits 1 if any crashed.
#
# ASan's quarantine defaults to 16 MB here (ASan's default is 256 MB): the
# targets allocate a few small buffers per input, and a large quarantine
# makes every allocation touch fresh pages, which cost the dynamics target
# about a third of its speed.  A use after free within an input, or within
# the last few thousand inputs, is still caught.  Set ASAN_OPTIONS to
# override.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=()
minimize=0
while [ $# -gt 0 ]; do
    case $1 in
    -runs) runs=(-runs="$2"); shift 2 ;;
    -minimize) minimize=1; shift ;;
    *) break ;;
    esac
done
[ $# -ge 2 ] || { echo "usage: campaign.sh [-runs N] [-minimize] BUILD_DIR SECONDS [TARGET...]" >&2; exit 2; }
build=$1
seconds=$2
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene map loads dynamics)
export ASAN_OPTIONS=${ASAN_OPTIONS:-quarantine_size_mb=16}
logs=$(mktemp -d "${TMPDIR:-/tmp}/frictris-fuzz.XXXXXX")
total_crashes=0
printf '%-9s %12s %9s %6s %7s %13s %7s\n' target execs execs/s cov ft corpus crashes
for t in "${targets[@]}"; do
    bin=$build/fuzz/fuzz_$t
    [ -x "$bin" ] || { echo "campaign: $bin missing (configure with -DFRICTRIS_FUZZ=ON)" >&2; exit 2; }
    corpus=$root/fuzz/corpus/$t
    artifacts=$root/fuzz/crashes/$t
    fresh=$logs/new-$t
    mkdir -p "$corpus" "$artifacts" "$fresh"
    dict=()
    [ -f "$root/fuzz/$t.dict" ] && dict=(-dict="$root/fuzz/$t.dict")
    before=$(find "$corpus" -type f | wc -l)
    "$bin" -max_total_time="$seconds" "${runs[@]}" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 "${dict[@]}" -artifact_prefix="$artifacts/" "$fresh" "$corpus" \
        >"$logs/$t.log" 2>&1 || true
    # keep only what adds coverage
    if [ "$minimize" -eq 1 ]; then
        merged=$logs/merged-$t
        mkdir -p "$merged"
        "$bin" -merge=1 -timeout=10 -rss_limit_mb=2048 "$merged" "$corpus" "$fresh" \
            >"$logs/$t.merge.log" 2>&1 || true
        if [ -n "$(find "$merged" -type f -print -quit)" ]; then
            find "$corpus" -type f ! -name .gitkeep -delete
            cp "$merged"/* "$corpus"/
        fi
    else
        "$bin" -merge=1 -timeout=10 -rss_limit_mb=2048 "$corpus" "$fresh" \
            >"$logs/$t.merge.log" 2>&1 || true
    fi
    after=$(find "$corpus" -type f | wc -l)
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$logs/$t.log" | tail -n 1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$logs/$t.log" | tail -n 1)
    last=$(grep -E '^#[0-9]+' "$logs/$t.log" | tail -n 1 || true)
    cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
    ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
    crashes=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
    total_crashes=$((total_crashes + crashes))
    printf '%-9s %12s %9s %6s %7s %6s -> %-4s %7s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" \
        "$before" "$after" "$crashes"
    if [ "$crashes" -gt 0 ]; then
        grep -m 3 -E 'property failed|ERROR: |runtime error' "$logs/$t.log" >&2 || true
    fi
done
echo "logs in $logs"
[ "$total_crashes" -eq 0 ]
