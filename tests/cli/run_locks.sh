#!/usr/bin/env bash
# run_locks.sh FRICTRIS - the locks of a checkpointed run and its trace in
# place (spec/FORMATS.md section 6, "Locks" and "No destructive opens";
# section 11):
#
#   1. a second process on a run's checkpoint or trace - a second resume, a
#      resume while the run writes, a new run with the same checkpoint, or
#      with the same trace under its name, a symbolic link or a hard link -
#      is refused at once: exit 1, the exact line "PATH: error: the
#      checkpoint|trace is in use by another frictris process (pid P); ...",
#      P the holder's pid, nothing on stdout, the trace and the checkpoint
#      byte-identical (the holder is stopped with SIGSTOP meanwhile), and no
#      lock file or trace of its own left; the run then ends with the bytes
#      of an uninterrupted run; and so is any other output that would
#      replace its trace or checkpoint (a run without checkpoints, a
#      --final-map or --final-loads there);
#   2. a lock file that a SIGKILLed run left blocks nobody, and goes with
#      the next run;
#   3. an existing --trace stays byte-identical when a new checkpointed run
#      is killed during its rain, refused for memory (ulimit -v), or refused
#      for any reason; a trace that a refused run created is removed;
#   4. umask 0222: the trace a checkpointed run creates keeps its owner's
#      write bit, and the run's own "continue with frictris run --resume"
#      works (run as nobody when the test runs as root, who may write
#      anything).
#
# SECTIONS (default "1 2 3 4") runs some of them only (each fails on its
# own against a program without the locks).  Prints "ok: ..." lines; exit 1
# on the first failure.
set -u
F=$1
case $F in /*) ;; *) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-runlocks.XXXXXX") || exit 1
started=() # every process this test starts in the background
cleanup() {
    for p in "${started[@]}"; do kill -KILL "$p" 2>/dev/null; done
    rm -rf "$tmp"
}
trap cleanup EXIT
cd "$tmp" || exit 1
chmod 777 "$tmp" # section 4 runs as nobody
fail() {
    echo "FAIL: $*" >&2
    exit 1
}
ok() { echo "ok: $*"; }
want() { case " ${SECTIONS:-1 2 3 4} " in *" $1 "*) return 0 ;; esac; return 1; }
HINT="wait for its run to end, or stop it first"
S="--set width=24 --set height=24 --set taps=6000"
# shellcheck disable=SC2086 # the scene's options are words
"$F" run $S --trace u.csv --final-map u.map --final-loads u.loads || fail "the uninterrupted run"

# A run started in the background, stopped (SIGSTOP) once its lock is
# there and it has written a checkpoint after tap 0.
start_held() { # start_held CKPT TRACE ARGS...
    local ck=$1 tr=$2
    shift 2
    "$F" run "$@" --trace "$tr" --checkpoint "$ck" --checkpoint-every 50 2>held.err &
    held=$!
    started+=("$held")
    for _ in $(seq 200); do
        grep -qs '^tap [1-9]' "$ck" && break
        sleep 0.02
    done
    kill -STOP $held
    grep -qs '^tap [1-9]' "$ck" || fail "the run holding $ck wrote no checkpoint ($(cat held.err))"
}
ends_same() { # the held run, continued, ends with the uninterrupted run's bytes
    kill -CONT $held
    wait $held || fail "the held run: exit $? ($(cat held.err))"
    for ext in csv map loads; do cmp -s u.$ext h.$ext || fail "the held run's h.$ext differs"; done
    [ ! -e h.ckpt ] && [ ! -e h.ckpt.lock ] || fail "the held run left its checkpoint or its lock"
    ls ./*.tmp.* >/dev/null 2>&1 && fail "a temporary is left: $(ls ./*.tmp.*)"
}
refused() { # refused WHAT NAME ARGS...: refused for WHAT (checkpoint|trace) at NAME
    local what=$1 name=$2
    shift 2
    cp h.csv before.csv && cp h.ckpt before.ckpt
    : >r.out && : >r.err
    local files
    files=$(ls)
    "$F" run "$@" >r.out 2>r.err
    local st=$?
    [ $st -eq 1 ] || fail "$*: exit $st, not 1 ($(cat r.err))"
    [ "$(cat r.err)" = "frictris: $name: error: the $what is in use by another frictris process (pid $held); $HINT" ] ||
        fail "$*: the message: $(cat r.err)"
    [ ! -s r.out ] || fail "$*: wrote to stdout"
    cmp -s h.csv before.csv || fail "$*: changed the trace"
    cmp -s h.ckpt before.ckpt || fail "$*: changed the checkpoint"
    [ "$(ls)" = "$files" ] || fail "$*: created or removed files: $(diff <(echo "$files") <(ls))"
    ok "refused (the $what): $*"
}

# ------------------------------------------------ 1. a second process
if want 1; then
    # shellcheck disable=SC2086
    start_held h.ckpt h.csv $S --final-map h.map --final-loads h.loads
    refused checkpoint h.ckpt --resume h.ckpt --trace h.csv --final-map h.map --final-loads h.loads
    refused checkpoint h.ckpt --resume h.ckpt --trace new.csv
    # shellcheck disable=SC2086
    refused checkpoint h.ckpt $S --checkpoint h.ckpt --trace new.csv
    # shellcheck disable=SC2086
    refused trace h.csv $S --checkpoint other.ckpt --trace h.csv
    ln -s h.csv link.csv && ln h.csv hard.csv
    # shellcheck disable=SC2086
    refused trace link.csv $S --checkpoint other.ckpt --trace link.csv
    # shellcheck disable=SC2086
    refused trace hard.csv $S --checkpoint other.ckpt --trace hard.csv
    refused checkpoint h.ckpt --resume h.ckpt --checkpoint other.ckpt --trace link.csv
    cp h.ckpt copy.ckpt
    refused trace link.csv --resume copy.ckpt --trace link.csv
    # any other output (a run without checkpoints, another output option)
    # that would replace the live run's trace or checkpoint by rename
    # (second hostile pass of issue 22: the run was lost)
    # shellcheck disable=SC2086
    refused trace h.csv $S --trace h.csv
    # shellcheck disable=SC2086
    refused trace link.csv $S --trace x.csv --final-map link.csv
    # shellcheck disable=SC2086
    refused checkpoint h.ckpt $S --trace x.csv --final-loads h.ckpt
    # a new checkpointed run whose trace is the live checkpoint, by its name
    # or a link (third hostile pass: written over in place, the run lost)
    ln -s h.ckpt ck.link
    # shellcheck disable=SC2086
    refused checkpoint h.ckpt $S --checkpoint other.ckpt --trace h.ckpt
    # shellcheck disable=SC2086
    refused checkpoint ck.link $S --checkpoint other.ckpt --trace ck.link
    # the live checkpoint resumed through a link (fourth hostile pass: its
    # lock was the link's name's, and the resume went on beside the run)
    refused checkpoint ck.link --resume ck.link --trace new.csv --checkpoint other.ckpt
    refused checkpoint ck.link --resume ck.link --trace new.csv
    # the live run's lock file itself, named as an output
    # shellcheck disable=SC2086
    refused "lock file" h.ckpt.lock $S --trace x.csv --final-map h.ckpt.lock
    # conform's --junit report onto the live trace: refused before any case
    # runs (third hostile pass: refused only after them)
    "$F" conform --run "$F run {scene} --trace {trace} --final-map {map}" --random 2 --no-vectors \
        --junit h.csv >r.out 2>r.err
    st=$?
    [ $st -eq 1 ] && [ "$(cat r.err)" = "frictris: h.csv: error: the trace is in use by another frictris process (pid $held); $HINT" ] &&
        [ ! -s r.out ] || fail "conform --junit onto the live trace: exit $st ($(cat r.err)), stdout $(wc -c <r.out) bytes"
    ok "refused (the trace): conform --junit h.csv, before any case"
    rm link.csv hard.csv copy.ckpt ck.link
    ends_same
    ok "the run that held them ended with the uninterrupted run's bytes"

    # The same while the run is still in its rain (before any checkpoint): a
    # new run with the same checkpoint is refused, not started beside it.
    "$F" run --set width=900 --set height=900 --set taps=2 --trace rain.csv --checkpoint rain.ckpt 2>/dev/null &
    rain=$!
    started+=("$rain")
    for _ in $(seq 100); do [ -s rain.ckpt.lock ] && break; sleep 0.01; done
    [ ! -e rain.ckpt ] || fail "the rain is too short for the test"
    "$F" run --set width=900 --set height=900 --set taps=2 --trace rain2.csv --checkpoint rain.ckpt >r.out 2>r.err
    st=$?
    [ $st -eq 1 ] && [ "$(cat r.err)" = "frictris: rain.ckpt: error: the checkpoint is in use by another frictris process (pid $rain); $HINT" ] &&
        [ ! -e rain2.csv ] && [ ! -s r.out ] || fail "a second run during the rain: exit $st ($(cat r.err))"
    kill -KILL $rain
    wait $rain 2>/dev/null
    ok "a second new run with the checkpoint of a run in its rain is refused"
fi

# The checkpoint a live resume reads (RESUMED, under a shared
# RESUMED.lock: its only checkpoint until it writes its own) and the
# temporaries of a live run's outputs are not another process's outputs
# (third hostile pass: both were replaced, exit 0).
if want 1; then
    # shellcheck disable=SC2086
    "$F" run $S --trace q.csv --checkpoint q.ckpt --checkpoint-every 50 --final-map q.map 2>/dev/null &
    q=$!
    started+=("$q")
    for _ in $(seq 200); do grep -qs '^tap [1-9]' q.ckpt && break; sleep 0.02; done
    kill -TERM $q
    wait $q
    "$F" run --resume q.ckpt --trace q.csv --checkpoint q2.ckpt --checkpoint-every 100000 \
        --final-map q.map --final-loads q.loads 2>held.err &
    held=$!
    started+=("$held")
    for _ in $(seq 200); do [ -e q.ckpt.lock ] && ls q.map.tmp.* >/dev/null 2>&1 && break; sleep 0.01; done
    kill -STOP $held
    [ -e q.ckpt.lock ] || fail "the resume holds no lock on the checkpoint it reads"
    cp q.ckpt q.before
    for out in "--trace /dev/null --final-map q.ckpt" "--checkpoint n5.ckpt --trace q.ckpt"; do
        # shellcheck disable=SC2086
        "$F" run $S $out >r.out 2>r.err
        st=$?
        [ $st -eq 1 ] && [ "$(cat r.err)" = "frictris: q.ckpt: error: the checkpoint is in use by another frictris process (pid $held); $HINT" ] &&
            [ ! -s r.out ] && cmp -s q.ckpt q.before && [ ! -e n5.ckpt ] ||
            fail "$out onto a resume's checkpoint: exit $st ($(cat r.err))"
        ok "refused: $out, the checkpoint a live resume reads"
    done
    tmpmap=$(ls q.map.tmp.* 2>/dev/null | head -1)
    if [ -n "$tmpmap" ]; then
        # shellcheck disable=SC2086
        "$F" run $S --trace /dev/null --final-map "$tmpmap" >r.out 2>r.err
        st=$?
        [ $st -eq 1 ] && [ "$(cat r.err)" = "frictris: $tmpmap: error: the temporary output is in use by another frictris process (pid $held); $HINT" ] && [ ! -s r.out ] ||
            fail "--final-map onto a live run's temporary: exit $st ($(cat r.err))"
        ok "refused: --final-map onto a live run's temporary"
    else
        fail "the resume has no temporary of its final map"
    fi
    kill -CONT $held
    wait $held || fail "the resume: exit $? ($(cat held.err))"
    for ext in csv map loads; do cmp -s u.$ext q.$ext || fail "the resume's q.$ext differs"; done
    rm -f q.before r.out r.err
    ok "the resume that held them ended with the uninterrupted run's bytes"
fi

# A command that builds a folder aside and moves it into place (vectors,
# fit --out) does not replace a live run's trace inside it (fourth hostile
# pass: the run was cut off, and its resume refused).
if want 1; then
    "$F" vectors V >/dev/null 2>&1 || fail "vectors V"
    rm V/rng.json
    # shellcheck disable=SC2086
    start_held v.ckpt V/rng.json $S
    cp V/rng.json v.before
    "$F" vectors V >r.out 2>r.err
    st=$?
    [ $st -eq 1 ] && [ "$(cat r.err)" = "frictris: V/rng.json: error: the trace is in use by another frictris process (pid $held); $HINT" ] &&
        [ ! -s r.out ] && cmp -s V/rng.json v.before || fail "vectors over a live run's trace: exit $st ($(cat r.err))"
    ls -d ./V.tmp* >/dev/null 2>&1 && fail "vectors left its folder: $(ls -d ./V.tmp*)"
    ok "refused (the trace): vectors V, with a live run's trace in V"
    kill -CONT $held
    wait $held || fail "the held run: exit $? ($(cat held.err))"
    rm -rf V v.before r.out r.err
fi

# ------------------------------------------------ 2. a lock left by SIGKILL
if want 2; then
    if [ ! -e rain.ckpt.lock ]; then # section 1 not run: a run killed in its rain
    "$F" run --set width=900 --set height=900 --set taps=2 --trace rain.csv --checkpoint rain.ckpt 2>/dev/null &
    rain=$!
    started+=("$rain")
    for _ in $(seq 100); do [ -s rain.ckpt.lock ] && break; sleep 0.01; done
    kill -KILL $rain
    wait $rain 2>/dev/null
fi
[ -e rain.ckpt.lock ] || fail "the killed run left no lock file (the test needs one)"
rm -f rain.csv
"$F" run --set width=16 --set height=16 --set taps=50 --trace rain.csv --checkpoint rain.ckpt ||
    fail "a run after a SIGKILLed one: its lock file blocked it"
[ ! -e rain.ckpt.lock ] && [ ! -e rain.ckpt ] || fail "the lock file a SIGKILL left stayed"
ok "a lock file left by a SIGKILLed run blocks nobody and is removed by the next"
fi

# ------------------------------------------------ 3. no destructive open
if want 3; then
    printf 'precious\n' >p.csv
    cp p.csv p.orig
    intact() { # intact WHY: p.csv as it was, no checkpoint
        cmp -s p.csv p.orig || fail "$1: the existing trace changed ($(wc -c <p.csv) bytes)"
        [ ! -e p.ckpt ] || fail "$1: a checkpoint was left"
        ls ./*.tmp.* >/dev/null 2>&1 && fail "$1: left a temporary"
        ok "the existing trace is intact: $1"
    }
    "$F" run --set width=1000 --set height=1000 --set taps=10 --trace p.csv --checkpoint p.ckpt 2>/dev/null &
    pid=$!
    started+=("$pid")
    for _ in $(seq 100); do [ -s p.ckpt.lock ] && break; sleep 0.01; done
    sleep 0.1
    kill -KILL $pid
    wait $pid 2>/dev/null
    [ ! -e p.ckpt ] || fail "the rain is too short for the test"
    intact "a new checkpointed run killed (SIGKILL) during its rain"
    # memory: a rain whose box cannot be allocated under ulimit -v (a build
    # with a sanitizer, whose shadow memory the limit refuses, is skipped)
    if (ulimit -v 200000 && "$F" --version) >/dev/null 2>&1; then
        (ulimit -v 200000 && "$F" run --set width=4096 --set height=4096 --set taps=10 --trace p.csv \
            --checkpoint p.ckpt) >r.out 2>r.err
        st=$?
        [ $st -eq 1 ] && [ "$(cat r.err)" = "frictris: error: out of memory" ] ||
            fail "refused for memory: exit $st ($(cat r.err))"
        intact "a new checkpointed run refused for memory (ulimit -v)"
    else
        echo "skipped: ulimit -v (this build does not start under it)"
fi
"$F" run --set width=16 --set height=16 --set taps=50 --trace p.csv --checkpoint p.ckpt --draws d.log >/dev/null 2>&1
[ $? -eq 2 ] || fail "--draws with a checkpoint was not refused"
intact "a new checkpointed run refused for its options"
"$F" run --set width=16 --set height=16 --set taps=50 --trace p.csv --checkpoint p.ckpt --final-map p.csv >/dev/null 2>&1
[ $? -eq 2 ] || fail "the trace as the final map was not refused"
intact "a new checkpointed run refused for its outputs"
"$F" run --set width=16 --set height=16 --set taps=50 --trace fresh.csv --checkpoint p.ckpt --final-map fresh.csv >/dev/null 2>&1
[ $? -eq 2 ] && [ ! -e fresh.csv ] || fail "a refused run left the trace it created"
ok "a refused run removes the trace it created for its lock"
fi

# ------------------------------------------------ 4. umask 0222
if want 4; then
    as=()
    [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null && as=(setpriv --reuid=65534 --regid=65534 --clear-groups)
    "${as[@]}" bash -c "umask 0222 && exec '$F' run $S --trace m.csv --final-map m.map --final-loads m.loads --checkpoint m.ckpt --checkpoint-every 50" 2>m.err &
    pid=$!
    started+=("$pid")
    for _ in $(seq 200); do grep -qs '^tap [1-9]' m.ckpt && break; sleep 0.02; done
    kill -TERM $pid
    wait $pid
    st=$?
    [ $st -eq 3 ] || fail "umask 0222: the run stopped with exit $st, not 3 ($(cat m.err))"
    [ -w m.csv ] || [ "$(stat -c %A m.csv | cut -c3)" = w ] || fail "umask 0222: the trace has no owner's write bit: $(stat -c %A m.csv)"
    [ "$(stat -c %a m.csv)" = 644 ] || fail "umask 0222: the trace's mode is $(stat -c %a m.csv), not 644"
    advice=$(sed -n 's/.*; continue with frictris //p' m.err)
    [ "$advice" = "run --resume m.ckpt --trace m.csv --final-map m.map --final-loads m.loads" ] ||
        fail "umask 0222: the advice: $(cat m.err)"
    # shellcheck disable=SC2086 # the advice's words
    "${as[@]}" bash -c "umask 0222 && exec '$F' $advice" 2>m.err || fail "umask 0222: its own advice failed: $(cat m.err)"
    for ext in csv map loads; do cmp -s u.$ext m.$ext || fail "umask 0222: m.$ext differs"; done
    [ ! -e m.ckpt ] && [ ! -e m.ckpt.lock ] || fail "umask 0222: the checkpoint or its lock stayed"
    ok "umask 0222: the trace keeps its owner's write bit (644) and the advice resumes the run${as:+ (as nobody)}"
fi

for p in "${started[@]}"; do
    kill -0 "$p" 2>/dev/null && fail "process $p is still running"
done
ls ./*.lock ./*.tmp.* >/dev/null 2>&1 && fail "left: $(ls ./*.lock ./*.tmp.* 2>/dev/null)"
ok "no process, lock file or temporary left"
