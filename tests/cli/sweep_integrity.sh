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
# gives the bytes of an uninterrupted one; then what two hostile passes
# found (issue 10).  Every refusal: its exit status, its exact message,
# nothing on stdout, no file changed.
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
# one line (defect 11 of the second pass): the first problem, and how many more
[ $st -eq 2 ] && [ ! -e m3 ] && [ ! -s "$H/out.txt" ] &&
    [ "$(cat "$H/err.txt")" = "frictris: merge: run $T in cut: its trace has 100 bytes, the manifest says $size (and 1 more): nothing merged" ] &&
    ok "merge refuses a truncated trace and a deleted map, naming the first run, in one line (exit 2, no OUT)" ||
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

# === the second hostile pass on sweep folders (issue 10) ======================
# temporary folders that only a dead attempt's are removed (1), the box of a
# map (2), every map and exact's memory checked before the first run (3), the
# maps in the manifest (4), lock files never through a link (5), a sweep text
# that tells values apart (6), output folders given as links (7) or with a
# trailing slash (8), a forged index with its manifest line recomputed (9),
# pipes in a folder (10), one line per failure (11), a strict manifest and
# quoted paths (12), contradictory options (13)
mkdir "$tmp/w/p2" && cd "$tmp/w/p2" || exit 1
cat >a.sweep <<'S'
width = 6 8
height = @width
w_c = 2 inf
seeds = 2
taps = 20
S
"$F" sweep a.sweep --shard 1/2 --out s1 2>/dev/null || fail "p2: shard 1/2"
"$F" sweep a.sweep --shard 2/2 --out s2 2>/dev/null || fail "p2: shard 2/2"
"$F" merge a.sweep aref s1 s2 >/dev/null 2>&1 || fail "p2: merge"
"$F" fit --sweep aref --out fref >/dev/null 2>&1 || fail "p2: fit"
R0=width=6_height=6_w_c=2_taps=20_seed=1
R1=width=6_height=6_w_c=2_taps=20_seed=2

