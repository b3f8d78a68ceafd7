#!/bin/sh
# nonregular.sh FRICTRIS VECTORS - a FIFO, a device or a folder where a
# vectors folder holds a file (spec/FORMATS.md section 6, "Inputs"): verify
# and conform refuse it at once, exit 2, with the one line
# "PATH: error: is a FIFO, not a regular file", nothing on stdout, the
# folder untouched.  (The catalogue, tests/bad-inputs, has the files a user
# names; these are files a folder holds.)  Every command runs under
# `timeout`: a reader that waits for the FIFO's writer fails by time.
#
# Prints "ok: ..." or "FAIL: ..." for every check and exits 1 if any failed.
set -u

if [ $# -ne 2 ] || [ ! -x "$1" ] || [ ! -d "$2" ]; then
    echo "usage: $0 FRICTRIS VECTORS" >&2
    exit 2
fi
F=$1
case $F in /*) ;; */*) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
V=$(cd "$2" && pwd)
LC_ALL=C
export LC_ALL

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-nonregular.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM
cd "$tmp" || exit 1
mkdir scratch
TMPDIR=$tmp/scratch
export TMPDIR

fails=0
ok() { echo "ok: $*"; }
fail() {
    echo "FAIL: $*"
    fails=$((fails + 1))
}

# refused WHAT STATUS LINE COMMAND...: the exit status, stderr exactly LINE,
# stdout empty (with allow_out=yes: conform's report of the stages before,
# without a verdict), the folder vec as it was.
allow_out=no
refused() {
    what=$1 want=$2 line=$3
    shift 3
    before=$(ls -lR vec | cksum)
    timeout 20 "$@" >out 2>err
    st=$?
    printf '%s\n' "$line" >err.want
    if [ "$st" -eq 124 ]; then
        fail "$what: hung (killed by timeout)"
    elif [ "$st" -ne "$want" ]; then
        fail "$what: exit status $st, expected $want"
        sed 's/^/    /' err
    elif ! cmp -s err err.want; then
        fail "$what: stderr is not the one line '$line':"
        sed 's/^/    /' err
    elif [ -s out ] && { [ "$allow_out" = no ] || grep -q '^conform: ' out; }; then
        fail "$what: wrote to stdout"
    elif [ "$(ls -lR vec | cksum)" != "$before" ]; then
        fail "$what: changed the vectors folder"
    else
        ok "$what"
    fi
}

printf 't,rho\n0,0.5\n' >t.csv
# fresh FILE KIND: a copy of the vectors with FILE replaced by a FIFO, a
# folder or a link to /dev/zero
fresh() {
    rm -rf vec && cp -RL "$V" vec && rm -f "vec/$1" || exit 1
    case $2 in
    fifo) mkfifo "vec/$1" ;;
    dir) mkdir "vec/$1" ;;
    device) ln -s /dev/zero "vec/$1" ;;
    esac
}
IMPL="$F run {scene} --trace {trace} --final-map {map}"
LOADS="$F loads {map} --set w_c={w_c} --set q={q} > {loads}"

fresh trajectories/H1.csv fifo
refused "verify: a FIFO as the vector's trace" 2 \
    "frictris: vec/trajectories/H1.csv: error: is a FIFO, not a regular file" \
    "$F" verify trajectories/H1 --trace t.csv --vectors vec
fresh trajectories/H1.csv device
refused "verify: a link to /dev/zero as the vector's trace" 2 \
    "frictris: vec/trajectories/H1.csv: error: is a character device, not a regular file" \
    "$F" verify trajectories/H1 --trace t.csv --vectors vec
fresh trajectories/H1.csv dir
refused "verify: a folder as the vector's trace" 2 \
    "frictris: vec/trajectories/H1.csv: error: is a directory, not a file" \
    "$F" verify trajectories/H1 --trace t.csv --vectors vec

fresh trajectories/H1.scene fifo
refused "conform: a FIFO as a vector's scene" 2 \
    "frictris: vec/trajectories/H1.scene: error: is a FIFO, not a regular file" \
    "$F" conform --vectors vec --run "$IMPL"
allow_out=yes # the trajectories' cases are reported before the loads stage
fresh loads.json fifo
refused "conform: a FIFO as the loads vectors' index" 2 \
    "frictris: vec/loads.json: error: is a FIFO, not a regular file" \
    "$F" conform --vectors vec --run "$IMPL" --loads "$LOADS"
fresh loads.json device
refused "conform: a link to /dev/zero as the loads vectors' index" 2 \
    "frictris: vec/loads.json: error: is a character device, not a regular file" \
    "$F" conform --vectors vec --run "$IMPL" --loads "$LOADS"
if [ -z "$(ls scratch)" ]; then ok "no scratch folder left"; else fail "scratch left: $(ls scratch)"; fi

[ "$fails" -eq 0 ] || exit 1
exit 0
