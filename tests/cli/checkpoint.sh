#!/usr/bin/env bash
# checkpoint.sh FRICTRIS - checkpoints and resume (spec/FORMATS.md section 11):
#
#   1. the property: a run killed with SIGKILL at random moments and resumed
#      each time (by the other engine every other time) until it finishes
#      gives the trace, final map and final loads of the uninterrupted run,
#      byte for byte; >= 20 kills over scenes of both schedules and engines;
#   2. SIGTERM, SIGINT and SIGHUP stop a run at a tap boundary with exit
#      status 3 and its checkpoint; SIGUSR1 writes one and the run goes on;
#      a run stopped and resumed 12 times still gives the same bytes;
#   3. the options a checkpointed run refuses (the refusals of a checkpoint
#      itself are cases of tests/bad-inputs/CATALOGUE, ck-*);
#   4. a trace longer than the checkpoint's (cut), and a resume at tap 0;
#   5. the vector spec/vectors/checkpoint/ (VECTORS, the second argument):
#      its checkpoint resumed by each engine gives its trace and map.
#
# The kill times come from bash's RANDOM seeded with SEED (default 12); a
# failure prints the seed and the scene.  Prints "ok: ..." lines; exit 1 on
# the first failure.
set -u
F=$1
case $F in /*) ;; *) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
V=${2:-} # the vectors (section 5), before `set --` takes the arguments
[ -z "$V" ] || V=$(cd "$V" && pwd)
SEED=${SEED:-12}
RANDOM=$SEED
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-checkpoint.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
fail() {
    echo "FAIL: $* (SEED=$SEED)" >&2
    exit 1
}
same() { # same A B: the run's three outputs are byte-identical
    for ext in csv map loads; do
        cmp -s "$1.$ext" "$2.$ext" || fail "$1.$ext differs from $2.$ext"
    done
}

# ------------------------------------------------ 1. SIGKILL, resume, repeat
# Each scene takes about 1 s uninterrupted (3-5 s under the sanitizers and
# coverage).
scenes=(
    "--set width=40 --set height=40 --set taps=10000 --set engine=ref --set w_c=10"
    "--set width=40 --set height=40 --set taps=20000 --set engine=fast --set w_c=20"
    "--set width=16 --set height=16 --set taps=15000 --set engine=ref --set schedule=move --set record=rho,mu,R,phi,N,mu_pile"
    "--set width=24 --set height=24 --set taps=8000 --set engine=fast --set schedule=move --set q=0.3"
)
kills=0
for k in "${!scenes[@]}"; do
    s=${scenes[$k]}
    t0=$(date +%s%N)
    # shellcheck disable=SC2086 # the scene's options are words
    "$F" run $s --trace u$k.csv --final-map u$k.map --final-loads u$k.loads ||
        fail "the uninterrupted run of $s"
    # the kills come after 20 ms to a quarter of the uninterrupted run's
    # time, whatever this build's and this machine's speed: about 8 a scene
    ms=$((($(date +%s%N) - t0) / 4000000))
    [ $ms -gt 25 ] || ms=25
    rm -f k$k.*
    engine=$(echo "$s" | sed 's/.*engine=\([a-z]*\).*/\1/')
    attempts=0 done=no
    while [ $done = no ]; do
        attempts=$((attempts + 1))
        [ $attempts -le 60 ] || fail "scene $k did not finish in 60 attempts"
        if [ -f k$k.ck ]; then
            other=$([ "$engine" = ref ] && echo fast || echo ref)
            [ $((attempts % 2)) -eq 0 ] && engine=$other # R14: either engine resumes
            set -- --resume k$k.ck --set engine=$engine
        else
            # shellcheck disable=SC2086
            set -- $s --checkpoint k$k.ck --checkpoint-every 97
        fi
        "$F" run "$@" --trace k$k.csv --final-map k$k.map --final-loads k$k.loads 2>k$k.err &
        pid=$!
        d=$((20 + RANDOM % (ms - 19)))
        sleep "$((d / 1000)).$(printf %03d $((d % 1000)))"
        if kill -KILL $pid 2>/dev/null; then
            wait $pid 2>/dev/null
            kills=$((kills + 1))
        else
            wait $pid || fail "scene $k attempt $attempts: exit $? ($(cat k$k.err))"
            done=yes
        fi
    done
    same u$k k$k
    [ ! -e k$k.ck ] || fail "scene $k: the checkpoint stayed after the run finished"
    echo "ok: scene $k killed and resumed $((attempts - 1)) times: the same bytes"
