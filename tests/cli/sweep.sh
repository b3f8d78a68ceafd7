#!/bin/sh
# sweep.sh FRICTRIS - frictris sweep and merge (spec/FORMATS.md section 8):
# every run of a sweep equals the same scene run alone (the seed rule);
# a sweep killed mid-way (SIGTERM to the sweep, and SIGKILL to it and all
# its workers) leaves only finished runs, and the same command finishes
# the rest with results identical to an uninterrupted sweep; --shard I/N
# over all I covers the sweep exactly once, and merge refuses gaps and
# duplicates.
set -u
F=$1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-sweep.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# --- a small sweep, and the seed rule -----------------------------------
cat >small.sweep <<'S'
# 2 sizes x 2 thresholds x 3 seeds = 12 runs
width = 6 8
height = @width
w_c = 2 inf
seeds = 3
seed = 5
taps = 30
maps = yes
S
"$F" sweep small.sweep -j 2 2>/dev/null
[ $? -eq 0 ] && ok "small sweep finished" || fail "small sweep"
n=$(find small.sweep.out/runs -name '*.csv' | wc -l | tr -d ' ')
[ "$n" = 12 ] && ok "12 traces" || fail "$n traces, expected 12"
[ "$(wc -l <small.sweep.out/index.csv | tr -d ' ')" = 13 ] && ok "index: header + 12 runs" || fail "index length"
head -n 1 small.sweep.out/index.csv | grep -qx 'run,width,height,w_c,taps,seed,trace,map' && ok "index header" || fail "index header: $(head -n 1 small.sweep.out/index.csv)"
# run 7 = width 8 (index 1), w_c 2 (0), seed 5 + 1: rerun alone with frictris run
line=$(sed -n 9p small.sweep.out/index.csv)
[ "$line" = "7,8,8,2,30,6,runs/width=8_height=8_w_c=2_taps=30_seed=6.csv,runs/width=8_height=8_w_c=2_taps=30_seed=6.map" ] && ok "run 7 in the index" || fail "index line 9: $line"
"$F" run --set width=8 --set height=8 --set w_c=2 --set taps=30 --set seed=6 --final-map alone.map >alone.csv
cmp -s alone.csv small.sweep.out/runs/width=8_height=8_w_c=2_taps=30_seed=6.csv &&
    cmp -s alone.map small.sweep.out/runs/width=8_height=8_w_c=2_taps=30_seed=6.map &&
    ok "a run redone alone with frictris run is identical" || fail "run alone differs"
