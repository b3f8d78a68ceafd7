#!/bin/sh
# processes.sh FRICTRIS - the program's processes and signals (issue 22,
# FORMATS.md section 6 "Signals"): every child dies with the program and is
# ended by its stop handler (fit's workers, a sweep's runs, conform's
# commands); SIGHUP, SIGPIPE and SIGXCPU are handled as SIGTERM; SIGXFSZ is
# ignored so that a write over `ulimit -f` fails and is reported; the
# machine's errno classes give exit status 1; one message per failure;
# gnuplot found by one rule; conform's own fork failure is its runtime
# error.  A process is the test's when its environment carries this run's
# mark (every descendant inherits it); zombies, whose environment is gone,
# are dead.
#
# Prints "ok: ..." or "FAIL: ..." for every check and exits 1 if any failed.
set -u

if [ $# -ne 1 ] || [ ! -x "$1" ]; then
    echo "usage: $0 FRICTRIS" >&2
    exit 2
fi
F=$1
case $F in /*) ;; */*) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-procs.XXXXXX") || exit 1
chmod 755 "$tmp"
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM
cd "$tmp" || exit 1

fails=0
ok() { echo "ok: $*"; }
fail() {
    echo "FAIL: $*"
    fails=$((fails + 1))
}
# stderr without what a coverage build's libgcov says at exit when
# ulimit -f or another user (nobody) keeps it from writing its counts
msg() { grep -v -e '^libgcov profiling error:' -e '^profiling:' "$1"; }
MARK=frictris-procs-$$
# the live processes that carry the mark
survivors() {
    grep -lsxz "FRICTRIS_PROCS_MARK=$MARK" /proc/[0-9]*/environ 2>/dev/null |
        sed 's|^/proc/||; s|/environ$||' | tr '\n' ' '
}
# waits up to 4 s for every marked process to be gone; prints those left
gone() {
    k=0
    while [ $k -lt 40 ]; do
        left=$(survivors)
        [ -z "$left" ] && return 0
        sleep 0.1
        k=$((k + 1))
    done
    echo "$left"
    return 1
}
# bg CMD...: CMD in the background with the mark; its pid in $bg_pid
bg() {
    FRICTRIS_PROCS_MARK=$MARK "$@" >bg.out 2>bg.err &
    bg_pid=$!
}
# waits for a file to exist (up to 20 s)
await() {
    k=0
    while [ ! -e "$1" ] && [ $k -lt 200 ]; do
        sleep 0.1
        k=$((k + 1))
    done
}

# --- fit --mobility-study -j 2: SIGTERM, then SIGKILL, mid-study ---------
cat >f.sweep <<S
width = 10 12 14
height = @width
w_c = 1 2 3 4 6 inf
seeds = 3
seed = 5
taps = 1000
S
"$F" sweep f.sweep -j 2 2>/dev/null || fail "the sweep for fit"
for sig in TERM KILL; do
    rm -rf st st.lock
    bg "$F" fit --sweep f.sweep.out --mobility-study 400 -j 2 --out st
    # the workers are started once the tables are written aside
    k=0
    while [ -z "$(ls -d st.tmp.*/points.csv 2>/dev/null)" ] && [ $k -lt 200 ]; do
        sleep 0.05
        k=$((k + 1))
    done
    sleep 0.5
    n=$(survivors | wc -w)
    kill -$sig $bg_pid
    wait $bg_pid 2>/dev/null
    st=$?
    if left=$(gone) && [ "$n" -ge 3 ]; then
        ok "fit -j 2, SIG$sig mid-study (status $st): its $((n - 1)) workers end with it"
    else
        fail "fit -j 2, SIG$sig: $n processes before, left: $left"
    fi
    if [ $sig = TERM ]; then
        [ -z "$(ls -d st.tmp.* 2>/dev/null)" ] && ok "fit, SIGTERM: its temporary folder removed" ||
            fail "fit, SIGTERM: left $(ls -d st.tmp.*)"
    fi
    "$F" fit --sweep f.sweep.out --mobility-study 2 --out st >/dev/null 2>rerun.err &&
        [ -z "$(ls -d st.tmp.* 2>/dev/null)" ] && ok "fit, SIG$sig: the rerun at once is not refused" ||
        fail "fit, SIG$sig: the rerun: $(cat rerun.err)"