done
[ $kills -ge 20 ] || fail "only $kills kills (need >= 20): the runs are too short for the kill times"
echo "ok: $kills SIGKILLs over ${#scenes[@]} scenes (tap and move, ref and fast)"

# ------------------------------------------------ 2. the stop signals
s="--set width=40 --set height=40 --set taps=30000 --set engine=fast"
# shellcheck disable=SC2086
"$F" run $s --trace u.csv --final-map u.map --final-loads u.loads || fail "reference run"
stops=0
for sig in TERM INT HUP TERM INT HUP TERM INT HUP TERM INT HUP; do
    if [ -f s.ck ]; then set -- --resume s.ck; else
        # shellcheck disable=SC2086
        set -- $s --checkpoint s.ck
    fi
    "$F" run "$@" --trace s.csv --final-map s.map --final-loads s.loads 2>s.err &
    pid=$!
    sleep 0.08
    kill -$sig $pid 2>/dev/null
    wait $pid
    st=$?
    [ $st -eq 0 ] && break
    [ $st -eq 3 ] || fail "SIG$sig: exit status $st, not 3 ($(cat s.err))"
    grep -q "^frictris: stopped by signal [0-9]* after tap [0-9]* of 30000: checkpoint s.ck written; continue with frictris run --resume s.ck --trace s.csv --final-map s.map --final-loads s.loads$" s.err ||
        fail "SIG$sig: the message: $(cat s.err)"
    [ ! -e s.map ] && [ ! -e s.loads ] || fail "SIG$sig: a final output exists after a stop"
    ls ./*.tmp.* >/dev/null 2>&1 && fail "SIG$sig: a temporary is left: $(ls ./*.tmp.*)"
    stops=$((stops + 1))
done
"$F" run --resume s.ck --trace s.csv --final-map s.map --final-loads s.loads 2>/dev/null ||
    [ ! -e s.ck ] || fail "the last resume"
same u s
[ $stops -ge 10 ] || fail "only $stops stops took effect"
echo "ok: stopped by SIGTERM, SIGINT, SIGHUP $stops times (exit 3) and resumed: the same bytes"

# SIGUSR1: a checkpoint, and the run goes on to the same end.
# shellcheck disable=SC2086
"$F" run $s --checkpoint v.ck --trace v.csv --final-map v.map --final-loads v.loads 2>v.err &
pid=$!
sleep 0.3
rm -f v.ck
kill -USR1 $pid
for _ in $(seq 100); do [ -f v.ck ] && break; sleep 0.02; done
[ -f v.ck ] || fail "SIGUSR1 wrote no checkpoint"
cp v.ck v.kept
wait $pid || fail "the run after SIGUSR1: $(cat v.err)"
same u v
grep -q "^tap [1-9]" v.kept || fail "SIGUSR1's checkpoint is not after a tap"
echo "ok: SIGUSR1 wrote a checkpoint ($(sed -n 4p v.kept)) and the run went on to the same bytes"

# ------------------------------------------------ 3. options refused
refuse() { # refuse STATUS MESSAGE ARGS...: the exit status, the exact line, no stdout
    want_st=$1 want=$2
    shift 2
    cp u.csv r.csv
    "$F" run "$@" >r.out 2>r.err
    st=$?
    [ $st -eq "$want_st" ] || fail "$*: exit $st, not $want_st ($(cat r.err))"
    [ "$(cat r.err)" = "frictris: $want" ] || fail "$*: the message: $(cat r.err)"
    [ ! -s r.out ] || fail "$*: wrote to stdout"
    cmp -s u.csv r.csv || fail "$*: changed the trace"
    ls ./*.tmp.* >/dev/null 2>&1 && fail "$*: left a temporary"
    echo "ok: refused: $*"
}
refuse 2 "error: a checkpointed run needs --trace FILE: its trace is written in place, to be continued, and standard output cannot be (see frictris --help)" --checkpoint r.ck
refuse 2 "error: --draws cannot be combined with checkpoints: a draw log is written whole, from tap 0, by one process (see frictris --help)" --checkpoint r.ck --trace r.csv --draws r.draws
refuse 2 "error: --checkpoint-every needs --checkpoint FILE (or --resume FILE) (see frictris --help)" --checkpoint-every 5 --trace r.csv
refuse 2 "error: --checkpoint-every 0: expected a number of taps in [1, 1000000000000] (see frictris --help)" --checkpoint r.ck --checkpoint-every 0 --trace r.csv
refuse 2 "error: --checkpoint-seconds 1e3: expected a number of seconds in [1, 4294967295] (see frictris --help)" --checkpoint r.ck --checkpoint-seconds 1e3 --trace r.csv
refuse 2 "gone.ck: error: cannot read: No such file or directory" --resume gone.ck --trace r.csv
refuse 2 "r.csv:1:1: error: not a frictris checkpoint: the first line must be 'frictris checkpoint 1'" --resume r.csv --trace r.csv
[ ! -e r.ck ] || fail "a refused run wrote its checkpoint"

# ------------------------------------------------ 4. the edges
# tap 0: a checkpoint right after the initial packing, resumed by the other engine
"$F" run $s --checkpoint z.ck --checkpoint-every 1000000 --trace z.csv --final-map z.map \
    --final-loads z.loads &
pid=$!
for _ in $(seq 200); do [ -f z.ck ] && break; sleep 0.005; done
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
if [ -f z.ck ] && grep -q "^tap 0$" z.ck; then
    "$F" run --resume z.ck --set engine=ref --trace z.csv --final-map z.map --final-loads z.loads ||
        fail "resume at tap 0"
    same u z
    echo "ok: a checkpoint at tap 0 resumed by the other engine: the same bytes"
else
    echo "ok: (the run passed tap 0's checkpoint before the kill; tap 0 is covered by the vectors)"
fi
# a trace longer than the checkpoint's: cut to its length
# shellcheck disable=SC2086
"$F" run $s --checkpoint l.ck --checkpoint-every 1000 --trace l.csv --final-map l.map \
    --final-loads l.loads &
pid=$!
for _ in $(seq 400); do grep -qs "^tap [1-9]" l.ck && break; sleep 0.01; done
sleep 0.05
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
grep -qs "^tap [1-9][0-9]*000$" l.ck || fail "no checkpoint after a multiple of 1000 taps"
bytes=$(sed -n 's/^trace \([0-9]*\) .*/\1/p' l.ck)
printf '99999,junk the run did not write\n' >>l.csv # longer, whatever the kill's moment
[ "$(wc -c <l.csv)" -gt "$bytes" ] || fail "the trace is not longer than its checkpoint's"
"$F" run --resume l.ck --trace l.csv --final-map l.map --final-loads l.loads ||
    fail "resume with a longer trace"
