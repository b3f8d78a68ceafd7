#!/bin/bash
# parallel.sh FRICTRIS DATA_DIR - a sweep sharded under GNU parallel, killed
# hard mid-way and resumed (spec/FORMATS.md sections 8 and 11).
#
# DATA_DIR holds quick-L20.sweep (the L = 20 box sweep of `frictris paper
# --quick`, 36 runs, checkpoint_every = 250) and its base.scene. In a scratch
# folder (removed at exit; kept when FRICTRIS_KEEP is set) this script
#  1. runs the sweep in one process, -j 2, into ref/ (the reference);
#  2. runs it as 4 shards under `parallel -j 2`, each shard into shardK/, in
#     a session of its own; once some run of some shard is finished (a `run`
#     line in a shardK/manifest) and some run is mid-way (a shardK/runs/
#     NAME.ckpt after a tap > 0), freezes the whole session (SIGSTOP) so that
#     the state checked is the state killed, and kills it with SIGKILL: no
#     handler runs, as when a node dies. If the parallel run ended before
#     that, or the frozen state does not hold it, the scenario is redone once
#     from scratch, and the test fails if it never catches a run mid-way;
#  3. checks that no process of that session survived, that every trace left
#     by a killed run is a prefix of the reference's and holds at least the
#     bytes its checkpoint continues;
#  4. runs the same parallel command again to the end (every shard exit 0),
#     and merges the shards into merged/;
#  5. compares merged/ with ref/ byte for byte (diff -r: runs/, index.csv,
#     manifest, and no other file). The manifests must be identical: every
#     `sweep` rewrites its manifest when it ends with the finished runs in run
#     order, and merge writes its OUT's the same way (section 8: "a finished
#     folder's manifest does not depend on the order the runs ended in");
#  6. checks that every run that had a checkpoint at the kill was continued
#     from it (no "running it from tap 0" line), has the reference's trace,
#     and that no checkpoint, temporary or lock file is left;
#  7. times a clean parallel run (4 shards, -j 2, into cleanK/), merges and
#     compares it too, and prints both timings in runs per minute.
#
# Note: GNU parallel starts every job in a process group of its own
# (setpgrp), so `kill -KILL -- -PGID` of parallel's group alone would leave
# the shards' `frictris sweep` processes running. The session that setsid
# makes holds them all: the script kills every process group of it, the
# shards' groups first (each a sweep with its runs, killed in one kill(2)),
# then parallel's (killing parallel first would orphan the stopped shards'
# groups, and the kernel would then send them SIGHUP and SIGCONT).
#
# Exit status: 0 passed, 1 failed, 2 bad usage, 77 GNU parallel or setsid
# missing (a skip).
set -eu
export LC_ALL=C

say() { echo "parallel: $*"; }
die() {
    echo "parallel: FAIL: $*" >&2
    exit 1
}

