#!/bin/sh
# verify.sh FRICTRIS VECTORS [ENGINE] - frictris verify against spec/vectors/:
# PASS on the program's own outputs for every trajectory, rain and loads
# vector, and the right first divergence (file, line, tap or site, column,
# expected and actual, governing rule; exit status 1) on deliberately altered
# traces, maps, loads dumps and draw logs.
# ENGINE = fast: every trajectory, rain and loads vector computed with
# --set engine=fast (MODEL.md R14; draw logs are the reference path's, so
# they are not written), and only the PASS part.
set -u
F=$1
V=$2
ENGINE=${3:-ref}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-verify.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# --- PASS on our own outputs ---------------------------------------------
n=0
for scene in "$V"/trajectories/*.scene; do
    name=$(basename "$scene" .scene)
    extra="--set engine=$ENGINE"
    [ -f "$V/trajectories/$name.draws" ] && [ "$ENGINE" = ref ] && extra="--draws $tmp/$name.draws"
    # shellcheck disable=SC2086
    "$F" run "$scene" --trace "$tmp/$name.csv" --final-map "$tmp/$name.map" $extra || { fail "run $name"; continue; }
    vextra=""
    [ -f "$tmp/$name.draws" ] && vextra="--draws $tmp/$name.draws"
    # shellcheck disable=SC2086
    out=$("$F" verify "trajectories/$name" --vectors "$V" --trace "$tmp/$name.csv" --map "$tmp/$name.map" $vextra)
    st=$?
    if [ $st -eq 0 ] && ! echo "$out" | grep -qv '^PASS '; then n=$((n + 1)); else fail "verify $name: exit $st: $out"; fi
done
[ "$n" -ge 20 ] && ok "verify PASS on all $n trajectories" || fail "only $n trajectories passed"

for m in "$V"/rain/*.map; do
    name=$(basename "$m" .map)
    L=$(echo "$name" | sed 's/^L\([0-9]*\)-.*/\1/'); H=$(echo "$name" | sed 's/.*-H\([0-9]*\)-.*/\1/')
    s=$(echo "$name" | sed 's/.*-seed\([0-9]*\)-.*/\1/'); c=$(echo "$name" | sed 's/.*-max//')
    "$F" run --set width="$L" --set height="$H" --set seed="$s" --set max_grains="$c" --set taps=0 \
        --set engine="$ENGINE" --final-map "$tmp/rain.map" >/dev/null || fail "rain run $name"
    "$F" verify "rain/$name" --vectors "$V" --map "$tmp/rain.map" >/dev/null || fail "verify rain/$name"
done
ok "verify PASS on every rain vector"

# loads: recompute every case with frictris loads (its name carries w_c and q)
for d in "$V"/loads/*.loads; do
    case=$(basename "$d" .loads)
    map=${case%%.*}; tag=${case#*.}
    tag=${tag#tie-} # a tie's name carries its w_c too
    wc=$(echo "$tag" | sed 's/^wc\(.*\)-q.*/\1/'); q=$(echo "$tag" | sed 's/.*-q//')
    "$F" loads "$V/maps/$map.map" --set w_c="$wc" --set q="$q" --set engine="$ENGINE" >"$tmp/l.loads" || fail "loads $case"
    "$F" verify "loads/$case" --vectors "$V" --loads "$tmp/l.loads" >/dev/null || fail "verify loads/$case"
done
ok "verify PASS on every loads vector"