same u l
echo "ok: a trace longer than its checkpoint's $bytes bytes is cut and continued"
# init = map, resumed with its scene file from another folder (the map's
# path is spelt otherwise there, and the box is the map's)
"$F" run --set width=12 --set height=10 --set taps=0 --final-map m.map --trace /dev/null
printf 'init = map:m.map\ntaps = 200000\nengine = fast\n' >ms.scene
"$F" run ms.scene --trace um.csv --final-map um.map || fail "init = map: the uninterrupted run"
"$F" run ms.scene --trace tm.csv --final-map tm.map --checkpoint m.ck 2>/dev/null &
pid=$!
for _ in $(seq 400); do [ -f m.ck ] && break; sleep 0.01; done
sleep 0.1
kill -TERM $pid
wait $pid
[ $? -eq 3 ] || fail "init = map: the stop"
mkdir -p sub && cp ms.scene m.map sub/
"$F" run sub/ms.scene --resume m.ck --trace tm.csv --final-map tm.map ||
    fail "init = map: resumed with its scene file from another folder"
cmp -s um.csv tm.csv && cmp -s um.map tm.map || fail "init = map: the resumed run differs"
echo "ok: init = map resumed with its scene file given from another folder: the same bytes"
# a new run refuses to start over a checkpoint that is there
printf 'x' >there.ck
refuse 2 "there.ck: error: a checkpoint is there: continue its run with --resume there.ck, or remove it to start the run again" --checkpoint there.ck --trace r.csv

# ------------------------------------------------ 5. the vector
if [ -n "$V" ]; then
    for engine in ref fast; do
        cp "$V/checkpoint/small.tap10.csv" vec.csv
        cp "$V/checkpoint/small.tap10.ckpt" vec.ckpt
        "$F" run --resume vec.ckpt --set engine=$engine --trace vec.csv --final-map vec.map ||
            fail "the vector's resume ($engine)"
        cmp -s vec.csv "$V/checkpoint/small.csv" && cmp -s vec.map "$V/checkpoint/small.map" ||
            fail "the vector's resume ($engine) differs from small.csv / small.map"
        [ ! -e vec.ckpt ] || fail "the vector's checkpoint stayed after its run ended"
        echo "ok: spec/vectors/checkpoint: resumed at tap 10 by engine = $engine: small.csv, small.map"
    done
fi
echo "ok: all"
