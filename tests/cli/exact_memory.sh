#!/bin/sh
# exact_memory.sh FRICTRIS - precision = exact within its memory (spec/MODEL.md
# R15, spec/FORMATS.md section 6): a pile whose exact loads could need more
# than the cap is refused before any work (exit 2, one line at the place of
# the precision key, empty stdout, no file created), and an allocation that
# fails under `ulimit -v` ends the program with one line and exit 1, its
# temporaries removed: never GMP's abort (exit 134) or a core.
set -u
F=$1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-exact-memory.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# expect NAME STATUS STDERR_LINE_PATTERN COMMAND...: the status, one stderr
# line matching the (grep -E) pattern, empty stdout, and nothing new in the
# folder but the maps.
expect() {
    name=$1 status=$2 pattern=$3
    shift 3
    before=$(ls | grep -v -e '^out.txt$' -e '^err.txt$')
    "$@" >out.txt 2>err.txt
    st=$?
    after=$(ls | grep -v -e '^out.txt$' -e '^err.txt$')
    bad=""
    [ "$st" -eq "$status" ] || bad="$bad status $st;"
    [ "$(wc -l <err.txt | tr -d ' ')" = 1 ] || bad="$bad $(wc -l <err.txt) stderr lines;"
    grep -Eq -- "$pattern" err.txt || bad="$bad stderr '$(cat err.txt)';"
    [ -s out.txt ] && bad="$bad stdout not empty;"
    [ "$before" = "$after" ] || bad="$bad files: $(echo $after);"
    ls core* >/dev/null 2>&1 && bad="$bad a core file;"
    [ -z "$bad" ] && ok "$name" || fail "$name:$bad"
}

# Full piles (the ground state, R5), written fast.
for n in 300 400; do
    "$F" run --set init=ground --set width=$n --set height=$n --set taps=0 --final-map g$n.map \
        >/dev/null 2>&1 || fail "ground map $n"
done
printf 'init = map:g300.map\nprecision = exact\nq = 0.3\ntaps = 2\n' >g300.scene
printf 'width = 1000\nheight = 1000\nprecision = exact\nq = 0.3\n' >big.scene

# --- the cap: refused before any work, exit 2 ---------------------------------
CAP='more than the cap of 2 GiB \(MODEL.md R15\): take a smaller box or a shorter binary q$'
expect "run refuses a 1000 x 1000 pile at q = 0.3 at the precision line" 2 \
    "^frictris: big.scene:3:13: error: precision = exact needs up to 3\.6 GiB for width 1000 x height 1000 at q = 0\.3 \(k / 2\^54\), $CAP" \
    "$F" run big.scene --trace t.csv --final-map m.map --final-loads l.txt
expect "run refuses it with --set, naming the --set" 2 \
    "^frictris: --set precision=exact: error: precision = exact needs up to 3\.0 GiB for width 1000 x height 900 at q = 0\.1 \(k / 2\^55\), $CAP" \
    "$F" run --set width=1000 --set height=900 --set q=0.1 --set precision=exact --trace t.csv
expect "check refuses a map as it stands at q = 2^-1074" 2 \
    "^frictris: --set precision=exact: error: precision = exact needs up to 4\.5 GiB for the map g400\.map as it stands \(width 400 x height 400\) at q = 5e-324 \(k / 2\^1074\), $CAP" \
    "$F" check g400.map --set precision=exact --set q=5e-324
expect "loads refuses it too" 2 "^frictris: --set precision=exact: error: precision = exact needs up to" \
    "$F" loads g400.map --set q=5e-324 --set precision=exact
# the same piles in binary64, and exact ones under the cap, run
"$F" check g400.map --set q=5e-324 >/dev/null 2>&1 && ok "check in binary64" || fail "check in binary64"
"$F" check g300.map --set precision=exact --set q=0.5 >/dev/null 2>&1 &&
    ok "check in exact under the cap" || fail "check in exact under the cap"

# --- out of memory: exit 1, one line, never an abort ---------------------------
OOM='^frictris: error: out of memory in exact precision \([0-9.]+ MiB held, [0-9]+ more bytes asked for\)$'
ulimit -c 0 2>/dev/null
(
    ulimit -v 40000 || exit 3
    # a sanitizer build reserves terabytes of shadow memory: no ulimit -v
    "$F" version >/dev/null 2>&1 || exit 3
    expect "check out of memory under ulimit -v" 1 "$OOM" \
        "$F" check g300.map --set precision=exact --set q=0.3
    expect "run out of memory: no output, no temporary left" 1 "$OOM" \
        "$F" run g300.scene --trace t.csv --final-map m.map
    exit $fails
)
case $? in
3) echo "skip: ulimit -v is not available (or the build is a sanitizer's)" ;;
0) ;;
*) fails=$((fails + 1)) ;;
esac

[ "$fails" -eq 0 ] && echo "all passed" || echo "$fails failed"
[ "$fails" -eq 0 ]
