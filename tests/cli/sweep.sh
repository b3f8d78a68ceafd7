#!/bin/sh
# sweep.sh FRICTRIS - frictris sweep and merge (spec/FORMATS.md section 8):
# every run of a sweep equals the same scene run alone (the seed rule);
# a sweep killed mid-way (SIGTERM to the sweep, and SIGKILL to it and all
# its workers) leaves finished runs, which the manifest lists, and the
# others' traces (prefixes) and checkpoints, and the same command finishes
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
    # a run is finished when the manifest lists it (FORMATS.md section 8);
    # the others' traces are written in place, with their checkpoints
    # (section 11)
    done_n=$(grep -c '^run ' cut/manifest)
    [ "$done_n" -lt 8 ] && ok "SIG$how: stopped mid-way ($done_n of 8 runs finished)" || fail "SIG$how: the sweep was not stopped mid-way"
    # every finished run is complete: identical to the uninterrupted sweep's
    bad=0
    for name in $(sed -n 's/^run \([^ ]*\) .*/\1/p' cut/manifest); do
        cmp -s "cut/runs/$name.csv" "fresh/runs/$name.csv" || bad=1
    done
    [ $bad = 0 ] && ok "SIG$how: finished runs are complete" || fail "SIG$how: a finished run differs"
    # every unfinished run's trace is a prefix of the uninterrupted one's
    bad=0
    for f in cut/runs/*.csv; do
        n=$(wc -c <"$f")
        cmp -s -n "$n" "$f" "fresh/runs/$(basename "$f")" || bad=1
    done
    [ $bad = 0 ] && ok "SIG$how: unfinished traces are prefixes of the uninterrupted ones" ||
        fail "SIG$how: an unfinished trace is not a prefix"
    if [ $how = TERM ]; then
        n=$(find cut/runs -name '*.ckpt' | wc -l | tr -d ' ')
        [ "$n" -ge 1 ] && ok "SIGTERM: the stopped runs left their checkpoints ($n)" ||
            fail "SIGTERM: no checkpoint left by the stopped runs"
    fi
    tmps=$(find cut -name '*.tmp.*' | wc -l | tr -d ' ')
    if [ $how = TERM ]; then
        [ "$tmps" = 0 ] && ok "SIGTERM: no temporaries left" || fail "SIGTERM: $tmps temporaries left"
    else
        ok "SIGKILL: $tmps temporaries left behind (removed on resume)"
    fi
    "$F" sweep long.sweep --out cut -j 2 2>/dev/null
    [ $? -eq 0 ] && ok "SIG$how: resumed to the end" || fail "SIG$how: resume failed"
    [ -z "$(find cut/runs -name '*.ckpt')" ] && ok "SIG$how: no checkpoint left after the end" ||
        fail "SIG$how: checkpoints left: $(find cut/runs -name '*.ckpt')"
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

# --- checkpoint keys and --slurm (FORMATS.md sections 8 and 11) -------------
refused() { # refused "MESSAGE" ARGS...: exit 2, the exact line, no stdout, nothing made
    want=$1
    shift
    "$F" sweep "$@" >r.out 2>r.err
    st=$?
    [ $st -eq 2 ] && [ "$(cat r.err)" = "frictris: $want" ] && [ ! -s r.out ] && [ ! -e s.out.slurm ] &&
        ok "refused: sweep $*" || fail "sweep $*: exit $st, $(cat r.err)"
}
printf 'width = 6\ntaps = 5\ncheckpoint_every = 0\n' >ck0.sweep
refused "ck0.sweep:3:20: error: checkpoint_every = 0: expected a number of taps in [1, 1000000000000]" ck0.sweep
printf 'width = 6\ntaps = 5\ncheckpoint_seconds = 1 2\n' >ck1.sweep
refused "ck1.sweep:3:22: error: checkpoint_seconds = 1 2: expected a number of seconds in [1, 4294967295]" ck1.sweep
# the keys change no result and are not part of the canonical text: a folder
# made without them is resumed with them
cp small.sweep ck.sweep
"$F" sweep ck.sweep --out ckf 2>/dev/null || fail "ck.sweep"
printf 'checkpoint_every = 3\ncheckpoint_seconds = 60\n' >>ck.sweep
"$F" sweep ck.sweep --out ckf 2>r.err && diff -r ckf small.sweep.out >/dev/null &&
    ok "checkpoint keys added to a finished sweep: the same folder" || fail "checkpoint keys: $(cat r.err)"
refused "error: --slurm 13: expected a number of tasks in [1, 12] (the sweep's runs) (see frictris --help)" small.sweep --out s.out --slurm 13
refused "error: --slurm needs a number of array tasks in [1, 100000], then sbatch's options (see frictris --help)" small.sweep --slurm 0
refused "error: --slurm: 'short' is not an sbatch option (they start with '-', e.g. --partition=short) (see frictris --help)" small.sweep --out s.out --slurm 2 short
refused "error: --slurm: the sbatch option '--x=a\x0ab' holds a character that is not printable ASCII (see frictris --help)" small.sweep --out s.out --slurm 2 "--x=a
b"
refused "error: --slurm writes the job scripts only: it takes no --shard (each task runs one) (see frictris --help)" small.sweep --shard 1/2 --slurm 2
refused "error: --slurm writes the job scripts only: it takes no -j (give sbatch --cpus-per-task=N) (see frictris --help)" small.sweep -j 2 --slurm 2
"$F" sweep small.sweep --out s.out --slurm 3 --partition=short --time=1:00:00 >r.out 2>r.err
[ $? -eq 0 ] && [ ! -e s.out ] && grep -q '^#SBATCH --array=0-2$' s.out.slurm/array.sbatch &&
    grep -q '^#SBATCH --partition=short$' s.out.slurm/merge.sbatch &&
    grep -q "shard \"\$i/\$n\" --out '$tmp/s.out.shards'/\"\$i\"" s.out.slurm/array.sbatch &&
    grep -q "s.out.shards'/3$" s.out.slurm/merge.sbatch && sh -n s.out.slurm/submit.sh &&
    bash -n s.out.slurm/array.sbatch && bash -n s.out.slurm/merge.sbatch &&
    ok "--slurm 3: the scripts (the folder itself not made)" || fail "--slurm: $(cat r.out r.err)"
rm -rf s.out.slurm

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