"$F" sweep small.sweep --status >status.txt
[ $? -eq 0 ] && grep -q '^12/12 runs done' status.txt && ok "--status: all done" || fail "status: $(cat status.txt)"
# resuming a finished sweep runs nothing and changes nothing
before=$(cat small.sweep.out/runs/*.csv | cksum)
"$F" sweep small.sweep 2>/dev/null && [ "$(cat small.sweep.out/runs/*.csv | cksum)" = "$before" ] &&
    ok "a finished sweep: nothing redone" || fail "rerun of a finished sweep"

# --- interrupted, then resumed ---------------------------------------------
cat >long.sweep <<'S'
width = 30
height = 30
w_c = 4 8 12 inf
seeds = 2
taps = 8000
S
"$F" sweep long.sweep --out fresh -j 2 2>/dev/null || fail "uninterrupted long sweep"
for how in TERM KILL; do
    rm -rf cut
    if [ $how = TERM ]; then
        "$F" sweep long.sweep --out cut -j 2 2>/dev/null &
        pid=$!
        sleep 1
        kill -TERM $pid
        wait $pid
        st=$?
        [ $st -ne 0 ] && ok "SIGTERM: the sweep reports it was stopped (exit $st)" || fail "SIGTERM: exit 0"
    else
        setsid "$F" sweep long.sweep --out cut -j 2 2>/dev/null &
        pid=$!
        sleep 1
        kill -KILL -- -$pid 2>/dev/null || kill -KILL $pid
        wait $pid 2>/dev/null
        sleep 0.2
    fi
    done_n=$(find cut/runs -name '*.csv' | wc -l | tr -d ' ')
    [ "$done_n" -lt 8 ] && ok "SIG$how: stopped mid-way ($done_n of 8 runs finished)" || fail "SIG$how: the sweep was not stopped mid-way"
    # every finished run is complete: identical to the uninterrupted sweep's
    bad=0
    for f in cut/runs/*.csv; do
        [ -e "$f" ] || continue
        cmp -s "$f" "fresh/runs/$(basename "$f")" || bad=1
    done
    [ $bad = 0 ] && ok "SIG$how: finished runs are complete" || fail "SIG$how: a finished run differs"
    tmps=$(find cut -name '*.tmp.*' | wc -l | tr -d ' ')
    if [ $how = TERM ]; then
        [ "$tmps" = 0 ] && ok "SIGTERM: no temporaries left" || fail "SIGTERM: $tmps temporaries left"
    else
        ok "SIGKILL: $tmps temporaries left behind (removed on resume)"
    fi
    "$F" sweep long.sweep --out cut -j 2 2>/dev/null
    [ $? -eq 0 ] && ok "SIG$how: resumed to the end" || fail "SIG$how: resume failed"
    diff -r fresh cut >/dev/null && ok "SIG$how: the resumed sweep is identical to the uninterrupted one" ||
        fail "SIG$how: resumed sweep differs: $(diff -rq fresh cut | head -n 3)"
done

# --- shards and merge --------------------------------------------------------
for i in 1 2 3; do
    "$F" sweep small.sweep --shard $i/3 --out shard$i -j 1 2>/dev/null || fail "shard $i/3"
done
total=0
for i in 1 2 3; do
    c=$(find shard$i/runs -name '*.csv' | wc -l | tr -d ' ')
    total=$((total + c))
    [ "$c" = 4 ] && ok "shard $i/3 ran its 4 runs" || fail "shard $i/3 ran $c runs"
done
dups=$(for i in 1 2 3; do ls shard$i/runs/*.csv; done | xargs -n 1 basename | sort | uniq -d | wc -l | tr -d ' ')
[ "$total" = 12 ] && [ "$dups" = 0 ] && ok "the shards cover the 12 runs exactly once" || fail "shards: $total runs, $dups duplicates"
"$F" merge small.sweep merged shard1 shard2 shard3 >/dev/null 2>merge.err
[ $? -eq 0 ] && ok "merge of the three shards" || fail "merge: $(cat merge.err)"
diff -r small.sweep.out merged >/dev/null && ok "the merged sweep equals the single sweep" || fail "merged differs: $(diff -rq small.sweep.out merged | head -n 2)"
"$F" merge small.sweep m2 shard1 shard2 >/dev/null 2>merge.err
# one line: the first problem, and how many more
[ $? -eq 2 ] && [ "$(cat merge.err)" = "frictris: merge: run width=6_height=6_w_c=2_taps=30_seed=7 is in none of the folders (and 3 more): nothing merged" ] && [ ! -e m2 ] && ok "merge refuses a missing shard (exit 2, one line)" || fail "merge with a gap: $(cat merge.err)"
"$F" merge small.sweep m3 shard1 shard2 shard3 shard1 >/dev/null 2>merge.err
# one folder given twice is said as such (as fit says it), not as its runs twice
[ $? -eq 2 ] && [ "$(cat merge.err)" = "frictris: shard1: error: the same sweep folder as shard1: give each once" ] && [ ! -e m3 ] && ok "merge refuses a folder given twice (exit 2, one line)" || fail "merge with a duplicate: $(cat merge.err)"
"$F" sweep small.sweep --shard 4/3 >/dev/null 2>&1
[ $? -eq 2 ] && ok "--shard 4/3 refused" || fail "--shard 4/3"

# --- refusals ---------------------------------------------------------------
printf 'width = 6 x\n' >bad.sweep
"$F" sweep bad.sweep 2>bad.err
[ $? -eq 2 ] && grep -q 'bad.sweep:1:11: error: width = x' bad.err && ok "a bad value: file:line:column" || fail "bad value: $(cat bad.err)"
printf 'width = 4096\nheight = 4097\n' >big.sweep
"$F" sweep big.sweep 2>big.err
[ $? -eq 2 ] && grep -q 'sites' big.err && ok "a run over the size cap is refused before anything runs" || fail "cap: $(cat big.err)"
printf 'height = @width\n' >tie.sweep
"$F" sweep tie.sweep 2>tie.err
[ $? -eq 2 ] && ok "@width without width refused" || fail "tie: $(cat tie.err)"

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