[ $# -eq 2 ] || {
    echo "parallel: usage: parallel.sh FRICTRIS DATA_DIR" >&2
    exit 2
}
case $1 in
/*) F=$1 ;;
*) F=$PWD/$1 ;;
esac
DATA=$2
[ -x "$F" ] || {
    echo "parallel: $F: not an executable" >&2
    exit 2
}
for f in quick-L20.sweep base.scene; do
    [ -f "$DATA/$f" ] || {
        echo "parallel: $DATA/$f: missing" >&2
        exit 2
    }
done
for p in parallel setsid ps; do
    command -v "$p" >/dev/null 2>&1 || {
        say "skipped: $p is not installed"
        exit 77
    }
done

now() { echo "${EPOCHREALTIME:-$(date +%s.%N)}"; }
T_START=$(now)
SHARDS=4 # the ::: list of set_pcmd
PJOBS=2

scratch=$(mktemp -d "${TMPDIR:-/tmp}/frictris-parallel.XXXXXX")
scratch=$(cd "$scratch" && pwd -P)
F_REAL=$(readlink -f "$F")
live_sid= # the session of a parallel run still going, killed at exit
cleanup() {
    st=$?
    trap - EXIT
    if [ -n "$live_sid" ]; then
        kill_session "$live_sid" >/dev/null 2>&1 || true
        wait "$live_sid" 2>/dev/null || true
    fi
    if [ -n "${FRICTRIS_KEEP:-}" ]; then
        say "scratch folder kept: $scratch"
    elif [ "$st" -ne 0 ]; then
        say "scratch folder was $scratch (removed; set FRICTRIS_KEEP=1 to keep it)"
        rm -rf "$scratch"
    else
        rm -rf "$scratch"
    fi
    exit "$st"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
trap 'exit 129' HUP

cp "$DATA/quick-L20.sweep" "$DATA/base.scene" "$scratch/"
cd "$scratch"
mkdir tmp parallel-home # GNU parallel's buffers and its ~/.parallel
export TMPDIR=$scratch/tmp PARALLEL_HOME=$scratch/parallel-home

# ------------------------------------------------------------------ helpers

# The live (not zombie) processes of session $1: "PID PGID STAT ARGS".
session_procs() {
    ps -e -o pid=,pgid=,sid=,stat=,args= |
        awk -v s="$1" '$3 == s && $4 !~ /^Z/ {$3 = ""; print}'
}

# The frictris processes (of any session) that run in the scratch folder.
frictris_here() {
    local p
    for p in /proc/[0-9]*; do
        [ "$(readlink "$p/cwd" 2>/dev/null)" = "$scratch" ] || continue
        case $(readlink "$p/exe" 2>/dev/null) in
        "$F_REAL" | "$F_REAL (deleted)") ;;
        *) continue ;;
        esac
        [ "$(proc_state "${p#/proc/}")" != Z ] || continue
        echo "${p#/proc/} $(tr '\0' ' ' <"$p/cmdline" 2>/dev/null)"
    done
}

# SIGSTOP every process group of session $1 until none of its processes
# runs (a process forked after a listing is stopped at the next round).
freeze_session() {
    local sid=$1 i g groups running
    for ((i = 0; i < 500; i++)); do
        groups=$(session_procs "$sid" | awk '{print $2}' | sort -u)
        [ -n "$groups" ] || return 0
        for g in $groups; do
            kill -STOP -- "-$g" 2>/dev/null || true
        done
        running=$(session_procs "$sid" | awk '$3 !~ /^T/' | wc -l)
        [ "$running" -eq 0 ] && return 0
        sleep 0.01
    done
    return 1
}

# SIGKILL every process group of session $1 (frozen first), the groups of
# parallel's jobs before parallel's own (= the session id).
kill_session() {
    local sid=$1 g i
    freeze_session "$sid" || true
    for ((i = 0; i < 50; i++)); do
        for g in $(session_procs "$sid" | awk -v s="$sid" '$2 != s {print $2}' | sort -u); do
            kill -KILL -- "-$g" 2>/dev/null || true
        done
        kill -KILL -- "-$sid" 2>/dev/null || true
        [ -z "$(session_procs "$sid")" ] && return 0
        sleep 0.1
    done
    return 1
}

# The state of our child $1 (R, S, D, T, Z...), empty when it is gone.
proc_state() {
    local line
    { read -r line <"/proc/$1/stat"; } 2>/dev/null || return 0
    line=${line##*) }
    echo "${line%% *}"
}

# The sweep command of every shard, under GNU parallel, into the folders
# $1{1..4}: PCMD, exactly the same command each time it is given the same $1
# (its job log aside, --joblog FILE before it).
set_pcmd() {
    PCMD=(parallel -q -j "$PJOBS" --halt never --joblog "$2"
        "$F" sweep quick-L20.sweep --shard "{}/$SHARDS" --out "$1{}" -j 1
        ::: 1 2 3 4)
}

# Checks a parallel run's job log $1: every shard ran and exited 0.
check_joblog() {
    awk -F '\t' 'NR > 1 {n++; if ($7 != 0 || $8 != 0) bad = bad " job " $1 " exit " $7 " signal " $8}
        END {if (n != '"$SHARDS"' || bad != "") {print n " jobs;" bad; exit 1}}' "$1"
}

# Seconds between two now() values, with 2 decimals; runs per minute.
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", b - a}'; }
per_min() { awk -v n="$1" -v s="$2" 'BEGIN {printf "%.0f", (s > 0 ? n * 60 / s : 0)}'; }

# A frozen state that holds the condition: some shard's manifest lists a
# finished run (a whole `run` line) and some run has a checkpoint after a tap
# 0 < T < taps. The checkpoints go to $1, "PATH TAP", one a line.
caught_midway() {
    local m c tap found=0
    : >"$1"
    for m in shard*/manifest; do
        [ -f "$m" ] && grep -Eq '^run [^ ]+ trace [0-9]+ [0-9a-f]{16}( map [0-9]+ [0-9a-f]{16})?$' "$m" &&
            found=1
    done
    [ "$found" = 1 ] || return 1
    for c in shard*/runs/*.ckpt; do
        [ -f "$c" ] || continue
        tap=$(sed -n '4s/^tap \([0-9][0-9]*\)$/\1/p' "$c")
        [ -n "$tap" ] || die "$c: no 'tap T' line 4: $(sed -n 4p "$c")"
        echo "$c $tap" >>"$1"
    done
    awk '$2 > 0 && $2 < 5000 {ok = 1} END {exit !ok}' "$1"
}

# ------------------------------------------------- 1. the reference sweep
t0=$(now)
"$F" sweep quick-L20.sweep --out ref -j 2 >ref.log 2>&1 || {
    cat ref.log >&2
    die "the reference sweep failed"
}
t1=$(now)
T_REF=$(elapsed "$t0" "$t1")
RUNS=$(($(wc -l <ref/index.csv) - 1))
[ "$RUNS" -eq 36 ] || die "ref/index.csv lists $RUNS runs, expected 36"
say "reference sweep -j 2: $RUNS runs in $T_REF s"

# ----------------------------------- 2. the parallel run, killed mid-way
attempt=1
while :; do
    rm -rf shard[0-9]* kill.log kill.joblog ckpts.txt
    set_pcmd shard kill.joblog
    setsid "${PCMD[@]}" </dev/null >kill.log 2>&1 &
    pid=$!
    # without job control, the background job leads no group, so setsid
    # does not fork: parallel's pid is the session's id (and its group's)
    for ((i = 0; i < 500; i++)); do
        sid=$(ps -o sid= -p "$pid" 2>/dev/null | tr -d ' ') || true
        [ "$sid" = "$pid" ] && break
        st=$(proc_state "$pid")
        if [ -z "$st" ] || [ "$st" = Z ]; then break; fi
        sleep 0.01
    done
    [ "$sid" = "$pid" ] || die "setsid did not make parallel (pid $pid) a session leader (sid '$sid')"
    live_sid=$pid
    caught=0
    deadline=$(($(date +%s) + 300))
    while :; do
        st=$(proc_state "$pid")
        if [ -z "$st" ] || [ "$st" = Z ]; then
            break # it ended before the condition held
        fi
        if compgen -G 'shard*/runs/*.ckpt' >/dev/null && grep -qs '^run ' shard*/manifest; then
            freeze_session "$pid" || die "cannot stop every process of session $pid"
            caught_midway ckpts.txt && caught=1
            break
        fi
        [ "$(date +%s)" -lt "$deadline" ] || die "the parallel run went on for 300 s"
        sleep 0.02
    done
    # a node dying: SIGKILL to every process of the session, at once
    kill_session "$pid" || true
    wait "$pid" 2>/dev/null || true
    left=$(session_procs "$pid")
    [ -z "$left" ] || die "processes of the killed parallel run survived:
$left"
    live_sid=
    left=$(frictris_here)
    [ -z "$left" ] || die "frictris processes of the killed run are still running:
$left"
    [ "$caught" = 1 ] && break
    done_runs=$(cat shard*/manifest 2>/dev/null | grep -c '^run ' || true)
    if [ "$attempt" -ge 2 ]; then
        cat kill.log >&2
        die "never caught a run mid-way before the kill ($done_runs runs finished at the last try)"
    fi
    say "attempt $attempt: the kill came too late or too early ($done_runs runs finished, checkpoints: $(sed -n '$=' ckpts.txt 2>/dev/null || echo 0)); once more from scratch"
    attempt=$((attempt + 1))
done

# ------------------------------------------------ 3. the state after the kill
finished=$(cat shard*/manifest | grep -c '^run ' || true)
n_ckpt=$(wc -l <ckpts.txt)
temps=$(find shard* -name '*.tmp.*' | wc -l)
locks=$(for l in shard*/lock; do [ -f "$l" ] && printf ' %s(pid %s)' "$l" "$(tr -d '\n' <"$l")"; done || true)
say "killed (attempt $attempt): $finished runs finished, $n_ckpt runs with a checkpoint (taps $(awk '{printf "%s%s", (NR > 1 ? " " : ""), $2}' ckpts.txt)), $temps temporaries left, lock files:${locks:- none}"
while read -r c tap; do
    name=${c##*/}
    name=${name%.ckpt}
    trace=${c%.ckpt}.csv
    [ -f "$trace" ] || die "$c: no trace $trace beside it"
    size=$(stat -c %s "$trace")
    bytes=$(awk '/^trace [0-9]+ [0-9a-f]+$/ {print $2; exit}' "$c")
    [ -n "$bytes" ] || die "$c: no 'trace BYTES SUM' line"
    [ "$size" -ge "$bytes" ] || die "$trace: $size bytes, fewer than the $bytes its checkpoint (tap $tap) continues"
    cmp -s -n "$size" "$trace" "ref/runs/$name.csv" ||
        die "$trace: the killed run's trace ($size bytes) is not a prefix of ref/runs/$name.csv"
done <ckpts.txt

# ------------------------------------------ 4. the same command, to the end
set_pcmd shard resume.joblog
if ! "${PCMD[@]}" </dev/null >resume.log 2>&1; then
    cat resume.log >&2
    die "the resumed parallel run failed: $(check_joblog resume.joblog || true)"
fi
why=$(check_joblog resume.joblog) || {
    cat resume.log >&2
    die "the resumed parallel run: $why"
}
if grep -E 'tap 0|error|failed|in use' resume.log >&2; then
    die "the resumed run said the above"
fi
"$F" merge quick-L20.sweep merged shard1 shard2 shard3 shard4 >merge.log 2>&1 || {
    cat merge.log >&2
    die "merge of the resumed shards failed"
}

# ------------------------------------------------ 5. merged = ref, byte for byte
diff -r ref merged >&2 || die "merged/ differs from ref/ (above)"

# ---------------------------------- 6. the checkpointed runs were continued
while read -r c tap; do
    name=${c##*/}
    name=${name%.ckpt}
    cmp -s "${c%.ckpt}.csv" "ref/runs/$name.csv" || die "${c%.ckpt}.csv (resumed after tap $tap) differs from ref"
    [ ! -e "$c" ] || die "$c: still there after its run finished"
done <ckpts.txt
left=$(find shard* merged ref \( -name '*.ckpt' -o -name '*.tmp.*' -o -name lock -o -name '.frictris-temporary' \) -print)
left=$left$(find . -maxdepth 1 \( -name '*.lock' -o -name '*.tmp.*' \) -print)
[ -z "$left" ] || die "files left after the resumed run and the merge:
$left"
say "resumed: $n_ckpt runs continued from their checkpoints; merged = ref byte for byte"

# ------------------------------------------- 7. a clean parallel run, timed
t0=$(now)
set_pcmd clean clean.joblog
if ! "${PCMD[@]}" </dev/null >clean.log 2>&1; then
    cat clean.log >&2
    die "the clean parallel run failed: $(check_joblog clean.joblog || true)"
fi
t1=$(now)
why=$(check_joblog clean.joblog) || die "the clean parallel run: $why"
T_PAR=$(elapsed "$t0" "$t1")
"$F" merge quick-L20.sweep merged-clean clean1 clean2 clean3 clean4 >>merge.log 2>&1 || {
    cat merge.log >&2
    die "merge of the clean shards failed"
}
diff -r ref merged-clean >&2 || die "merged-clean/ differs from ref/ (above)"

T_END=$(now)
say "reference sweep -j $PJOBS: $RUNS runs in $T_REF s ($(per_min "$RUNS" "$T_REF") runs/min); parallel -j $PJOBS x $SHARDS shards: $RUNS runs in $T_PAR s ($(per_min "$RUNS" "$T_PAR") runs/min)"
say "passed in $(elapsed "$T_START" "$T_END") s"
