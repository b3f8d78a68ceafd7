#!/bin/sh
# fit.sh FRICTRIS - frictris fit (spec/ANALYSIS.md) on a small real sweep:
# the tables it writes; fit on a point's traces agrees with the sweep's row
# for that point; --seeds/--taps equal fitting the chosen traces cut by hand;
# pooling two sweeps that split the seeds equals the sweep of all the seeds;
# and the refusals that need real data (the usage refusals are in
# tests/bad-inputs/CATALOGUE).
set -u
F=$1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-fit.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

sweep() { # FILE SEED SEEDS: a sweep of 3 boxes x 6 thresholds
    cat >"$1" <<S
width = 10 12 14
height = @width
w_c = 1 2 3 4 6 inf
seeds = $3
seed = $2
taps = 1000
S
    "$F" sweep "$1" -j 2 2>/dev/null || fail "sweep $1"
}
sweep all.sweep 5 3
sweep first.sweep 5 2
sweep last.sweep 7 1

# --- the tables --------------------------------------------------------------
"$F" fit --sweep all.sweep.out >fit.txt 2>fit.err
[ $? -eq 0 ] && ok "fit --sweep" || fail "fit --sweep: $(cat fit.err)"
a=all.sweep.out/analysis
for t in points.csv thresholds.csv summary.txt; do [ -s "$a/$t" ] || fail "$t missing"; done
[ "$(wc -l <"$a/points.csv" | tr -d ' ')" = 19 ] && ok "points.csv: header + 18 points" || fail "points.csv: $(wc -l <"$a/points.csv") lines"
[ "$(wc -l <"$a/thresholds.csv" | tr -d ' ')" = 4 ] && ok "thresholds.csv: header + 3 boxes" || fail "thresholds.csv"
grep -q '^18 points from 54 runs$' fit.txt && ok "fit reports 18 points from 54 runs" || fail "fit: $(head -n 1 fit.txt)"
grep -q '^points 18$' "$a/summary.txt" && ok "summary.txt counts the points" || fail "summary.txt"
[ "$(ls "$a/windows" | wc -l | tr -d ' ')" -ge 18 ] && ok "a windows table per point" || fail "windows/"

# --- F7's tables; F6's study, the same in one process and in two ---------
[ "$(wc -l <"$a/walls.csv" | tr -d ' ')" = 19 ] && [ "$(wc -l <"$a/walls_at_threshold.csv" | tr -d ' ')" -ge 2 ] &&
    ok "walls.csv: a row per point; walls_at_threshold.csv: a row per box with w_c*" || fail "walls tables"
# (the first 300 taps and 4 resamples: the test is of the command, not of
# the statistics, which tests/unit/test_mobility.c checks)
"$F" fit --sweep all.sweep.out --taps 300 --mobility-study 4 --out st1 >st1.txt 2>st1.err &&
    "$F" fit --sweep all.sweep.out --taps 300 --mobility-study 4 -j 2 --out st2 >/dev/null 2>st2.err ||
    fail "fit --mobility-study: $(cat st1.err st2.err)"
[ "$(wc -l <st1/mobility-study.csv | tr -d ' ')" = $((18 * 9 + 1)) ] && grep -q 'mobility-study.csv$' st1.txt &&
    ok "mobility-study.csv: 18 points x 9 choices" || fail "mobility-study.csv: $(wc -l <st1/mobility-study.csv) lines"
"$F" fit --sweep all.sweep.out --taps 300 --out st0 >/dev/null 2>&1
cmp -s st1/mobility-study.csv st2/mobility-study.csv && cmp -s st1/points.csv st0/points.csv &&
    ok "the study in 2 processes = in 1, and it changes no other table" || fail "the study differs with -j 2"
"$F" fit --sweep all.sweep.out --taps 300 --mobility-study 2 --out st1 >/dev/null 2>&1 &&
    ok "an existing study's folder is replaced" || fail "fit over its own study refused"

# field N of the points.csv row of POINT in FILE, printed as FORMAT (fit on
# traces prints rho with %.6g and mu with %.4g)
field() { awk -F, -v p="$1" -v n="$2" -v fmt="$4" '$1 == p { printf fmt "\n", $n }' "$3"; }
col() { head -n 1 "$a/points.csv" | tr , '\n' | grep -nx "$1" | cut -d: -f1; }
c_rho=$(col rho_late)
c_mu=$(col mu_late)

# --- fit on a point's traces = that point's row ----------------------------
p=width=12_height=12_w_c=3_taps=1000
"$F" fit all.sweep.out/runs/${p}_seed=5.csv all.sweep.out/runs/${p}_seed=6.csv \
    all.sweep.out/runs/${p}_seed=7.csv >traces.txt 2>&1 || fail "fit on traces: $(cat traces.txt)"
grep -q '^3 traces, 1000 taps' traces.txt && ok "fit on 3 traces" || fail "fit on traces: $(head -n 1 traces.txt)"
late=$(sed -n 's/^late (last tenth): rho \([^ ]*\) .*, mu \([^,]*\),.*/\1 \2/p' traces.txt)
want="$(field $p "$c_rho" "$a/points.csv" %.6g) $(field $p "$c_mu" "$a/points.csv" %.4g)"
[ -n "$late" ] && [ "$late" = "$want" ] && ok "fit on traces = the sweep's row ($late)" || fail "traces give '$late', the sweep '$want'"