done

# --- sweep -j 2: SIGTERM and SIGHUP mid-runs; stderr a closed pipe -------
cat >s.sweep <<S
width = 16
height = 16
w_c = 2 8
seeds = 2
taps = 30000
S
"$F" sweep s.sweep -j 2 --out want 2>/dev/null || fail "the uninterrupted sweep"
for sig in TERM HUP; do
    rm -rf s.sweep.out
    bg "$F" sweep s.sweep -j 2
    await s.sweep.out/runs
    sleep 0.7
    kill -$sig $bg_pid
    wait $bg_pid
    st=$?
    num=1
    [ $sig = TERM ] && num=15
    last=$(tail -n 1 bg.err)
    left=$(gone)
    if [ $st = 1 ] && [ "$last" = "frictris: sweep: stopped by signal $num; run the same command again to finish" ] &&
        [ -z "$left" ] && [ -z "$(find s.sweep.out -name '*.tmp.*')" ]; then
        ok "sweep, SIG$sig: exit 1, its message, no run left, no temporary"
    else
        fail "sweep, SIG$sig: status $st, '$last', left '$left', $(find s.sweep.out -name '*.tmp.*')"
    fi
    "$F" sweep s.sweep -j 2 2>rerun.err
    st=$?
    same=1
    for t in want/runs/*.csv; do
        cmp -s "$t" "s.sweep.out/runs/${t##*/}" || same=0
    done
    [ $st = 0 ] && [ $same = 1 ] && ok "sweep, SIG$sig: the rerun finishes, traces byte-identical" ||
        fail "sweep, SIG$sig: rerun status $st, identical $same: $(cat rerun.err)"
done
# stderr a pipe whose reader is gone: SIGPIPE stops the sweep as SIGTERM
# would, the manifest is written in run order (runs of unequal lengths)
cat >p.sweep <<S
width = 30 6
height = @width
w_c = 4
taps = 3000
S
rm -rf p.sweep.out
{
    FRICTRIS_PROCS_MARK=$MARK "$F" sweep p.sweep -j 2 >/dev/null
    echo $? >pipe.st
} 2>&1 | true
order=$(grep '^run ' p.sweep.out/manifest 2>/dev/null | cut -d' ' -f2 | tr '\n' ' ')
in_order=""
for n in $(tail -n +2 p.sweep.out/index.csv | sed 's|.*runs/||; s|\.csv$||'); do
    case " $order" in *" $n "*) in_order="$in_order$n " ;; esac
done
st=$(cat pipe.st)
if { [ "$st" = 1 ] || [ "$st" = 0 ]; } && [ -n "$order" ] && [ "$order" = "$in_order" ] && [ -z "$(gone)" ]; then
    ok "sweep, stderr a closed pipe: exit $st (not killed by SIGPIPE), the manifest in run order"
else
    fail "sweep, stderr a closed pipe: status $st, manifest order '$order'"
fi
"$F" sweep p.sweep -j 2 2>rerun.err && ok "sweep, after SIGPIPE: the rerun finishes" ||
    fail "sweep, after SIGPIPE: $(cat rerun.err)"

# --- sweep: SIGTERM with one run stopped (SIGSTOP: a batch suspend) -------
# the run is continued with the SIGTERM passed on, so the sweep ends (it
# waited for the stopped run forever: fourth hostile pass)
printf 'width = 20\nheight = 20\ntaps = 200000\nw_c = 6 8 10\nseeds = 1\n' >stop.sweep
bg "$F" sweep stop.sweep -j 2 --out stop.out
sleep 1
run=$(pgrep -P $bg_pid | head -1)
[ -n "$run" ] && kill -STOP "$run"
kill -TERM $bg_pid
k=0
while kill -0 $bg_pid 2>/dev/null && [ $k -lt 100 ]; do
    sleep 0.1
    k=$((k + 1))