# --- 1. temporary folders: a dead attempt's only ---------------------------------
# this host's tag, as a killed run's temporary carries it
"$F" run --set width=300 --set height=300 --set taps=1000000 --trace hk.csv 2>/dev/null &
p=$!
i=0
while [ "$(find . -name 'hk.csv.tmp.*' | wc -l)" = 0 ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
kill -KILL $p
wait $p 2>/dev/null
host=$(find . -name "hk.csv.tmp.$p@*" | head -n 1)
host=${host#*@}
host=${host%.*}
rm -f hk.csv.tmp.*
sh -c 'exit 0' &
dead=$!
wait $dead
mkdir -p data.tmp.backup/sub victim && echo keep >data.tmp.backup/sub/x && echo keep >victim/v
ln -s victim data.tmp.linkme
ln -s victim "data.tmp.$dead@$host.linked"
mkdir "data.tmp.$dead@$host.nomark" && echo keep >"data.tmp.$dead@$host.nomark/x"
mkdir "data.tmp.$dead@$host.dead01" && touch "data.tmp.$dead@$host.dead01/.frictris-temporary" "data.tmp.$dead@$host.dead01/half"
cp -R s2 "data.tmp.$dead@$host.shard2" && touch "data.tmp.$dead@$host.shard2/.frictris-temporary"
"$F" merge a.sweep data s1 "data.tmp.$dead@$host.shard2" >/dev/null 2>"$H/e.txt"
st=$?
[ $st -eq 0 ] && diff -r aref data >/dev/null && [ -f data.tmp.backup/sub/x ] && [ -f victim/v ] &&
    [ -L data.tmp.linkme ] && [ -L "data.tmp.$dead@$host.linked" ] && [ -f "data.tmp.$dead@$host.nomark/x" ] &&
    [ ! -e "data.tmp.$dead@$host.dead01" ] && diff -r s2/runs "data.tmp.$dead@$host.shard2/runs" >/dev/null &&
    [ "$(ls -d data.tmp.* | wc -l | tr -d ' ')" = 5 ] &&
    ok "merge removes a dead attempt's marked folder only: not a look-alike, a link, an unmarked folder or an input" ||
    fail "temporary folders: exit $st $(cat "$H/e.txt"): $(ls -d data*)"
cp -R s1 R.tmp.shard1 && cp -R s2 R.tmp.shard2
"$F" merge a.sweep R R.tmp.shard1 R.tmp.shard2 >/dev/null 2>&1 && diff -r aref R >/dev/null &&
    diff -r s1 R.tmp.shard1 >/dev/null && diff -r s2 R.tmp.shard2 >/dev/null &&
    ok "merge into R of the shards R.tmp.shard1 and R.tmp.shard2 keeps its inputs" || fail "merge R: $(ls -d R*)"
mkdir FD.tmp.thesis && echo keep >FD.tmp.thesis/ch1
"$F" fit --sweep aref --out FD >/dev/null 2>&1 && diff -r fref FD >/dev/null && [ -f FD.tmp.thesis/ch1 ] &&
    ok "fit --out FD keeps FD.tmp.thesis" || fail "fit FD: $(ls -d FD*)"

# --- 2. the box of a map, 3. checks before the first run ------------------------
"$F" run --set width=6 --set height=6 --set taps=0 --final-map m6.map >/dev/null 2>&1
printf 'width = 4\nheight = 4\ntaps = 1\ninit = map:m6.map\n' >u.sweep
refused "a sweep whose width disagrees with its map is refused before any run" 2 \
    "frictris: u.sweep:1:9: error: width = 4 disagrees with the map m6.map, which is width 6 x height 6 (leave width and height out to take the map's)" \
    "$F" sweep u.sweep --out U
refused "merge applies the box rule too" 2 \
    "frictris: u.sweep:1:9: error: width = 4 disagrees with the map m6.map, which is width 6 x height 6 (leave width and height out to take the map's)" \
    "$F" merge u.sweep U s1
printf 'init = map:m6.map\n' >m6.scene
printf 'scene = m6.scene\nwidth = 6 8\ntaps = 1\n' >w.sweep
refused "a listed width against the base scene's map, at the value" 2 \
    "frictris: w.sweep:2:11: error: width = 8 disagrees with the map m6.map, which is width 6 x height 6 (leave width and height out to take the map's)" \
    "$F" sweep w.sweep --out W
printf 'taps = 1\ninit = map:nosuch.map rain\n' >n.sweep
refused "a missing map is refused before the rain run, at its init" 2 \
    "frictris: n.sweep:2:8: error: the map nosuch.map: cannot read: No such file or directory" \
    "$F" sweep n.sweep --out N
printf 'x\n' >broken.map
printf 'taps = 1\ninit = rain map:broken.map\n' >b.sweep
refused "a broken map is refused before the first run" 2 \
    "frictris: broken.map:1:1: error: not a frictris map: the first line must be 'frictris-map 1'" \
    "$F" sweep b.sweep --out B
printf 'width = 1000\nheight = 1000\nprecision = double exact\nq = 0.3\n' >x.sweep
refused "exact's memory cap is checked for every run before the first" 2 \
    "frictris: x.sweep:3:20: error: precision = exact needs up to 3.6 GiB for width 1000 x height 1000 at q = 0.3 (k / 2^54), more than the cap of 2 GiB (MODEL.md R15): take a smaller box or a shorter binary q" \
    "$F" sweep x.sweep --out X

# --- 4. the maps in the manifest ---------------------------------------------
cp m6.map mm.map
printf 'taps = 3\nseeds = 2\ninit = map:mm.map\n' >mm.sweep
"$F" sweep mm.sweep --shard 1/2 --out M1 2>/dev/null || fail "mm: shard 1/2"
grep -qx "map mm.map $(wc -c <mm.map | tr -d ' ') [0-9a-f]*" M1/manifest && ok "the manifest records the map's size and checksum" ||
    fail "no map line: $(grep '^map' M1/manifest)"
"$F" run --set width=6 --set height=6 --set taps=0 --set seed=7 --final-map mm.map >/dev/null 2>&1
"$F" sweep mm.sweep --shard 2/2 --out M2 2>/dev/null || fail "mm: shard 2/2"
refused "merge refuses shards made from two contents of a map" 2 \
    "frictris: M1: error: made from another map mm.map (its content changed)" \
    "$F" merge mm.sweep MM M1 M2
refused "a resume after the map was edited is refused" 2 \
    "frictris: M1: error: made from another map mm.map (its content changed): restore it, or give another --out" \
    "$F" sweep mm.sweep --shard 1/2 --out M1
refused "--status after the map was edited is refused" 2 \
    "frictris: M1: error: made from another map mm.map (its content changed): restore it, or give another --out" \
    "$F" sweep mm.sweep --shard 1/2 --out M1 --status

# --- 5. lock files are never written through a link -------------------------
echo keep >p
mkdir -p L1/runs && ln -s ../p L1/lock
refused "sweep refuses a lock file that is a link" 2 \
    "frictris: L1/lock: error: the lock file is a symbolic link: remove it" \
    "$F" sweep a.sweep --out L1
cp -R aref L2 && ln -s ../p L2/lock
refused "fit's shared lock refuses a link too (it was truncated)" 2 \
    "frictris: L2/lock: error: the lock file is a symbolic link: remove it" \
    "$F" fit --sweep L2 --out L2fit
ln -s p LO.lock
refused "merge's OUT.lock that is a link is refused" 2 \
    "frictris: LO.lock: error: the lock file is a symbolic link: remove it" \
    "$F" merge a.sweep LO s1 s2

# --- 6. the sweep text tells values apart -------------------------------------
mkdir -p 'd map:e' e && cp m6.map 'd map:e/m.map' && cp m6.map e/m.map && cp m6.map d
printf 'taps = 2\ninit = map:"d map:e/m.map"\n' >q1.sweep
printf 'taps = 2\ninit = map:d map:e/m.map\n' >q2.sweep
"$F" sweep q1.sweep --out Q 2>/dev/null || fail "q1"
grep -qx 'sweep init = map:"d map:e/m.map"' Q/manifest && ok "a map path with a space is quoted in the manifest" ||
    fail "manifest: $(grep init Q/manifest)"
refused "one value with a space and two values are different sweeps" 2 \
    "frictris: Q: error: made from another sweep (init = map:\"d map:e/m.map\" there, init = map:d map:e/m.map now): restore it, or give another --out" \
    "$F" sweep q2.sweep --out Q

# --- 7. output folders given as links, 8. a trailing slash ---------------------
mkdir E && ln -s E LE
out=$("$F" merge a.sweep LE s1 s2 2>&1)
[ $? -eq 0 ] && [ "$out" = "merged 8 runs from 2 folders into LE" ] && [ -L LE ] && diff -r aref E >/dev/null &&
    ok "merge into a link to a folder writes the folder, the link stays" || fail "merge LE: $out"
ln -s nowhere/x LX
refused "merge into a link into a missing folder is refused before any work" 2 \
    "frictris: LX: error: a symbolic link to nowhere/x, whose folder nowhere does not exist" \
    "$F" merge a.sweep LX s1 s2
refused "fit --out a link into a missing folder is refused before any work" 2 \
    "frictris: LX: error: a symbolic link to nowhere/x, whose folder nowhere does not exist" \
    "$F" fit --sweep aref --out LX
refused "sweep --out a link into a missing folder is refused" 2 \
    "frictris: LX: error: a symbolic link to nowhere/x, whose folder nowhere does not exist" \
    "$F" sweep a.sweep --out LX
ln -s newdir LS
"$F" sweep a.sweep --out LS 2>/dev/null && [ -L LS ] && diff -r aref newdir >/dev/null &&
    ok "sweep --out a dangling link into an existing folder makes the folder it points to" || fail "sweep LS: $(ls -l LS)"
mkdir FE && ln -s FE LF
"$F" fit --sweep aref --out LF >/dev/null 2>&1 && [ -L LF ] && diff -r fref FE >/dev/null &&
    ok "fit --out a link to a folder writes the folder" || fail "fit LF"
out=$("$F" merge a.sweep M6/ s1 s2 2>&1)
[ $? -eq 0 ] && [ "$out" = "merged 8 runs from 2 folders into M6/" ] && diff -r aref M6 >/dev/null && [ ! -e M6.lock ] &&
    ok "merge into OUT/ (a trailing slash)" || fail "merge M6/: $out"
"$F" fit --sweep aref/ --out F6/ >/dev/null 2>&1 && diff -r fref F6 >/dev/null && ok "fit --out OUT/" || fail "fit F6/"

# --- 9. a forged index whose manifest line is recomputed ---------------------
# fnv FILE: its 64-bit FNV-1a (FORMATS.md 8), as the manifest writes it
fnv() {
    h=-3750763034362895579
    for b in $(od -An -v -tu1 "$1"); do h=$(((h ^ b) * 1099511628211)); done
    printf '%016x\n' "$h"
}
# forge SED: FG is aref with the index edited by SED, the manifest's index line recomputed
forge() {
    rm -rf FG && cp -R aref FG && sed "$1" aref/index.csv >FG/index.csv &&
        sed "s/^index .*/index $(wc -c <FG/index.csv | tr -d ' ') $(fnv FG/index.csv)/" aref/manifest >FG/manifest
}
forge "3s|,runs/.*|,runs/$R0.csv|"
refused "an index that names one trace twice is refused" 2 \
    "frictris: FG/index.csv:3:1: error: not the index of the runs its manifest records (its sweep gives: 1,6,6,2,20,2,runs/$R1.csv)" \
    "$F" fit --sweep FG --out FGfit
forge '1s|w_c,taps|taps,w_c|'
refused "an index whose header keys are swapped is refused" 2 \
    "frictris: FG/index.csv:1:1: error: not the index of the runs its manifest records (its sweep gives: run,width,height,w_c,taps,seed,trace)" \
    "$F" fit --sweep FG --out FGfit
forge '2s|^0,6,6,2,|0,6,6,3,|'
refused "an index value changed (2 to 3) is refused" 2 \
    "frictris: FG/index.csv:2:1: error: not the index of the runs its manifest records (its sweep gives: 0,6,6,2,20,1,runs/$R0.csv)" \
    "$F" fit --sweep FG --out FGfit
forge '2s|^0,6,6,2,|0,6,6,2.0,|'
refused "an index value respelt (2 as 2.0, splitting a point) is refused" 2 \
    "frictris: FG/index.csv:2:1: error: not the index of the runs its manifest records (its sweep gives: 0,6,6,2,20,1,runs/$R0.csv)" \
    "$F" fit --sweep FG --out FGfit
forge '1s|$|,x|;2,$s|$|,1|'
refused "an index with an extra column is refused" 2 \
    "frictris: FG/index.csv:1:1: error: not the index of the runs its manifest records (its sweep gives: run,width,height,w_c,taps,seed,trace)" \
    "$F" fit --sweep FG --out FGfit
long=$(printf '%4100s' '' | tr ' ' a)
forge "2s|runs/[^,]*\.csv|$long|"
refused "an index path of 4096 bytes or more goes through the path validator" 2 \
    "frictris: FG/$(printf '%197s' '' | tr ' ' a)...: error: path longer than 4095 bytes" \
    "$F" fit --sweep FG --out FGfit
rm -rf FG && cp -R aref FG && echo "run width=99_seed=1 trace 1 0000000000000000" >>FG/manifest
n=$(wc -l <FG/manifest | tr -d ' ')
refused "fit refuses a manifest that lists a run its sweep does not have" 2 \
    "frictris: FG/manifest:$n:5: error: run width=99_seed=1 is not a run of the sweep: the manifest lists the runs of its sweep only" \
    "$F" fit --sweep FG --out FGfit
refused "merge refuses it too" 2 \
    "frictris: FG/manifest:$n:5: error: run width=99_seed=1 is not a run of the sweep: the manifest lists the runs of its sweep only" \
    "$F" merge a.sweep FGm FG
refused "and --status" 2 \
    "frictris: FG/manifest:$n:5: error: run width=99_seed=1 is not a run of the sweep: the manifest lists the runs of its sweep only" \
    "$F" sweep a.sweep --out FG --status

# --- 10. pipes in a sweep folder ------------------------------------------------
for f in manifest index.csv "runs/$R0.csv"; do
    rm -rf FF && cp -R aref FF && rm "FF/$f" && mkfifo "FF/$f"
    case $f in
    runs/*) want="frictris: FF: error: run $R0: its trace is not a regular file" ;;
    *) want="frictris: FF/$f: error: is a FIFO, not a regular file" ;;
    esac
    refused "fit --sweep refuses a FIFO as $f (it hung)" 2 "$want" timeout 10 "$F" fit --sweep FF --out FFfit
done
rm -rf FF && cp -R aref FF && rm FF/manifest && mkfifo FF/manifest
refused "merge refuses a FIFO manifest" 2 "frictris: FF/manifest: error: is a FIFO, not a regular file" timeout 10 "$F" merge a.sweep FFm FF
rm -rf FF && cp -R aref FF && rm "FF/runs/$R0.csv" && mkfifo "FF/runs/$R0.csv"
refused "a resume refuses a FIFO as a run's trace (it would hang)" 2 \
    "frictris: FF/runs/$R0.csv: error: not a regular file: remove it to run the run again" \
    timeout 10 "$F" sweep a.sweep --out FF

# --- 11. one line for one failure ---------------------------------------------
refused "merge of overlapping shards: one line" 2 \
    "frictris: merge: run $R0 is in both s1 and aref (and 7 more): nothing merged" \
    "$F" merge a.sweep MO s1 s2 aref

# --- 12. a strict manifest; quoted scene and out paths ---------------------------
rm -rf LZ && cp -R aref LZ && sed 's/^index \([0-9]*\)/index 000\1/;s/ trace \([0-9]*\)/ trace 0\1/' aref/manifest >LZ/manifest
"$F" fit --sweep LZ --out LZfit >/dev/null 2>&1 && diff -r fref LZfit >/dev/null &&
    ok "manifest sizes with leading zeros are read (FORMATS.md 0)" || fail "leading zeros"
n=$(grep -n '^index' aref/manifest | cut -d: -f1)
rm -rf DS && cp -R aref DS && sed 's/^index /index  /' aref/manifest >DS/manifest
refused "a manifest line with two spaces is refused" 2 \
    "frictris: DS/manifest:$n:7: error: two spaces: the fields are separated by one space" \
    "$F" fit --sweep DS --out DSfit
sed 's/^\(index .*\)$/\1 /' aref/manifest >DS/manifest
c=$(grep '^index' DS/manifest | wc -c | tr -d ' ')
refused "a manifest line with a space at its end is refused" 2 \
    "frictris: DS/manifest:$n:$((c - 1)): error: a space at the end: the fields are separated by one space" \
    "$F" fit --sweep DS --out DSfit
printf 'q = 0.5\n' >'my base.scene'
printf 'scene = "my base.scene"\nout = "o ut"\ntaps = 2\n' >qs.sweep
"$F" sweep qs.sweep 2>/dev/null && [ -f "o ut/index.csv" ] && grep -qx 'scene q = 0.5' "o ut/manifest" &&
    ok "scene and out take quoted paths" || fail "quoted scene/out: $(ls)"
printf 'taps = 1\nscene = "no such.scene"\n' >ns.sweep
refused "an unreadable base scene is refused at the sweep's scene line" 2 \
    "frictris: ns.sweep:2:9: error: the scene no such.scene: cannot read: No such file or directory" \
    "$F" sweep ns.sweep
refused "merge too" 2 \
    "frictris: ns.sweep:2:9: error: the scene no such.scene: cannot read: No such file or directory" \
    "$F" merge ns.sweep NSm s1

# --- 13. contradictory options -------------------------------------------------
refused "sweep --status --wait is refused" 2 \
    "frictris: error: option '--status' takes no --wait: it only reports (see frictris --help)" \
    "$F" sweep a.sweep --out aref --status --wait
refused "sweep --status -j 3 is refused" 2 \
    "frictris: error: option '--status' takes no -j: it only reports (see frictris --help)" \
    "$F" sweep a.sweep --out aref --status -j 3

# === the third hostile pass on sweep folders (issue 10) =======================
# inputs that are files the command writes (1), OUT/runs as a link (2), a
# hard-linked lock file (3), empty quoted paths (4: tests/bad-inputs), a
# refusal that creates nothing (5), inputs in a dead attempt's folder (6),
# OUT/. and OUT// (7), values, not spellings, compared (8)
mkdir "$tmp/w/p14" && cd "$tmp/w/p14" || exit 1
cp ../p2/a.sweep ../p2/m6.map . && cp -R ../p2/s1 ../p2/s2 ../p2/aref ../p2/fref .
printf 'q = 0.5\n' >base.scene

# --- 1. no input is a file the sweep writes ------------------------------------
mkdir o3 && cp base.scene o3/index.csv && printf 'scene = index.csv\nw_c = 2 inf\ntaps = 2\nout = .\n' >o3/s.sweep
refused "sweep refuses a base scene that is OUT/index.csv (it was overwritten, exit 0)" 2 \
    "frictris: error: the base scene o3/index.csv and the index o3/index.csv are the same file: the input would be overwritten" \
    "$F" sweep o3/s.sweep
mkdir o4 && printf 'w_c = 2 inf\ntaps = 2\nout = .\n' >o4/index.csv
refused "sweep refuses a sweep file that is OUT/index.csv" 2 \
    "frictris: error: the sweep file o4/index.csv and the index o4/index.csv are the same file: the input would be overwritten" \
    "$F" sweep o4/index.csv
printf 'taps = 2\nmaps = yes\ninit = map:m6.map\n' >mo.sweep
"$F" sweep mo.sweep --out mo 2>/dev/null || fail "p3: the sweep mo"
RM=mo/runs/taps=2_init=map_m6.map_seed=1.map
printf 'taps = 2\nmaps = yes\ninit = map:m6.map map:%s\n' "$RM" >mi.sweep
refused "sweep refuses an init map that is a run's map of its folder" 2 \
    "frictris: error: the map $RM is in the runs folder mo/runs: the input would be overwritten" \
    "$F" sweep mi.sweep --out mo
refused "merge refuses it too (its OUT)" 2 \
    "frictris: error: the map $RM is in the runs folder mo/runs: the input would be overwritten" \
    "$F" merge mi.sweep mo mo
ln "$RM" hard.map
printf 'taps = 2\nmaps = yes\ninit = map:m6.map map:hard.map\n' >mh.sweep
refused "sweep refuses an init map hard-linked to a run's map" 2 \
    "frictris: error: the map hard.map and the run's map $RM are the same file: the input would be overwritten" \
    "$F" sweep mh.sweep --out mo

# --- 2. OUT/runs is a real folder -----------------------------------------------
mkdir o5 && ln -s ../aref/runs o5/runs
refused "sweep refuses OUT/runs that is a link (another folder's runs were destroyed)" 2 \
    "frictris: o5/runs: error: a symbolic link: a sweep folder's runs must be a real folder" \
    "$F" sweep a.sweep --out o5
cp -R aref o6 && rm -r o6/runs && ln -s ../aref/runs o6/runs
refused "fit --sweep refuses a folder whose runs are a link" 2 \
    "frictris: o6/runs: error: a symbolic link: a sweep folder's runs must be a real folder" \
    "$F" fit --sweep o6 --out o6fit
refused "merge refuses a shard whose runs are a link" 2 \
    "frictris: o6/runs: error: a symbolic link: a sweep folder's runs must be a real folder" \
    "$F" merge a.sweep o6m o6
refused "merge refuses an OUT whose runs are a link" 2 \
    "frictris: o6/runs: error: a symbolic link: a sweep folder's runs must be a real folder" \
    "$F" merge a.sweep o6 s1 s2

# --- 3. a lock file with another name -------------------------------------------
echo precious >p.txt && ln p.txt mm4.lock
refused "merge refuses an OUT.lock hard-linked to another file (the pid was written into it)" 2 \
    "frictris: mm4.lock: error: the lock file has another name (a hard link): remove it" \
    "$F" merge a.sweep mm4 s1 s2
mkdir L3 && ln p.txt L3/lock
refused "sweep refuses a hard-linked OUT/lock" 2 \
    "frictris: L3/lock: error: the lock file has another name (a hard link): remove it" \
    "$F" sweep a.sweep --out L3

# --- 5. a refused sweep creates nothing ------------------------------------------
mkdir g && echo junk >g/manifest
refused "a sweep refused for its manifest creates nothing (OUT/runs was made)" 2 \
    "frictris: g/manifest:1:1: error: not a sweep manifest (its first line must be 'frictris sweep manifest 1')" \
    "$F" sweep a.sweep --out g

# --- 6. the inputs in a dead attempt's folder are kept --------------------------
T6=mb.tmp.$dead@$host
for x in aaaaaa bbbbbb cccccc dddddd; do mkdir "$T6.$x" && touch "$T6.$x/.frictris-temporary"; done
cp base.scene "$T6.bbbbbb/" && cp m6.map "$T6.cccccc/"
printf 'scene = ../%s/base.scene\ntaps = 2\ninit = map:../%s/m6.map\n' "$T6.bbbbbb" "$T6.cccccc" >"$T6.aaaaaa/b.sweep"
"$F" sweep "$T6.aaaaaa/b.sweep" --out bsh 2>/dev/null || fail "p3: the sweep bsh"
"$F" merge "$T6.aaaaaa/b.sweep" mb bsh >/dev/null 2>"$H/e.txt" && diff -r bsh mb >/dev/null &&
    [ -f "$T6.aaaaaa/b.sweep" ] && [ -f "$T6.bbbbbb/base.scene" ] && [ -f "$T6.cccccc/m6.map" ] && [ ! -e "$T6.dddddd" ] &&
    ok "merge keeps the dead attempt's folders that hold its sweep file, base scene and map (it deleted them)" ||
    fail "merge of inputs in dead temporaries: $(cat "$H/e.txt"): $(ls -d mb*)"
cp -R aref "fo.tmp.$dead@$host.eeeeee" && touch "fo.tmp.$dead@$host.eeeeee/.frictris-temporary"
"$F" fit --sweep "fo.tmp.$dead@$host.eeeeee" --out fo >/dev/null 2>&1 && diff -r fref fo >/dev/null &&
    [ -f "fo.tmp.$dead@$host.eeeeee/manifest" ] && ok "fit keeps a dead attempt's folder that is its sweep folder" ||
    fail "fit of a dead temporary: $(ls -d fo*)"

# --- 7. OUT/. and OUT// ---------------------------------------------------------
mkdir fz7
"$F" fit --sweep aref --out fz7/. >/dev/null 2>&1 && diff -r fref fz7 >/dev/null && [ "$(ls -d fz7*)" = fz7 ] &&
    ok "fit --out OUT/. of an empty folder (it was 'not empty')" || fail "fit fz7/.: $(ls -d fz7*)"
out=$("$F" merge a.sweep mm5/. s1 s2 2>&1)
[ $? -eq 0 ] && [ "$out" = "merged 8 runs from 2 folders into mm5/." ] && diff -r aref mm5 >/dev/null && [ "$(ls -d mm5*)" = mm5 ] &&
    ok "merge into OUT/. (it said 'mm5/..lock: cannot create the lock file')" || fail "merge mm5/.: $out"
mkdir sw7
"$F" sweep a.sweep --out sw7//./ 2>/dev/null && diff -r aref sw7 >/dev/null && [ "$(ls -d sw7*)" = sw7 ] &&
    ok "sweep --out OUT//./" || fail "sweep sw7//./: $(ls -d sw7*)"

# --- 8. values, not spellings ------------------------------------------------------
cp m6.map z.map && printf 'taps = 2\ninit = map:z.map\n' >z.sweep
"$F" sweep z.sweep --out Z 2>/dev/null || fail "p3: the sweep Z"
cp -R Z Z0 && sed 's/^map z\.map \([0-9]*\)/map "z.map" 0\1/' Z/manifest >Z0/manifest
"$F" sweep z.sweep --out Z0 --status >/dev/null 2>"$H/e.txt" && "$F" merge z.sweep Zm Z0 >/dev/null 2>>"$H/e.txt" &&
    diff -r Z Zm >/dev/null && ok "a manifest map line spelt otherwise (0101, quoted) is the same map" ||
    fail "a respelt map line: $(cat "$H/e.txt")"
mkdir d && cp m6.map d/x.map && ln -s d dl
for v in ./d/x.map d//x.map dl/x.map; do
    printf 'taps = 1\ninit = map:d/x.map map:%s\n' "$v" >dup.sweep
    refused "a map listed twice, spelt $v" 2 \
        "frictris: dup.sweep:2:20: error: init: the value map:$v is the map d/x.map, listed twice: list each value once" \
        "$F" sweep dup.sweep --out DUP
done
ln -s s1 s1link
refused "merge of one folder given twice, through a link: said as such" 2 \
    "frictris: s1link: error: the same sweep folder as s1: give each once" \
    "$F" merge a.sweep MS s1 s2 s1link
cd "$tmp/w" || exit 1

# --- 14. sweep --out never takes a user's folder for its own (issue 22): a
# folder without a manifest holding an index.csv was overwritten
mkdir "$tmp/w/ours" && cd "$tmp/w/ours" || exit 1
printf 'width = 6\nseeds = 2\ntaps = 5\n' >a.sweep
mkdir user && printf 'my,own,table\n1,2,3\n' >user/index.csv
refused "a folder with a user's index.csv and no manifest is refused, untouched" 2 \
    "frictris: user: error: not empty and not a sweep folder: it has no manifest, and its index.csv is not this sweep's index; give another --out" \
    "$F" sweep a.sweep --out user -j 1
mkdir notes && echo mine >notes/b.txt && echo mine >notes/a.txt
refused "a folder of other files is refused, naming the first" 2 \
    "frictris: notes: error: not empty and not a sweep folder: it has no manifest, and a.txt is not a sweep's file; give another --out" \
    "$F" sweep a.sweep --out notes -j 1
mkdir runsonly runsonly/runs && echo mine >runsonly/runs/x
refused "a folder whose runs hold files, with no index" 2 \
    "frictris: runsonly: error: not empty and not a sweep folder: it has no manifest, and its runs folder holds files, with no index.csv; give another --out" \
    "$F" sweep a.sweep --out runsonly -j 1
refused "--status refuses it too" 2 \
    "frictris: user: error: not empty and not a sweep folder: it has no manifest, and its index.csv is not this sweep's index; give another --out" \
    "$F" sweep a.sweep --out user --status
"$F" sweep a.sweep --out ref -j 1 2>/dev/null || fail "ours: the reference sweep"
# a first attempt killed before its manifest: the lock, an empty runs
# folder, its index (or its temporary): ours, finished as a fresh sweep
for left in "lock runs" "lock runs index.csv" "runs index.csv.tmp.1@00000000.abcdef"; do
    rm -rf early && mkdir early
    for x in $left; do
        case $x in
        runs) mkdir early/runs ;;
        index.csv) cp ref/index.csv early/ ;;
        *) : >"early/$x" ;;
        esac
    done
    if "$F" sweep a.sweep --out early -j 1 2>/dev/null && diff -r -x lock -x 'index.csv.tmp.*' ref early >/dev/null; then
        ok "a folder of an attempt killed before its manifest ($left) is ours: finished"
    else
        fail "a folder holding $left: not finished like ref"
    fi
done
cd "$tmp/w" || exit 1

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
