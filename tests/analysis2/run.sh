#!/bin/sh
# run.sh FRICTRIS: `frictris fit --sweep --bootstrap` against analysis2.py, the
# second implementation of spec/ANALYSIS.md written from the spec alone
# (README.md).  Two sweep sets, both made with FRICTRIS's own `sweep`:
#   real: boxes L = H = 20, 30, 40, the spec's w_c grid round(L f) and inf,
#         4 seeds, 2000 taps, engine = fast, record = rho,mu,R,phi,N,mu_pile;
#   synth: the same grid (1000 taps) with every trace rewritten by synth.py
#         into data of known laws (F1 rising points, frozen plateaus, an
#         unresolved point, F1 chi2/dof > 1, R's threshold, duplicates), so
#         that every rule of A5, D and the fits is exercised on well-posed
#         data.
# Each is fitted by FRICTRIS and by analysis2.py with --bootstrap 20, and the
# tables compared by compare.py (its tolerances: the comment at its top).
# Prints ok/FAIL per set; exit 0 only if both match.  Needs /usr/bin/python3
# with numpy and scipy.
set -u
FRICTRIS=${1:?usage: run.sh FRICTRIS}
case $FRICTRIS in /*) ;; *) FRICTRIS=$(pwd)/$FRICTRIS ;; esac
HERE=$(cd "$(dirname "$0")" && pwd)
PY=/usr/bin/python3
B=20

if ! $PY -c 'import numpy, scipy' 2>/dev/null; then
    echo "FAIL: $PY lacks numpy or scipy"
    exit 1
fi
T=$(mktemp -d "${TMPDIR:-/tmp}/analysis2.XXXXXX") || exit 1
[ -n "${A2_KEEP:-}" ] && echo "keeping $T" || trap 'rm -rf "$T"' EXIT INT TERM HUP

# the w_c grid of spec/ANALYSIS.md ("The reproduction"): round(L f), each once
grid() {
    $PY -c "
import math, sys
L = int(sys.argv[1]); v = []
for f in (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1, 1.5, 3):
    w = max(1, int(math.floor(L * f + 0.5)))
    if w not in v:
        v.append(w)
print(' '.join(map(str, v)))" "$1"
}

# make SET TAPS: the three box sweeps of a set in $T/SET/dL
make() {
    mkdir -p "$T/$1" || return 1
    printf 'taps = %s\nrecord = rho,mu,R,phi,N,mu_pile\nengine = fast\n' "$2" > "$T/$1/base.scene"
    for L in 20 30 40; do
        printf 'scene = base.scene\nseeds = 4\nwidth = %s\nheight = @width\nw_c = %s inf\n' \
            "$L" "$(grid $L)" > "$T/$1/s$L.sweep"
        "$FRICTRIS" sweep "$T/$1/s$L.sweep" --out "$T/$1/d$L" -j 2 > "$T/$1/sweep$L.log" 2>&1 ||
            { echo "FAIL: $1: frictris sweep L = $L"; cat "$T/$1/sweep$L.log"; return 1; }
    done
}

# check SET [COMPARE-OPTIONS]: both fits, then the comparison
check() {
    set_=$1; shift
    D="$T/$set_"
    "$FRICTRIS" fit --sweep "$D/d20" --sweep "$D/d30" --sweep "$D/d40" --bootstrap $B \
        --out "$D/c" > "$D/c.log" 2>&1 &
    cpid=$!
    $PY "$HERE/analysis2.py" --sweep "$D/d20" --sweep "$D/d30" --sweep "$D/d40" \
        --bootstrap $B --out "$D/py" > "$D/py.log" 2>&1
    prc=$?
    wait $cpid
    crc=$?
    if [ $crc -ne 0 ]; then echo "FAIL: $set_: frictris fit exit $crc"; cat "$D/c.log"; return 1; fi
    if [ $prc -ne 0 ]; then echo "FAIL: $set_: analysis2.py exit $prc"; cat "$D/py.log"; return 1; fi
    if $PY "$HERE/compare.py" "$D/c" "$D/py" "$@" > "$D/cmp.txt" 2>&1; then
        sed 's/^/  /' "$D/cmp.txt"
        echo "ok: $set_: the C program's tables and analysis2.py's agree"
        return 0
    fi
    sed 's/^/  /' "$D/cmp.txt"
    echo "FAIL: $set_: the tables differ (above)"
    return 1
}

status=0
if make real 2000; then
    # simulated small boxes: per-seed F8 comparisons on staircase windows are
    # the optimisers' limits at infinity (compare.py --lenient-laws, README)
    check real --lenient-laws || status=1
else
    status=1
fi
if make synth 1000; then
    for L in 20 30 40; do
        $PY "$HERE/synth.py" "$T/synth/d$L" || { echo "FAIL: synth.py d$L"; status=1; }
    done
    check synth || status=1
else
    status=1
fi
exit $status