done
if kill -0 $bg_pid 2>/dev/null; then
    fail "sweep, SIGTERM with a stopped run: still waiting after 10 s"
    kill -CONT "$run" 2>/dev/null
    wait $bg_pid
else
    wait $bg_pid
    st=$?
    left=$(gone) && [ $st -eq 1 ] && [ -n "$run" ] && ok "sweep, SIGTERM with a stopped run: exit 1, nothing left" ||
        fail "sweep, SIGTERM with a stopped run: status $st, left '$left', run '$run'"
fi

# --- a checkpointed run: SIGXCPU (kill, and the soft CPU limit) -----------
R="--set width=16 --set height=16 --set taps=60000"
# shellcheck disable=SC2086
"$F" run $R --trace full.csv 2>/dev/null
for how in kill limit; do
    rm -f x.csv x.ckpt
    if [ $how = kill ]; then
        # shellcheck disable=SC2086
        bg "$F" run $R --trace x.csv --checkpoint x.ckpt
        await x.ckpt
        sleep 0.3
        kill -XCPU $bg_pid
        wait $bg_pid
        st=$?
    else
        # shellcheck disable=SC2086
        (ulimit -St 1 && exec "$F" run $R --trace x.csv --checkpoint x.ckpt) >bg.out 2>bg.err
        st=$?
    fi
    if [ $st = 3 ] && grep -q '^frictris: stopped by signal 24 after tap' bg.err && [ "$(wc -l <bg.err)" = 1 ]; then
        ok "checkpointed run, SIGXCPU ($how): its checkpoint, one message, exit 3"
    else
        fail "checkpointed run, SIGXCPU ($how): status $st: $(cat bg.err)"
    fi
    "$F" run --resume x.ckpt --trace x.csv 2>resume.err && cmp -s x.csv full.csv &&
        ok "SIGXCPU ($how): resumed, byte-identical to the uninterrupted run" ||
        fail "SIGXCPU ($how): the resume: $(cat resume.err)"
done

# --- SIGXFSZ ignored: a write over ulimit -f fails and is reported --------
echo keep >big.csv
cp big.csv big.before
# shellcheck disable=SC2086
{
    (ulimit -f 4 && exec "$F" run $R --trace big.csv)
    echo $? >xfsz.st
} 2>&1 | cat >xfsz.err
if [ "$(cat xfsz.st)" = 1 ] && [ "$(msg xfsz.err)" = "frictris: big.csv: error: write failed: File too large" ] &&
    cmp -s big.csv big.before && [ -z "$(ls big.csv.tmp.* 2>/dev/null)" ]; then
    ok "ulimit -f: exit 1, 'File too large' for the trace, the old file kept, no temporary"
else
    fail "ulimit -f: status $(cat xfsz.st): $(cat xfsz.err); $(ls big.csv*)"
fi

# --- one message per failure: the trace of a checkpointed run fails -------
# (its tap-0 checkpoint flushes the trace first: the failure was reported
# there and again when the trace was closed; SIGXFSZ ignored by the shell
# too, so that the program before the fix sees EFBIG as well)
rm -f o.csv o.ckpt
# shellcheck disable=SC2086
{
    (trap '' XFSZ && ulimit -f 0 && exec "$F" run $R --trace o.csv --checkpoint o.ckpt)
    echo $? >one.st
} 2>&1 | cat >one.err
[ "$(cat one.st)" = 1 ] && [ "$(msg one.err)" = "frictris: o.csv: error: write failed: File too large" ] &&
    ok "a failing trace under checkpoints: one message" || fail "one message: status $(cat one.st): $(cat one.err)"

