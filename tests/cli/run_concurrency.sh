#!/usr/bin/env bash
# run_concurrency.sh FRICTRIS - two processes on one checkpointed run
# (spec/FORMATS.md section 6, "Locks"; issue 22's "Done when"):
#
#   - "resume": two `run --resume c.ckpt --trace t.csv` of one checkpoint,
#     the second started 0-40 ms after the first, whichever locks first;
#   - "live": a `run --resume` started 0-40 ms after a new `run
#     --checkpoint c.ckpt` has taken its lock (before its rain, or during
#     its taps);
#
# 20 times each, a random signal (SIGTERM, SIGINT or SIGKILL) sent to a
# random one of the two 0-60 ms after the second started.  Every time:
# exactly one process is refused, at once, exit 1, with the one line
# "c.ckpt: error: the checkpoint is in use by another frictris process (pid
# P); ..." (P the other's pid) and nothing on stdout (one killed before it
# could be refused touched nothing, and a third process is then tried and
# refused instead); the survivor ends (exit 0), or stops (exit 3) or dies
# (SIGKILL) and is resumed - or run again when it died before its first
# checkpoint - until it ends; its trace, final map and final loads are then
# byte-identical to an uninterrupted run's; no process, lock file or
# temporary is left.
#
# The delays, signals and targets come from bash's RANDOM seeded with SEED
# (default 22, printed); a failure prints it.  About 30 s.
set -u
F=$1
case $F in /*) ;; *) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
SEED=${SEED:-22}
RANDOM=$SEED
echo "seed: SEED=$SEED"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-concurrency.XXXXXX") || exit 1
started=()
cleanup() {
    for p in "${started[@]}"; do kill -KILL "$p" 2>/dev/null; done
    rm -rf "$tmp"
}
trap cleanup EXIT
cd "$tmp" || exit 1
trial=""
fail() {
    echo "FAIL: $trial: $* (SEED=$SEED)" >&2
    exit 1
}
HINT="wait for its run to end, or stop it first"
# The runs must overlap whatever the machine's speed (a run that ends
# before the second process starts tests nothing): the taps are scaled so
# that an uninterrupted run lasts about 0.6 s here, 20 to 60 times the
# delays below (3000 taps at least, 200000 at most).
BOX="--set width=16 --set height=16 --set engine=ref"
t0=$EPOCHREALTIME
# shellcheck disable=SC2086 # the options are words
"$F" run $BOX --set taps=3000 >/dev/null || fail "the calibration run"
us=$(((${EPOCHREALTIME/./} - ${t0/./}) + 1))
TAPS=$((3000 * 600000 / us))
[ $TAPS -ge 3000 ] || TAPS=3000
[ $TAPS -le 200000 ] || TAPS=200000
echo "taps: $TAPS (3000 taps took $((us / 1000)) ms)"
S="$BOX --set taps=$TAPS"
OUTS="--trace t.csv --final-map t.map --final-loads t.loads"
CK="--checkpoint c.ckpt --checkpoint-every $((TAPS / 30))"
# shellcheck disable=SC2086 # the options are words
"$F" run $S --trace u.csv --final-map u.map --final-loads u.loads || fail "the uninterrupted run"
pause() { # pause MAX: 0 to MAX ms
    local d=$((RANDOM % ($1 + 1)))
    sleep "$((d / 1000)).$(printf %03d $((d % 1000)))"
}
start() { # start NAME ARGS...: frictris run ARGS in the background, its pid in $NAME
    local name=$1
    shift
    "$F" run "$@" >"$name.out" 2>"$name.err" &
    printf -v "$name" %s $!
    started+=($!)
}
refused_by() { # refused_by NAME HOLDER_PID: NAME's exit was a refusal naming the holder
    [ "$(cat "$1.err")" = "frictris: c.ckpt: error: the checkpoint is in use by another frictris process (pid $2); $HINT" ] &&
        [ ! -s "$1.out" ]
}
finish() { # the survivor's run resumed (or run again) until it ends
    local tries=0
    while :; do
        tries=$((tries + 1))
        [ $tries -le 5 ] || fail "the run did not end in 5 attempts"
        if [ -e c.ckpt ]; then
            # shellcheck disable=SC2086
            "$F" run --resume c.ckpt $OUTS 2>f.err && return
        else # died before its first checkpoint: nothing to resume
            # shellcheck disable=SC2086
            "$F" run $S $CK $OUTS 2>f.err && return
        fi
        fail "finishing: exit $? ($(cat f.err))"
    done
}
signals=(TERM INT KILL)
declare -A seen
for kind in resume live; do
    for k in $(seq 20); do
        trial="$kind $k"
        rm -f t.* c.ckpt* ./*.out ./*.err
        if [ $kind = resume ]; then # a checkpoint to resume, after some taps
            # shellcheck disable=SC2086
            start P $S $CK $OUTS
            for _ in $(seq 300); do grep -qs '^tap [1-9]' c.ckpt && break; sleep 0.01; done
            kill -TERM "$P"
            wait "$P"
            [ $? -eq 3 ] || fail "the first run did not stop with exit 3 ($(cat P.err))"
            # shellcheck disable=SC2086
            start A --resume c.ckpt $OUTS
            pause 40
            # shellcheck disable=SC2086
            start B --resume c.ckpt $OUTS
        else
            # shellcheck disable=SC2086
            start A $S $CK $OUTS
            for _ in $(seq 300); do [ -s c.ckpt.lock ] && break; sleep 0.005; done
            [ -s c.ckpt.lock ] || fail "the run took no lock"
            pause 40
            # shellcheck disable=SC2086
            start B --resume c.ckpt $OUTS
        fi
        pause 60
        sig=${signals[$((RANDOM % 3))]}
        victim=$([ $((RANDOM % 2)) -eq 0 ] && echo A || echo B)
        kill -"$sig" "${!victim}" 2>/dev/null
        # the first to end: the one refused, or one killed before that
        wait -n -p first "$A" "$B" 2>/dev/null
        sf=$?
        [ "$first" = "$A" ] && loser=A survivor=B || loser=B survivor=A
        third=""
        if ! { [ $sf -eq 1 ] && refused_by $loser "${!survivor}"; }; then
            # killed before its refusal (it touched nothing), or stopped by
            # the signal (exit 3, its checkpoint written) before the other
            # tried the lock (a slow start, e.g. under ASan): a third is refused
            { [ $sf -eq $((128 + $(kill -l "$sig"))) ] || { [ $sf -eq 3 ] && [ "$sig" != KILL ]; }; } &&
                [ "$loser" = "$victim" ] && [ ! -s $loser.out ] ||
                fail "$loser ended first, not refused: exit $sf ($(cat $loser.err)); SIG$sig to $victim"
            # the survivor holds the lock before the third is tried (a slow
            # start, e.g. under ASan, would let the third take it first)
            for _ in $(seq 500); do
                [ "$(cat c.ckpt.lock 2>/dev/null)" = "${!survivor}" ] && break
                kill -0 "${!survivor}" 2>/dev/null || break
                sleep 0.01
            done
            if kill -0 "${!survivor}" 2>/dev/null; then
                # shellcheck disable=SC2086
                "$F" run --resume c.ckpt $OUTS >C.out 2>C.err
                sc=$?
                [ $sc -eq 1 ] && refused_by C "${!survivor}" || fail "the third: exit $sc ($(cat C.err))"
                third=" (SIG$sig before its refusal; a third refused)"
            else
                # both ended at once: the victim held the lock when the
                # other was refused, then died (wait -n reported it first);
                # its run is the one finished below
                wait "${!survivor}" 2>/dev/null
                so=$?
                [ $so -eq 1 ] && refused_by $survivor "${!loser}" ||
                    fail "the survivor ended before a third could be tried: exit $so ($(cat $survivor.err))"
                third=" (refused as SIG$sig killed $loser, the holder; its run finished)"
                t=$loser loser=$survivor survivor=$t
            fi
        fi
        if [ -n "${so+x}" ]; then
            ss=$sf
            unset so
        else
            wait "${!survivor}" 2>/dev/null
            ss=$?
        fi
        case $ss in
        0) ;;
        3) [ "$survivor" = "$victim" ] && [ "$sig" != KILL ] || fail "the survivor stopped (exit 3) unasked" ;;
        137 | 130 | 143) [ "$survivor" = "$victim" ] && [ $ss -eq $((128 + $(kill -l "$sig"))) ] ||
            fail "the survivor died unasked (exit $ss)" ;;
        *) fail "the survivor $survivor: exit $ss ($(cat $survivor.err))" ;;
        esac
        [ $ss -eq 0 ] || finish
        for ext in csv map loads; do
            cmp -s u.$ext t.$ext || fail "t.$ext differs from the uninterrupted run's (survivor exit $ss, SIG$sig to $victim)"
        done
        for p in "$A" "$B"; do kill -0 "$p" 2>/dev/null && fail "process $p still runs"; done
        ls ./*.lock ./*.tmp.* c.ckpt >/dev/null 2>&1 && fail "left: $(ls ./*.lock ./*.tmp.* c.ckpt 2>/dev/null)"
        seen["$kind $ss"]=1
        echo "ok: $trial: $loser refused$third, SIG$sig to $victim, the survivor's exit $ss: the same bytes"
    done
done
echo "ok: 40 trials; survivors' exits seen: ${!seen[*]}"
