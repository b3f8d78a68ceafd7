# shellcheck shell=bash
# slurm_cluster.sh - throw-away single-node SLURM cluster on localhost.
#
# Source this file from a bash test script, then:
#
#   d=$(mktemp -d)
#   trap 'slurm_cluster_stop "$d"; rm -rf "$d"' EXIT
#   slurm_cluster_start "$d"        # munged + slurmctld + slurmd, node idle
#   id=$(sbatch --parsable ... job.sh)
#   st=$(slurm_wait_job "$id" 120)  # final state, e.g. COMPLETED
#   slurm_cluster_stop "$d"         # idempotent, EXIT-trap safe
#
# Everything (config, munge key and socket, state, spool, logs, pid files)
# lives under DIR.  slurm_cluster_start exports SLURM_CONF=DIR/slurm.conf so
# that sbatch/squeue/scontrol/scancel/sinfo use this cluster (and unsets
# inherited SLURM_*/SBATCH_*/SQUEUE_*... client variables).  Needs root
# (SlurmUser=SlurmdUser=root) and the Debian packages slurm-wlm and munge.
# Written for `set -euo pipefail` callers: every function checks its own
# steps and returns non-zero with a message on stderr (set -e does not act
# inside a function called from `if`/`||`).
#
# Optional environment: SLURM_TEST_PORT (SlurmctldPort; SlurmdPort is +1),
# SLURM_TEST_START_TIMEOUT (seconds, default 30).

# Print an error, plus the tail of each given log file, to stderr.
_slurm_fail() {
    local msg=$1 f; shift
    echo "slurm_cluster: ERROR: $msg" >&2
    for f in "$@"; do
        [[ -f $f ]] && { echo "----- $f (last 60 lines) -----" >&2; tail -n 60 "$f" >&2; }
    done
    return 1
}

# True if something listens on 127.0.0.1:$1.
_slurm_port_busy() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

# Pick a free pair of TCP ports (N, N+1), derived from $$ unless given.
_slurm_pick_ports() {
    local p=${SLURM_TEST_PORT:-$((16817 + ($$ % 4000) * 2))} i
    for ((i = 0; i < 50; i++, p += 2)); do
        if ! _slurm_port_busy "$p" && ! _slurm_port_busy $((p + 1)); then
            echo "$p"; return 0
        fi
    done
    _slurm_fail "no free port pair found near $p"
}

# Write DIR/slurm.conf.  $2 = SlurmctldPort (SlurmdPort = $2 + 1).
_slurm_write_conf() {
    local d=$1 port=$2 host cpus mem
    host=$(hostname -s)
    cpus=$(nproc)
    # RealMemory a bit below MemTotal (MB), so the node is never "low memory".
    mem=$(awk '/^MemTotal:/ {m = int($2 / 1024 * 0.95); print (m > 1 ? m : 1)}' /proc/meminfo)
    cat >"$d/slurm.conf" <<EOF
ClusterName=frictris-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
# socket= : our own munged. cred_expire also delays a requeued job's restart
# (default 120 s); 10 s keeps requeue tests fast.
AuthInfo=socket=$d/munge/munge.socket,cred_expire=10
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$d/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1,sched_min_interval=100000
MpiDefault=none
SwitchType=switch/none
JobRequeue=1
ReturnToService=2
KillWait=5
# Finished jobs stay visible to 'scontrol show job' for MinJobAge seconds.
MinJobAge=300
InactiveLimit=0
MailProg=/bin/true
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
SlurmdParameters=config_overrides
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    : >"$d/plugstack.conf"   # keep /etc/slurm/plugstack.conf (SPANK) out
}

