#!/bin/sh
# sweep_integrity.sh FRICTRIS - the integrity of sweep folders (spec/FORMATS.md
# section 8, "The manifest" and "Locks"; issue 10): shards of another base
# scene are not merged, a resume after the base scene changed is refused, a
# truncated trace or a deleted map is not a finished run (status says so,
# resume redoes it, merge and fit refuse it naming the run), a forged index
# is refused (a path out of the folder, a bad seed), two sweeps on one folder
# do not fight (the second refuses at once, or waits with --wait), and
# SIGKILL at random moments (a fixed RNG seed) during merge and fit --sweep
# loses nothing finished and leaves nothing wrong looking done: a re-run
# gives the bytes of an uninterrupted one.  Every refusal: its exit status,
# its exact message, nothing on stdout, no file changed.
set -u
F=$1
case $F in /*) ;; *) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
LC_ALL=C
export LC_ALL
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-integrity.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/w" && cd "$tmp/w" || exit 1
H=$tmp # the checks' own files, outside the folder they snapshot
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# snap: every path under the current folder and every file's checksum
snap() { find . | sort && find . -type f -exec cksum {} + | sort; }

# refused WHAT STATUS MESSAGE CMD...: CMD exits STATUS, prints MESSAGE as
# its one line of stderr, nothing on stdout, and changes no file
refused() {
    what=$1 want_st=$2 want_err=$3
    shift 3
    snap >"$H/before.snap"
    "$@" >"$H/out.txt" 2>"$H/err.txt"
    st=$?
    snap >"$H/after.snap"
    if [ $st -ne "$want_st" ]; then
        fail "$what: exit $st, expected $want_st ($(cat "$H/err.txt"))"
    elif [ "$(cat "$H/err.txt")" != "$want_err" ] || [ "$(wc -l <"$H/err.txt" | tr -d ' ')" != 1 ]; then
        fail "$what: stderr '$(cat "$H/err.txt")', expected '$want_err'"
    elif [ -s "$H/out.txt" ]; then
        fail "$what: wrote to stdout: $(head -n 2 "$H/out.txt")"
    elif ! cmp -s "$H/before.snap" "$H/after.snap"; then
        fail "$what: files changed: $(diff "$H/before.snap" "$H/after.snap" | grep '^[<>]' | head -n 3)"
    else
        ok "$what"
    fi
}

cat >s.sweep <<'S'
scene = base.scene
width = 6 8
height = @width
w_c = 2 inf
seeds = 2
taps = 40
maps = yes
S
printf 'q = 0.5\n' >base.scene
"$F" sweep s.sweep --out ref -j 2 2>/dev/null || fail "the reference sweep"
T=width=6_height=6_w_c=2_taps=40_seed=1
M=width=8_height=8_w_c=inf_taps=40_seed=2

# --- a shard from another base scene ----------------------------------------
"$F" sweep s.sweep --shard 1/2 --out sh1 -j 2 2>/dev/null || fail "shard 1/2"
printf 'q = 0.25\n' >base.scene
"$F" sweep s.sweep --shard 2/2 --out sh2 -j 2 2>/dev/null || fail "shard 2/2 (q = 0.25)"
printf 'q = 0.5\n' >base.scene
refused "merge refuses a shard of another base scene" 2 \
    "frictris: sh2: error: made from another base scene (q = 0.25 there, q = 0.5 now)" \
    "$F" merge s.sweep merged sh1 sh2
# --- resuming after the base scene was edited --------------------------------
printf 'q = 0.25\n' >base.scene
refused "a resume after the base scene changed is refused, naming the key" 2 \
    "frictris: sh1: error: made from another base scene (q = 0.5 there, q = 0.25 now): restore it, or give another --out" \
    "$F" sweep s.sweep --shard 1/2 --out sh1
printf 'width = 6 8\nheight = @width\nw_c = 2 4\nseeds = 2\ntaps = 40\nmaps = yes\nscene = base.scene\n' >t.sweep
printf 'q = 0.5\n' >base.scene
refused "a resume with another sweep is refused, naming the key" 2 \
    "frictris: sh1: error: made from another sweep (w_c = 2 inf there, w_c = 2 4 now): restore it, or give another --out" \
    "$F" sweep t.sweep --out sh1
refused "merge of shards of another sweep file: exit 2" 2 \
    "frictris: sh1: error: made from another sweep (w_c = 2 inf there, w_c = 2 4 now)" \
    "$F" merge t.sweep merged sh1 sh2
rm -rf sh2
"$F" sweep s.sweep --shard 2/2 --out sh2 -j 2 2>/dev/null || fail "shard 2/2 again"
"$F" merge s.sweep merged sh1 sh2 >/dev/null 2>&1 && diff -r ref merged >/dev/null &&
    ok "the shards of one scene merge into the reference" || fail "merge: $(diff -rq ref merged | head -n 2)"
touch plain
refused "a plain file as a shard: not a sweep folder" 2 \
    "frictris: plain: error: not a sweep folder (a file, not a folder)" \
    "$F" merge s.sweep m2 sh1 plain
refused "merging into a foreign non-empty folder is refused" 2 \
    "frictris: sh1: error: not empty, and not a finished merge of these folders: give another OUT" \
    "$F" merge s.sweep sh1 sh1 sh2
out=$("$F" merge s.sweep merged sh1 sh2 2>&1)
[ $? -eq 0 ] && [ "$out" = "merged 8 runs from 2 folders into merged" ] && diff -r ref merged >/dev/null &&
    ok "merging again into a finished merge of the same shards: nothing changes" || fail "merge again: $out"

# --- a truncated trace, a deleted map ----------------------------------------
cp -R ref cut
head -c 100 "ref/runs/$T.csv" >"cut/runs/$T.csv"
rm "cut/runs/$M.map"
"$F" sweep s.sweep --out cut --status >"$H/status.txt" 2>/dev/null
st=$?
S=$H/status.txt
[ $st -eq 1 ] && grep -qx '6/8 runs done; this shard (1/1): 6/8' "$S" &&
    grep -qx "missing: $T (its trace has 100 bytes, the manifest says $(wc -c <"ref/runs/$T.csv" | tr -d ' '): it will be run again)" "$S" &&
    grep -qx "missing: $M (its map is missing: it will be run again)" "$S" &&
    ok "--status: a truncated trace and a deleted map are not finished" || fail "status (exit $st): $(cat "$S")"
size=$(wc -c <"ref/runs/$T.csv" | tr -d ' ')
"$F" merge s.sweep m3 cut >"$H/out.txt" 2>"$H/err.txt"
st=$?
[ $st -eq 2 ] && [ ! -e m3 ] && [ ! -s "$H/out.txt" ] &&
    [ "$(sed -n 1p "$H/err.txt")" = "frictris: merge: run $T in cut: its trace has 100 bytes, the manifest says $size" ] &&
    [ "$(sed -n 2p "$H/err.txt")" = "frictris: merge: run $M in cut: its map is missing" ] &&
    [ "$(sed -n 3p "$H/err.txt")" = "frictris: merge: 2 runs whose files do not match their manifest: nothing merged" ] &&
    [ "$(wc -l <"$H/err.txt" | tr -d ' ')" = 3 ] &&
    ok "merge refuses a truncated trace and a deleted map, naming the runs (exit 2, no OUT)" ||
    fail "merge of a damaged folder: exit $st: $(cat "$H/err.txt")"
refused "fit refuses a truncated trace, naming the run" 2 \
    "frictris: cut: error: run $T: its trace does not match the manifest (100 bytes, the manifest says $(wc -c <"ref/runs/$T.csv" | tr -d ' '))" \
    "$F" fit --sweep cut
"$F" sweep s.sweep --out cut 2>/dev/null
[ $? -eq 0 ] && diff -r ref cut >/dev/null && ok "resume redoes the damaged runs: the folder equals the reference" ||
    fail "resume of a damaged folder: $(diff -rq ref cut | head -n 3)"

# --- a forged index ------------------------------------------------------------
cp -R ref forged
sed "3s|runs/[^,]*\.csv|../ref/runs/$T.csv|" ref/index.csv >forged/index.csv
refused "a '../' path in an index is refused" 2 \
    "frictris: forged/index.csv:3:14: error: trace = ../ref/runs/$T.csv: a run's file must be a path inside the sweep folder (relative, without '..')" \
    "$F" fit --sweep forged
sed '3s|,2,runs/|,2x,runs/|' ref/index.csv >forged/index.csv
refused "a non-numeric seed in an index is refused" 2 \
    "frictris: forged/index.csv:3:12: error: seed = 2x: expected a seed, an integer in [1, 4294967295]" \
    "$F" fit --sweep forged
sed '4s|^2,6,6,inf|2,6,6,4|' ref/index.csv >forged/index.csv
refused "an index changed after its sweep wrote it is refused" 2 \
    "frictris: forged/index.csv: error: does not match the folder's manifest (changed after its sweep wrote it)" \
    "$F" fit --sweep forged
head -n 1 ref/index.csv >forged/index.csv
refused "an index with a header only: no finished runs" 2 \
    "frictris: forged: error: no finished runs (its index lists none)" \
    "$F" fit --sweep forged

# --- two sweeps on one folder --------------------------------------------------
cat >long.sweep <<'S'
width = 24
w_c = 4 8 inf
seeds = 2
taps = 3000
S
"$F" sweep long.sweep --out alone -j 1 2>/dev/null || fail "long sweep alone"
"$F" sweep long.sweep --out busy -j 1 2>/dev/null &
first=$!
i=0
while [ ! -s busy/lock ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
pid=$(cat busy/lock 2>/dev/null)
"$F" sweep long.sweep --out busy >"$H/o2.txt" 2>"$H/e2.txt"
st=$?
[ $st -eq 1 ] && [ "$(cat "$H/e2.txt")" = "frictris: busy: error: the folder is in use by another frictris process (pid $pid); wait for it with --wait" ] && [ ! -s "$H/o2.txt" ] &&
    ok "a second sweep on a folder in use refuses at once (exit 1)" || fail "second sweep: exit $st: $(cat "$H/e2.txt")"
"$F" fit --sweep busy --out busyfit >/dev/null 2>"$H/e3.txt"
[ $? -eq 1 ] && [ "$(cat "$H/e3.txt")" = "frictris: busy: error: the folder is in use by another frictris process (pid $pid); fit it when its sweep has ended" ] && [ ! -e busyfit ] &&
    ok "fit --sweep on a folder in use refuses" || fail "fit on a busy folder: $(cat "$H/e3.txt")"
"$F" merge long.sweep busymerge busy >/dev/null 2>"$H/e5.txt"
[ $? -eq 1 ] && [ "$(cat "$H/e5.txt")" = "frictris: busy: error: the folder is in use by another frictris process (pid $pid); merge it when its sweep has ended" ] && [ ! -e busymerge ] &&
    ok "merge of a folder in use refuses" || fail "merge of a busy folder: $(cat "$H/e5.txt")"
"$F" sweep long.sweep --out busy --wait 2>"$H/e4.txt"
st=$?
wait $first
st1=$?
[ $st -eq 0 ] && [ $st1 -eq 0 ] && grep -q 'waiting for another frictris process' "$H/e4.txt" &&
    diff -r alone busy >/dev/null && ok "--wait waits; both end well, the folder equals a lone sweep's" ||
    fail "--wait: exit $st and $st1: $(head -n 2 "$H/e4.txt") $(diff -rq alone busy | head -n 2)"

# --- SIGKILL at random moments during merge and fit --sweep -----------------
cat >many.sweep <<'S'
width = 6 8 10 12
height = @width
w_c = 1 2 4 inf
seeds = 4
taps = 600
maps = yes
S
"$F" sweep many.sweep --shard 1/2 --out k1 -j 2 2>/dev/null || fail "many: shard 1"
"$F" sweep many.sweep --shard 2/2 --out k2 -j 2 2>/dev/null || fail "many: shard 2"
t0=$(date +%s%N)
"$F" merge many.sweep kref k1 k2 >/dev/null 2>&1 || fail "many: merge"
t1=$(date +%s%N)
"$F" fit --sweep kref --out fref >/dev/null 2>&1 || fail "many: fit"
t2=$(date +%s%N)
# the moments: uniform over 1.2 times the uninterrupted command's duration
moments() { awk -v s="$1" -v ns="$2" 'BEGIN { srand(s); for (i = 0; i < 16; i++) printf "%.4f\n", rand() * ns / 1e9 }'; }
echo "merge takes $(((t1 - t0) / 1000000)) ms, fit $(((t2 - t1) / 1000000)) ms: 16 kills in each"
bad=0 killed=0
for d in $(moments 1010 $((t1 - t0))); do
    "$F" merge many.sweep kout k1 k2 >/dev/null 2>&1 &
    p=$!
    sleep "$d"
    kill -KILL $p 2>/dev/null && killed=$((killed + 1))
    wait $p 2>/dev/null
    # kout is either absent or the whole merge
    if [ -e kout ] && ! diff -r kref kout >/dev/null; then bad=$((bad + 1)); fi
done
"$F" merge many.sweep kout k1 k2 >/dev/null 2>&1
st=$?
left=$(ls | grep -c '^kout\.')
[ $bad = 0 ] && [ $st -eq 0 ] && diff -r kref kout >/dev/null && [ "$left" = 0 ] &&
    ok "SIGKILL during merge ($killed of 16 killed mid-way): nothing half-built shown, the re-run gives the same bytes" ||
    fail "merge killed: $bad wrong, re-run exit $st, $left leftovers, $(diff -rq kref kout 2>&1 | head -n 2)"
diff -r k1/runs kref/runs 2>/dev/null | grep -q '^Only in k1' && fail "merge lost a run of k1" || true
bad=0 killed=0
rm -rf fout
cp -R fref fout # an earlier analysis, which each attempt replaces whole
for d in $(moments 2020 $((t2 - t1))); do
    "$F" fit --sweep kref --out fout >/dev/null 2>&1 &
    p=$!
    sleep "$d"
    kill -KILL $p 2>/dev/null && killed=$((killed + 1))
    wait $p 2>/dev/null
    if [ ! -e fout ] || ! diff -r fref fout >/dev/null; then bad=$((bad + 1)); fi
done
"$F" fit --sweep kref --out fout >/dev/null 2>&1
st=$?
left=$(ls | grep -c '^fout\.')
[ $bad = 0 ] && [ $st -eq 0 ] && diff -r fref fout >/dev/null && [ "$left" = 0 ] &&
    ok "SIGKILL during fit --sweep ($killed of 16 killed mid-way): the tables stay whole, the re-run gives the same bytes" ||
    fail "fit killed: $bad wrong, re-run exit $st, $left leftovers, $(diff -rq fref fout 2>&1 | head -n 2)"
[ -e kref/lock ] || [ -e k1/lock ] && fail "a lock file left behind" || ok "no lock file left behind"

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