# --- errno classes: too many open files is the machine's (exit 1) ---------
# (descriptors 3 to 9 the test was started with are closed first: a new
# descriptor is the lowest free one, which must reach the limit; those
# above it do not count)
printf 'scene = sw.scene\nout = n.out\nw_c = 1 2\n' >n.sweep
printf 'width = 6\nheight = 6\ntaps = 50\n' >sw.scene
limited() { # N CMD...: CMD with at most N descriptors, 3 to 9 closed
    n=$1
    shift
    (exec 3>&- 4>&- 5>&- 6>&- 7>&- 8>&- 9>&- && ulimit -n "$n" && exec "$@")
}
{
    limited 5 "$F" sweep n.sweep -j 2 >/dev/null 2>n.err
    st=$?
    if [ $st = 1 ] && grep -q 'Too many open files' n.err && ! grep -q 'exit status 2' n.err &&
        grep -q 'failed (exit status 1)' n.err; then
        ok "ulimit -n 5: the runs fail with exit status 1, and so does the sweep"
    else
        fail "ulimit -n 5 sweep: status $st: $(cat n.err)"
    fi
    "$F" sweep n.sweep >/dev/null 2>&1
    rm -rf fo
    limited 4 "$F" fit --sweep n.out --out fo >/dev/null 2>n.err
    st=$?
    [ $st = 1 ] && [ "$(cat n.err)" = "frictris: n.out/index.csv: error: cannot read: Too many open files" ] &&
        ok "ulimit -n 4: an input that cannot be opened for lack of descriptors, exit 1" ||
        fail "ulimit -n 4 fit: status $st: $(cat n.err)"
}

# --- PATH="": one rule finds gnuplot, and paper says so before any work ---
rm -rf pp
PATH="" "$F" paper --tiny --out pp >pp.out 2>pp.err
st=$?
if [ $st = 1 ] && [ ! -e pp ] && [ ! -s pp.out ] &&
    [ "$(cat pp.err)" = "frictris: error: gnuplot not found on PATH: paper draws its figures with it (install Debian's gnuplot-nox)" ]; then
    ok "PATH=\"\": gnuplot not found on PATH, before any work, exit 1"
else
    fail "PATH=\"\" paper: status $st: $(head -c 300 pp.err)"
fi

# --- paper: SIGTERM mid-way ends everything it started --------------------
rm -rf pq
bg "$F" paper --tiny --out pq -j 2
k=0 # until fit's workers run (its mobility study, -j 2)
while ! { grep -q 'paper: fits' bg.err && [ "$(survivors | wc -w)" -ge 3 ]; } && [ $k -lt 1200 ]; do
    sleep 0.05
    k=$((k + 1))
done
n=$(survivors | wc -w)
kill -TERM $bg_pid
wait $bg_pid
if left=$(gone) && [ -z "$(find pq -name '*.tmp.*')" ]; then
    ok "paper, SIGTERM in its fits ($n processes): none left, no temporary"
else
    fail "paper, SIGTERM: left '$left', $(find pq -name '*.tmp.*')"
fi
timeout 2 "$F" sweep pq/sweeps/L16.sweep --status >/dev/null 2>st.err
grep -q 'in use' st.err && fail "paper, SIGTERM: its folder still in use: $(cat st.err)" ||
    ok "paper, SIGTERM: no lock left (a sweep of it is not refused)"

# --- conform: SIGTERM mid-way; its own fork failure -----------------------
mkdir -p scratch && chmod 777 scratch
RUN="sleep 30; $F run {scene} --trace {trace} --final-map {map}"
FRICTRIS_PROCS_MARK=$MARK TMPDIR=$tmp/scratch "$F" conform --run "$RUN" --no-vectors --random 3 \
    --timeout 60 >bg.out 2>bg.err &