# Create a munge key and start munged -F in the background (pid in DIR/run).
_slurm_start_munged() {
    local d=$1 i
    if ! { dd if=/dev/urandom of="$d/munge/munge.key" bs=1 count=1024 status=none &&
        chmod 400 "$d/munge/munge.key"; }; then
        _slurm_fail "cannot create munge key"; return 1
    fi
    munged -F -f --key-file="$d/munge/munge.key" --socket="$d/munge/munge.socket" \
        --pid-file="$d/munge/munged.pid" --log-file="$d/log/munged.log" \
        --seed-file="$d/munge/munged.seed" </dev/null >>"$d/log/munged.out" 2>&1 &
    echo $! >"$d/run/munged.mypid"
    for ((i = 0; i < 100; i++)); do    # ~10 s: wait for a working socket
        if [[ -S $d/munge/munge.socket ]] &&
            munge -n -S "$d/munge/munge.socket" 2>/dev/null |
            unmunge -S "$d/munge/munge.socket" >/dev/null 2>&1; then
            return 0
        fi
        kill -0 "$(cat "$d/run/munged.mypid")" 2>/dev/null || break
        sleep 0.1
    done
    _slurm_fail "munged did not start" "$d/log/munged.out" "$d/log/munged.log"
}

# Start daemon $2 (slurmctld|slurmd) with -D in the background, pid in DIR/run.
_slurm_start_daemon() {
    local d=$1 name=$2; shift 2
    "$name" -D -f "$d/slurm.conf" "$@" </dev/null >>"$d/log/$name.out" 2>&1 &
    echo $! >"$d/run/$name.mypid"
}

# Poll every 0.2 s, for up to $2 seconds, until command "${@:3}" succeeds;
# give up early if the daemon whose pid is in file $1 died.
_slurm_poll() {
    local pidf=$1 end=$((SECONDS + $2)); shift 2
    while ((SECONDS <= end)); do
        "$@" && return 0
        kill -0 "$(cat "$pidf")" 2>/dev/null || return 1
        sleep 0.2
    done
    return 1
}

# Drop client settings inherited from an outer SLURM job or user profile
# (SBATCH_PARTITION, SLURM_JOB_ID, SQUEUE_FORMAT, ...); keep SLURM_CONF.
_slurm_clean_env() {
    local v
    for v in $(compgen -e); do
        case $v in
        SLURM_CONF) ;;
        SLURM_* | SBATCH_* | SALLOC_* | SRUN_* | SQUEUE_* | SINFO_* | SCANCEL_* | SCONTROL_*) unset "$v" ;;
        esac
    done
}

_slurm_ctld_up() { [[ $(scontrol ping 2>/dev/null) == *" is UP"* ]]; }
_slurm_node_idle() { [[ $(sinfo -h -o %T 2>/dev/null) == idle* ]]; }

# slurm_cluster_start DIR : start munged, slurmctld and slurmd under DIR,
# export SLURM_CONF and wait until the node is idle.
slurm_cluster_start() {
    local d=${1:?usage: slurm_cluster_start DIR} port t=${SLURM_TEST_START_TIMEOUT:-30}
    d=$(cd "$d" && pwd -P) || { _slurm_fail "no directory $1"; return 1; }
    [[ $(id -u) == 0 ]] || { _slurm_fail "must run as root"; return 1; }
    # munged refuses group/world-writable key/socket dirs (mktemp -d is 700;
    # its "Socket is inaccessible" warning is harmless: all clients are root).
    if ! { mkdir -p "$d"/{munge,state,spool,run,log} && chmod 755 "$d/munge"; }; then
        _slurm_fail "cannot create directories in $d"; return 1
    fi
    port=$(_slurm_pick_ports) || return 1
    _slurm_write_conf "$d" "$port" || { _slurm_fail "cannot write $d/slurm.conf"; return 1; }
    _slurm_clean_env
    export SLURM_CONF=$d/slurm.conf
    _slurm_start_munged "$d" || return 1
    _slurm_start_daemon "$d" slurmctld -i
    _slurm_poll "$d/run/slurmctld.mypid" "$t" _slurm_ctld_up ||
        { _slurm_fail "slurmctld did not start" "$d/log/slurmctld.out" "$d/log/slurmctld.log"; return 1; }
    _slurm_start_daemon "$d" slurmd -N "$(hostname -s)"
    _slurm_poll "$d/run/slurmd.mypid" "$t" _slurm_node_idle ||
        { _slurm_fail "slurmd did not start or node not idle (sinfo: $(sinfo -h -o '%T %E' 2>&1))" \
            "$d/log/slurmd.out" "$d/log/slurmd.log" "$d/log/slurmctld.log"; return 1; }
}

