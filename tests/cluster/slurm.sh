#!/bin/bash
# slurm.sh FRICTRIS DATA_DIR - frictris sweep --slurm on a real SLURM
# (spec/FORMATS.md section 8, "SLURM"; ctest label slurm, root only):
#
#   1. starts a single-node cluster on localhost (slurm_cluster.sh: munged,
#      slurmctld, slurmd, everything in a scratch folder), a daemon that
#      cannot start being a failure with its log, never a skip;
#   2. writes the scripts of the quick preset's L = 20 sweep (DATA_DIR/
#      quick-L20.sweep, 36 runs) as an array of 4 tasks and submits them;
#   3. requeues a task mid-run (stopped first, to be sure a run is in
#      progress; scontrol requeue: SIGTERM to the task, whose runs write
#      their checkpoints and stop), and checks that the task ran
#      again (SLURM_RESTART_COUNT 1) and continued its runs from their
#      checkpoints;
#   4. waits for the merge job (afterok on the array) and compares the
#      merged folder with a single-process `frictris sweep` byte for byte;
#   5. stops the daemons it started, by their pids, and removes its files.
#
# Prints "slurm: ..." lines and the throughput; exit 1 on any failure.
set -euo pipefail
F=$1
DATA=$2
case $F in /*) ;; *) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
DATA=$(cd "$DATA" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tests/cluster/slurm_cluster.sh
. "$here/slurm_cluster.sh"

say() { echo "slurm: $*"; }
fail() {
    echo "slurm: FAIL: $*" >&2
    for f in "$tmp"/res.slurm/*.log; do
        [ -f "$f" ] && { echo "----- $f" >&2; tail -n 20 "$f" >&2; }
    done
    exit 1
}
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-slurm.XXXXXX")
cluster=$tmp/cluster
mkdir "$cluster"
trap 'slurm_cluster_stop "$cluster" || true; rm -rf "$tmp"' EXIT
[ "$(id -u)" -eq 0 ] || fail "the cluster's daemons run as root (SlurmUser=root): run as root"
for tool in munged slurmctld slurmd sbatch squeue scontrol; do
    command -v "$tool" >/dev/null 2>&1 || fail "$tool is missing: install slurm-wlm and munge (.ci/install-deps)"
done

t0=$(now)
slurm_cluster_start "$cluster" || fail "the cluster did not start (its log is above)"
say "a single-node cluster up in $(elapsed "$t0") s ($(sinfo -h -o '%c CPUs, %m MB, partition %P'))"

cd "$tmp"
cp "$DATA/quick-L20.sweep" "$DATA/base.scene" .
t0=$(now)
"$F" sweep quick-L20.sweep --out ref -j 2 2>/dev/null || fail "the single-process sweep"
t_ref=$(elapsed "$t0")

# 2. the scripts, submitted
"$F" sweep quick-L20.sweep --out res --slurm 4 --cpus-per-task=1 --time=10 >slurm.out ||
    fail "sweep --slurm: $(cat slurm.out)"
for s in array.sbatch merge.sbatch submit.sh; do
    [ -x "res.slurm/$s" ] || fail "sweep --slurm wrote no res.slurm/$s"
done
grep -q '^#SBATCH --requeue$' res.slurm/array.sbatch && grep -q '^#SBATCH --signal=B:USR1@60$' res.slurm/array.sbatch &&
    grep -q '^#SBATCH --time=10$' res.slurm/merge.sbatch || fail "the scripts lack their #SBATCH lines"
t0=$(now)
sh res.slurm/submit.sh >submit.out || fail "submit.sh: $(cat submit.out)"
array=$(sed -n 's/.*submitted the array \([0-9]*\) (4 tasks) and the merge \([0-9]*\)$/\1/p' submit.out)
merge=$(sed -n 's/.*submitted the array \([0-9]*\) (4 tasks) and the merge \([0-9]*\)$/\2/p' submit.out)
[ -n "$array" ] && [ -n "$merge" ] || fail "submit.sh printed: $(cat submit.out)"
say "submitted the array $array (4 tasks) and the merge $merge"

# 3. a task requeued mid-run.  A run of this sweep lasts about 0.1 s, less
# than a requeue's SIGTERM may take to arrive, so the task's processes are
# first stopped (SIGSTOP, behind SLURM's back) and looked at while they
# stand still: a run must be in progress, its NAME.ckpt there, its run not
# in the shard's manifest, and its checkpoint at most at tap 4000 (of 5000;
# checkpoint_every = 250, so at least 750 taps are left).  Only then is the
# task requeued (scontrol requeue: SLURM sends SIGCONT, then SIGTERM, which
# the run reads at its next tap boundary: it writes its checkpoint and
# stops); a task that is not in that state is continued and looked at again.
shard_pids() { pgrep -f -- "--shard $1/4" || true; }
stopped() { # stopped PIDS: every one is stopped (or gone)
    local pid st
    for pid in $1; do
        st=$(awk '{ print $3 }' "/proc/$pid/stat" 2>/dev/null || echo gone)
        [ "$st" = T ] || [ "$st" = gone ] || return 1
    done
}
in_progress() { # in_progress SHARD: a run with a checkpoint far from its end
    local ck name tap
    for ck in "res.shards/$1/runs/"*.ckpt; do
        [ -f "$ck" ] || continue
        name=$(basename "$ck" .ckpt)
        grep -qs "^run $name " "res.shards/$1/manifest" && continue
        tap=$(sed -n 's/^tap \([0-9]*\)$/\1/p' "$ck")
        [ -n "$tap" ] && [ "$tap" -le 4000 ] && return 0
    done
    return 1
}
requeued=""
tries=0
deadline=$(($(date +%s) + 120))
while [ -z "$requeued" ] && [ "$(date +%s)" -lt "$deadline" ]; do
    for task in $(squeue -h -j "$array" -t RUNNING -o '%K' 2>/dev/null); do
        shard=$((task + 1))
        grep -qs '^run ' "res.shards/$shard/manifest" || continue
        pids=$(shard_pids "$shard")
        [ -n "$pids" ] || continue
        kill -STOP $pids 2>/dev/null || true
        tries=$((tries + 1))
        for _ in $(seq 100); do stopped "$pids" && break; sleep 0.01; done
        # a process the sweep forked since is stopped too
        more=$(shard_pids "$shard")
        [ "$more" = "$pids" ] || { kill -STOP $more 2>/dev/null || true; sleep 0.05; }
        if stopped "$more" && in_progress "$shard" && scontrol requeue "${array}_$task" 2>/dev/null; then
            requeued=$task
            break
        fi
        kill -CONT $more 2>/dev/null || true
    done
    sleep 0.02
done
[ -n "$requeued" ] || fail "no task could be requeued mid-run"
say "requeued task ${array}_$requeued mid-run (shard $((requeued + 1)) had a run in progress with its checkpoint; $tries stops)"

# 4. the merge (afterok), then the folder against the single sweep
st=$(slurm_wait_job "$merge" 300) || fail "the merge job did not end in 300 s"
t_slurm=$(elapsed "$t0")
log=res.slurm/shard-$requeued.log
grep -q 'restart 1' "$log" || fail "task $requeued did not run again after its requeue"
grep -q 'stopped by signal 15' "$log" ||
    fail "task $requeued's sweep was not stopped by the requeue's SIGTERM (killed without its checkpoints?)"
grep -q 'continuing from its checkpoint after tap' "$log" ||
    fail "task $requeued's runs did not continue from their checkpoints"
case $st in COMPLETED*) ;; *) fail "the merge job ended $st: $(cat res.slurm/merge.log)" ;; esac
diff -r ref res >diff.out || fail "the merged folder differs from the single sweep: $(head -n 5 diff.out)"
[ -z "$(find res.shards -name '*.ckpt')" ] || fail "checkpoints left in the shards"
say "task $requeued: $(grep -c 'continuing from its checkpoint' "$log") runs continued from their checkpoints; $(grep -c '^run ' res/manifest) runs merged, identical to the single sweep"
awk -v a="$t_ref" -v b="$t_slurm" 'BEGIN {
    printf "slurm: throughput: sweep -j 2: 36 runs in %.1f s (%.0f runs/min); SLURM 2 CPUs, 4 tasks with a requeue, submit to merge: %.1f s (%.0f runs/min)\n", a, 36 * 60 / a, b, 36 * 60 / b }'

# 5. the daemons stopped by their pids (the EXIT trap again is harmless)
pids=$(cat "$cluster"/run/*.mypid)
[ "$(echo "$pids" | wc -w)" -eq 3 ] || fail "the cluster recorded $(echo "$pids" | wc -w) daemons, not 3"
slurm_cluster_stop "$cluster"
for pid in $pids; do
    ! kill -0 "$pid" 2>/dev/null || fail "a daemon (pid $pid, $(cat "/proc/$pid/comm")) still runs"
done
say "ok: the daemons (pids $(echo $pids)) stopped"