# --- --seeds FIRST:COUNT --taps T = the chosen traces cut by hand ----------
"$F" fit --sweep all.sweep.out --seeds 1:2 --taps 400 --out sub >/dev/null 2>sub.err
[ $? -eq 0 ] && ok "fit --seeds 1:2 --taps 400" || fail "fit --seeds: $(cat sub.err)"
for s in 6 7; do awk -F, 'NR == 1 || $1 <= 400' all.sweep.out/runs/${p}_seed=$s.csv >cut$s.csv; done
"$F" fit cut6.csv cut7.csv >cut.txt 2>&1 || fail "fit on cut traces: $(cat cut.txt)"
late=$(sed -n 's/^late (last tenth): rho \([^ ]*\) .*, mu \([^,]*\),.*/\1 \2/p' cut.txt)
want="$(field $p "$c_rho" sub/points.csv %.6g) $(field $p "$c_mu" sub/points.csv %.4g)"
grep -q '^2 traces, 400 taps' cut.txt && [ -n "$late" ] && [ "$late" = "$want" ] &&
    ok "--seeds 1:2 --taps 400 = fitting seeds 6, 7 cut at t = 400 ($late)" || fail "subset: traces '$late', sweep '$want'"
cmp -s "$a/points.csv" sub/points.csv
[ $? -eq 1 ] && ok "the subset's table differs from the whole's" || fail "the subset changed nothing"

# --- pooling: 2 + 1 seeds = 3 seeds ---------------------------------------
"$F" fit --sweep first.sweep.out --sweep last.sweep.out --out pooled >/dev/null 2>pool.err
[ $? -eq 0 ] && ok "fit pools two sweeps" || fail "pooling: $(cat pool.err)"
cmp -s "$a/points.csv" pooled/points.csv && cmp -s "$a/thresholds.csv" pooled/thresholds.csv &&
    cmp -s "$a/summary.txt" pooled/summary.txt && ok "seeds 5-6 pooled with seed 7 = the sweep of seeds 5-7" ||
    fail "pooled tables differ: $(diff "$a/points.csv" pooled/points.csv | head -n 2)"
"$F" fit --sweep all.sweep.out --sweep first.sweep.out --out twice >/dev/null 2>twice.err
[ $? -eq 2 ] && grep -q 'the run of seed 5 is in all.sweep.out and in first.sweep.out' twice.err &&
    ok "pooling a run twice refused" || fail "a run pooled twice: $(cat twice.err)"

# --- a value with commas (a record list) is quoted in the CSV files ------
printf 'width = 10\nq = 0.5 1\nrecord = rho,mu,R\ntaps = 200\nseeds = 2\n' >rec.sweep
"$F" sweep rec.sweep 2>/dev/null || fail "sweep with a record list"
sed -n 2p rec.sweep.out/index.csv | grep -q '^0,10,0.5,"rho,mu,R",200,1,runs/' && ok "index.csv quotes the record list" ||
    fail "index line: $(sed -n 2p rec.sweep.out/index.csv)"
"$F" fit --sweep rec.sweep.out >/dev/null 2>rec.err && grep -q '^width=10_q=0.5_record=rho_mu_R_taps=200,10,0.5,"rho,mu,R",200,2,200,' rec.sweep.out/analysis/points.csv &&
    ok "fit reads it, and quotes it in points.csv" || fail "fit of a quoted index: $(cat rec.err) $(sed -n 2p rec.sweep.out/analysis/points.csv | cut -c 1-80)"

# --- refusals that need data -----------------------------------------------
"$F" fit --sweep all.sweep.out --seeds 2:2 --out r1 >/dev/null 2>r1.err
[ $? -eq 2 ] && grep -q 'has 3 replicates' r1.err && ok "--seeds past the replicates refused" || fail "--seeds 2:2: $(cat r1.err)"
"$F" fit --sweep all.sweep.out --taps 5000 --out r2 >/dev/null 2>r2.err
[ $? -eq 2 ] && grep -q 'the trace stops at t = 1000' r2.err && ok "--taps past the traces refused" || fail "--taps 5000: $(cat r2.err)"
printf 'width = 10\nq = 0.5 1\ntaps = 20\n' >other.sweep
"$F" sweep other.sweep 2>/dev/null || fail "other sweep"
"$F" fit --sweep all.sweep.out --sweep other.sweep.out --out r3 >/dev/null 2>r3.err
[ $? -eq 2 ] && grep -q 'its columns differ' r3.err && ok "pooling sweeps of other keys refused" || fail "pool mismatch: $(cat r3.err)"
"$F" fit all.sweep.out/runs/${p}_seed=5.csv cut6.csv >/dev/null 2>r4.err
[ $? -eq 2 ] && grep -q 'same taps' r4.err && ok "traces of different taps refused" || fail "mixed traces: $(cat r4.err)"

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