bg_pid=$!
sleep 1.5
kill -TERM $bg_pid
wait $bg_pid
left=$(gone) && [ -z "$(ls scratch)" ] && ok "conform, SIGTERM: its command's group ended, the scratch removed" ||
    fail "conform, SIGTERM: left '$left', scratch: $(ls scratch)"
# SIGKILL: PR_SET_PDEATHSIG reaches only the process conform forked; its
# watcher kills the command's whole group (the shell's `sleep` too)
RUN="sleep 37; $F run {scene} --trace {trace} --final-map {map}"
FRICTRIS_PROCS_MARK=$MARK TMPDIR=$tmp/scratch "$F" conform --run "$RUN" --no-vectors --random 3 \
    --timeout 60 >bg.out 2>bg.err &
bg_pid=$!
sleep 1.5
kill -KILL $bg_pid
wait $bg_pid 2>/dev/null
left=$(gone) && ok "conform, SIGKILL: its command's group ended (sleep included)" ||
    fail "conform, SIGKILL: left '$left': $(for p in $left; do tr '\0' ' ' </proc/$p/cmdline; echo; done)"
rm -rf scratch/* # what SIGKILL cannot clean (FORMATS.md section 6)
# a command's processes that leave its group (setsid, setpgid) come to the
# watcher, a child subreaper, and are killed: at its normal end, and when
# conform is killed or stopped
RUN="setsid sleep 302 & $F run {scene} --trace {trace} --final-map {map}"
FRICTRIS_PROCS_MARK=$MARK TMPDIR=$tmp/scratch "$F" conform --run "$RUN" --no-vectors --random 1 \
    --timeout 60 >bg.out 2>bg.err
st=$?
left=$(gone) && [ $st -eq 0 ] && ok "conform, a setsid child: ended with its command" ||
    fail "conform, a setsid child: status $st, left '$left'"
for sig in KILL TERM; do
    RUN="setsid sleep 303 & (setsid sh -c 'sleep 304') & sleep 20; $F run {scene} --trace {trace} --final-map {map}"
    FRICTRIS_PROCS_MARK=$MARK TMPDIR=$tmp/scratch "$F" conform --run "$RUN" --no-vectors --random 1 \
        --timeout 60 >bg.out 2>bg.err &
    bg_pid=$!
    sleep 1.5
    kill -$sig $bg_pid
    wait $bg_pid 2>/dev/null
    left=$(gone) && ok "conform, SIG$sig: the command's setsid children ended too" ||
        fail "conform, SIG$sig: setsid children left '$left'"
    rm -rf scratch/*
done
# RLIMIT_NPROC does not bind root: the case runs as nobody when it can
if [ "$(id -u)" != 0 ] || command -v setpriv >/dev/null && command -v prlimit >/dev/null; then
    as=""
    [ "$(id -u)" = 0 ] && as="setpriv --reuid=nobody --regid=nogroup --clear-groups"
    RUN="$F run {scene} --trace {trace} --final-map {map}"
    # shellcheck disable=SC2086
    # (LeakSanitizer, in the sanitizer builds, needs a thread of its own,
    # which RLIMIT_NPROC = 1 refuses: its leak check is off for this case)
    ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 TMPDIR=$tmp/scratch $as prlimit --nproc=1 "$F" conform --run "$RUN" --no-vectors --random 2 >cf.out 2>cf.err
    st=$?
    if [ $st = 1 ] && [ "$(msg cf.err)" = "frictris: error: cannot start a command: Resource temporarily unavailable" ] &&
        ! grep -q FAIL cf.out && [ -z "$(ls scratch)" ]; then
        ok "conform that cannot fork: one runtime error of its own, exit 1"
    else
        fail "conform that cannot fork: status $st: $(head -c 300 cf.err) $(grep -c FAIL cf.out) FAIL lines"
    fi
else
    echo "skipped: conform's fork failure (root without setpriv or prlimit)"
fi

if [ $fails -ne 0 ]; then
    echo "$fails check(s) failed"
    exit 1
fi
echo "all checks passed"