# Send TERM to the recorded pid in pid file $1 (if it is still the expected
# program $2), KILL after ~5 s, reap it; remove the pid file.
_slurm_kill() {
    local f=$1 comm=$2 pid i
    [[ -f $f ]] || return 0
    pid=$(cat "$f")
    if [[ $(cat "/proc/$pid/comm" 2>/dev/null) == "$comm" ]]; then
        kill -TERM "$pid" 2>/dev/null || true
        for ((i = 0; i < 50; i++)); do
            [[ -d /proc/$pid && $(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null) != Z ]] || break
            sleep 0.1
        done
        kill -KILL "$pid" 2>/dev/null || true
        wait "$pid" 2>/dev/null || true   # reap if it is our child
    fi
    rm -f "$f"
}

# Print the pids of this cluster's slurmstepd processes (they are detached
# from slurmd but inherit its SLURM_CONF=DIR/slurm.conf environment).
_slurm_stepds() {
    local p
    for p in $(pgrep -x slurmstepd || true); do
        tr '\0' '\n' 2>/dev/null <"/proc/$p/environ" | grep -x "SLURM_CONF=$1/slurm.conf" >/dev/null && echo "$p"
    done
    return 0
}

# slurm_cluster_stop DIR : cancel remaining jobs, stop slurmd, slurmctld and
# munged (only the pids recorded by slurm_cluster_start).  Idempotent.
slurm_cluster_stop() {
    local d=${1:?usage: slurm_cluster_stop DIR} i
    d=$(cd "$d" 2>/dev/null && pwd -P) || return 0   # same path as at start
    [[ -d $d/run ]] || return 0
    if [[ -f $d/run/slurmctld.mypid && -f $d/slurm.conf ]]; then
        # Cancel jobs first: their slurmstepd would outlive slurmd.
        SLURM_CONF=$d/slurm.conf scancel --full --quiet --user=root >/dev/null 2>&1 || true
        for ((i = 0; i < 75; i++)); do   # up to 15 s (KillWait=5)
            [[ -z $(SLURM_CONF=$d/slurm.conf squeue -h -o %i 2>/dev/null) ]] && break
            sleep 0.2
        done
    fi
    for ((i = 0; i < 50; i++)); do   # stepds linger ~1-2 s after a job ends
        [[ -z $(_slurm_stepds "$d") ]] && break
        sleep 0.2
    done
    # shellcheck disable=SC2046 # word splitting of the pid list is intended
    kill -KILL $(_slurm_stepds "$d") 2>/dev/null || true
    _slurm_kill "$d/run/slurmd.mypid" slurmd
    _slurm_kill "$d/run/slurmctld.mypid" slurmctld
    _slurm_kill "$d/run/munged.mypid" munged
    [[ ${SLURM_CONF:-} != "$d/slurm.conf" ]] || unset SLURM_CONF
    return 0
}

# slurm_wait_job JOBID TIMEOUT : wait up to TIMEOUT seconds until JOBID (a
# job, an array job id = all its tasks, or one task ID_N) has left the queue,
# then print its final state(s), e.g. COMPLETED, or COMPLETED,FAILED for a
# mixed array (nothing if already purged, after MinJobAge=300 s).  Returns 0
# once the job is gone whatever its state (check the output), 1 on timeout.
slurm_wait_job() {
    local id=${1:?usage: slurm_wait_job JOBID TIMEOUT} end=$((SECONDS + ${2:?usage: slurm_wait_job JOBID TIMEOUT})) q
    while ((SECONDS <= end)); do
        # All jobs, one line per array task: "ARRAY_JOB_ID ID[_TASK] OWN_JOBID".
        if q=$(squeue -h -r -o '%F %i %A' 2>/dev/null) &&
            ! awk -v id="$id" '$1 == id || $2 == id || $3 == id {f = 1} END {exit !f}' <<<"$q"; then
            scontrol -o show job "$id" 2>/dev/null |
                sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | paste -sd, - || true
            return 0
        fi
        sleep 0.5
    done
    _slurm_fail "job $id still queued after ${2}s: $(squeue -h -r -o '%i %T %r' 2>&1)"
}