if [ "$ENGINE" != ref ]; then
    [ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
    echo "all checks passed (engine = $ENGINE)"
    exit 0
fi

# --- the first divergence ------------------------------------------------
# expect_fail DESCRIPTION PATTERN... -- COMMAND: exit 1 and every pattern in the output
expect_fail() {
    what=$1; shift
    pats=""
    while [ "$1" != "--" ]; do pats="$pats
$1"; shift; done
    shift
    out=$("$@" 2>&1)
    st=$?
    if [ $st -ne 1 ]; then fail "$what: exit $st, expected 1: $out"; return; fi
    missing=""
    echo "$pats" | while IFS= read -r p; do
        [ -z "$p" ] && continue
        printf '%s\n' "$out" | grep -qF -- "$p" || echo "$p"
    done >"$tmp/missing"
    if [ -s "$tmp/missing" ]; then fail "$what: output lacks '$(head -n 1 "$tmp/missing")': $out"; else ok "$what"; fi
}

t=tap-wc12
# mu at t = 5 (line 7) altered
awk -F, 'BEGIN{OFS=","} NR==7{$3="0.5"} {print}' "$V/trajectories/$t.csv" >"$tmp/alt.csv"
expect_fail "altered trace: mu at t = 5" "FAIL trace" "alt.csv:7" "t = 5, column mu" \
    "expected: $(sed -n 7p "$V/trajectories/$t.csv" | cut -d, -f3)" "actual:   0.5" "R11" "R12" \
    -- "$F" verify "trajectories/$t" --vectors "$V" --trace "$tmp/alt.csv"
# rho at t = 0 (line 2): the initial packing
awk -F, 'BEGIN{OFS=","} NR==2{$2="0.25"} {print}' "$V/trajectories/$t.csv" >"$tmp/alt0.csv"
expect_fail "altered trace: rho at t = 0" "alt0.csv:2" "t = 0, column rho" "R8" \
    -- "$F" verify "trajectories/$t" --vectors "$V" --trace "$tmp/alt0.csv"
# R at t = 12: the loads
awk -F, 'BEGIN{OFS=","} NR==14{$4="0.0123"} {print}' "$V/trajectories/$t.csv" >"$tmp/altR.csv"
expect_fail "altered trace: R at t = 12" "t = 12, column R" "R10" \
    -- "$F" verify "trajectories/$t" --vectors "$V" --trace "$tmp/altR.csv"
# a trace that stops early
head -n 20 "$V/trajectories/$t.csv" >"$tmp/short.csv"
expect_fail "truncated trace" "short.csv:21" "t = 19" "the trace ends here" \
    -- "$F" verify "trajectories/$t" --vectors "$V" --trace "$tmp/short.csv"
# same values, other spelling: a format failure only
awk -F, 'BEGIN{OFS=","} NR==3 && $2 ~ /^0\./ {$2=$2 "0"} {print}' "$V/trajectories/$t.csv" >"$tmp/fmt.csv"
if cmp -s "$tmp/fmt.csv" "$V/trajectories/$t.csv"; then fail "format case not built"; else
    expect_fail "format-only difference" "format only" "%.17g" \
        -- "$F" verify "trajectories/$t" --vectors "$V" --trace "$tmp/fmt.csv"
fi
# the final map: the first grain of row y = 3 (line 3 + H - 3 = 10 for H = 10)
# taken away (removing a grain keeps R3)
x=$(awk 'NR==10{ for (i = 1; i <= length($0); i++) { c = substr($0, i, 1); if (c == "/" || c == "\\") { print i - 1; exit } } }' "$V/trajectories/$t.map")
awk -v x="$x" 'NR==10{ $0 = substr($0, 1, x) "." substr($0, x + 2) } {print}' "$V/trajectories/$t.map" >"$tmp/alt.map"
expect_fail "altered map: the grain at ($x, 3) removed" "FAIL map" "alt.map:10" \
    "site (x = $x, y = 3), column $((x + 1))" "actual:   '.'" "final configuration" \
    -- "$F" verify "trajectories/$t" --vectors "$V" --map "$tmp/alt.map"
printf 'frictris-map 1\nwidth 10\nheight 9\n' >"$tmp/box.map"
expect_fail "map of another box" "the map does not read" \
    -- "$F" verify "trajectories/$t" --vectors "$V" --map "$tmp/box.map"
# a loads dump: one grain's load altered
c=worked-example.wc3-q0.5
awk 'NR==9{$4="0x1.3p+1"} {print}' "$V/loads/$c.loads" >"$tmp/alt.loads"
expect_fail "altered loads: one grain" "FAIL loads" "alt.loads:9" "the grain at (x = 3, y = 1), B" \
    "actual:   0x1.3p+1" "R10" -- "$F" verify "loads/$c" --vectors "$V" --loads "$tmp/alt.loads"
awk 'NR==2{$2="0x1.7p+2"} {print}' "$V/loads/$c.loads" >"$tmp/altF.loads"
expect_fail "altered loads: F" "altF.loads:2" "first divergence at F" "floor" \
    -- "$F" verify "loads/$c" --vectors "$V" --loads "$tmp/altF.loads"
# a draw log: one raw value altered
d=tiny-tap
awk 'NR==10{$3="123"} {print}' "$V/trajectories/$d.draws" >"$tmp/alt.draws"
expect_fail "altered draw log" "FAIL draws" "alt.draws:10" "$(sed -n 10p "$V/trajectories/$d.draws")" \
    -- "$F" verify "trajectories/$d" --vectors "$V" --draws "$tmp/alt.draws"

# --- usage ----------------------------------------------------------------
"$F" verify trajectories/no-such --vectors "$V" --trace "$tmp/alt.csv" >/dev/null 2>&1
[ $? -eq 2 ] && ok "unknown vector: exit 2" || fail "unknown vector"
"$F" verify trajectories/$t --vectors "$V" >/dev/null 2>&1
[ $? -eq 2 ] && ok "nothing to compare: exit 2" || fail "nothing to compare"
"$F" verify trajectories/$t --vectors "$V" --trace "$tmp/none.csv" >/dev/null 2>&1
[ $? -eq 2 ] && ok "missing file: exit 2" || fail "missing file"
"$F" verify loads/$c --vectors "$V" --trace "$tmp/alt.csv" >/dev/null 2>&1
[ $? -eq 2 ] && ok "wrong kind of file for the vector: exit 2" || fail "wrong kind"

# --- where the vectors are found ------------------------------------------
# without --vectors: $FRICTRIS_VECTORS, else beside the program
# (BINDIR/../share/frictris/vectors, which the build tree mirrors)
out=$(env -u FRICTRIS_VECTORS "$F" verify trajectories/$t --trace "$tmp/short.csv" 2>&1)
[ $? -eq 1 ] && echo "$out" | grep -q "FAIL trace" && ok "vectors found beside the program" ||
    fail "vectors beside the program: $out"
mkdir -p "$tmp/empty"
err=$(FRICTRIS_VECTORS="$tmp/empty" "$F" verify trajectories/$t --trace "$tmp/short.csv" 2>&1 >/dev/null)
[ $? -eq 2 ] && [ "$err" = "frictris: error: no vector 'trajectories/$t' in $tmp/empty (see $tmp/empty/index.json) (see frictris --help)" ] &&
    ok "FRICTRIS_VECTORS names the folder" || fail "FRICTRIS_VECTORS: $err"
out=$(FRICTRIS_VECTORS="$tmp/empty" "$F" verify trajectories/$t --vectors "$V" --trace "$tmp/short.csv" 2>&1)
[ $? -eq 1 ] && ok "--vectors wins over FRICTRIS_VECTORS" || fail "--vectors over the environment: $out"

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
