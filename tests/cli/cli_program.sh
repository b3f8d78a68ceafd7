#!/bin/sh
# shellcheck disable=SC2086 # $SMALL is word-split on purpose
# cli_program.sh FRICTRIS DATA_DIR - program-level checks of the real
# frictris binary: exit statuses (spec/FORMATS.md section 6), output files
# written through a temporary and renamed, the trace (FORMATS 3) and
# --final-map read back by `frictris check` (FORMATS 2, 5).
#
# Prints "ok: ..." or "FAIL: ..." for every check and exits 1 if any failed.
set -u

if [ $# -ne 2 ]; then
    echo "usage: $0 FRICTRIS DATA_DIR" >&2
    exit 2
fi
F=$1
DATA=$2
if [ ! -x "$F" ] || [ ! -d "$DATA" ]; then
    echo "FAIL: $F is not an executable or $DATA not a directory" >&2
    exit 1
fi
# absolute paths: some checks run from another directory, and the scene
# printed by `frictris scene` keeps a --set map path as given
case $F in /*) ;; */*) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
DATA=$(cd "$DATA" && pwd)

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-program.XXXXXX") || exit 1
# shellcheck disable=SC2317 # called by the trap
cleanup() {
    chmod -R u+rwx "$tmp" 2>/dev/null
    rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' HUP INT TERM

fails=0
ok() { echo "ok: $*"; }
fail() {
    echo "FAIL: $*"
    fails=$((fails + 1))
}
# expect_status WANT GOT WHAT
expect_status() {
    if [ "$2" -eq "$1" ]; then ok "$3 (exit $2)"; else fail "$3: exit $2, expected $1"; fi
}

# used unquoted, to be split into words
SMALL="--set width=20 --set height=20 --set w_c=8 --set seed=7 --set taps=50"

# --- FORMATS 3: the issue's example run: header + t = 0..50 -------------
"$F" run $SMALL >"$tmp/run.csv" 2>"$tmp/run.err"
expect_status 0 $? "run width=20 height=20 w_c=8 seed=7 taps=50"
lines=$(wc -l <"$tmp/run.csv" | tr -d ' ')
if [ "$lines" = 52 ]; then ok "run prints 52 lines"; else fail "run printed $lines lines, expected 52"; fi
if [ "$(head -n 1 "$tmp/run.csv")" = "t,rho,mu,R,phi,N" ]; then
    ok "trace header"
else
    fail "trace header is '$(head -n 1 "$tmp/run.csv")'"
fi
if tail -n 1 "$tmp/run.csv" | grep -q '^50,'; then ok "last line is t = 50"; else fail "last line: $(tail -n 1 "$tmp/run.csv")"; fi
if grep -q ' ' "$tmp/run.csv"; then fail "trace contains spaces"; else ok "trace has no spaces"; fi
if [ -s "$tmp/run.err" ]; then fail "run wrote to stderr: $(cat "$tmp/run.err")"; else ok "run is silent on stderr"; fi

# the same run again gives the same trace (fixed seed)
"$F" run $SMALL >"$tmp/run2.csv" 2>/dev/null
if cmp -s "$tmp/run.csv" "$tmp/run2.csv"; then ok "run is reproducible"; else fail "two runs differ"; fi

# --- FORMATS 1/6: seed 0 is refused ------------------------------------
"$F" run --set width=20 --set height=20 --set w_c=8 --set seed=0 --set taps=50 \
    >"$tmp/seed0.out" 2>"$tmp/seed0.err"
expect_status 2 $? "run --set seed=0"
if grep -q seed "$tmp/seed0.err"; then ok "seed=0 message mentions seed"; else fail "seed=0 stderr: $(cat "$tmp/seed0.err")"; fi
if [ -s "$tmp/seed0.out" ]; then fail "seed=0 wrote to stdout"; else ok "seed=0 wrote nothing to stdout"; fi

# --- FORMATS 0: a bad scene file names FILE:LINE:COLUMN -----------------
printf 'width = 20\nseed = 0\n' >"$tmp/bad.scene"
"$F" run "$tmp/bad.scene" >/dev/null 2>"$tmp/bad.err"
expect_status 2 $? "run of a scene with seed = 0"
if grep -q "bad.scene:2:8: error: seed = 0" "$tmp/bad.err"; then
    ok "scene error names file:line:column"
else
    fail "scene error message: $(cat "$tmp/bad.err")"
fi

# --- FORMATS 6: exit 1 for an output device that fails ------------------
if [ -w /dev/full ]; then
    "$F" run $SMALL --trace /dev/full >/dev/null 2>&1
    expect_status 1 $? "run --trace /dev/full"
    "$F" run $SMALL >/dev/full 2>/dev/null
    expect_status 1 $? "run with stdout on /dev/full"
    "$F" --help >/dev/full 2>/dev/null
    expect_status 1 $? "--help with stdout on /dev/full"
    "$F" check "$DATA/worked-example.map" >/dev/full 2>/dev/null
    expect_status 1 $? "check with stdout on /dev/full"
else
    echo "skip: no writable /dev/full"
fi

# --- FORMATS 6: exit 2 for bad paths ------------------------------------
"$F" run $SMALL --trace "$tmp/missing/dir/t.csv" >/dev/null 2>&1
expect_status 2 $? "run --trace in a missing directory"
"$F" run $SMALL --final-map "$tmp/missing/f.map" >/dev/null 2>&1
expect_status 2 $? "run --final-map in a missing directory"
"$F" run "$tmp" >/dev/null 2>&1
expect_status 2 $? "run with a directory as scene"
"$F" run "$tmp/no-such.scene" >/dev/null 2>&1
expect_status 2 $? "run with a missing scene"
"$F" check "$tmp" >/dev/null 2>&1
expect_status 2 $? "check with a directory as map"
"$F" run $SMALL --trace "$tmp" >/dev/null 2>&1
expect_status 2 $? "run --trace naming a directory"

printf 'width = 20\n' >"$tmp/unreadable.scene"
chmod 000 "$tmp/unreadable.scene"
if [ "$(id -u)" -eq 0 ]; then
    echo "skip: unreadable scene (running as root, chmod 000 does not stop reading)"
else
    "$F" run "$tmp/unreadable.scene" >/dev/null 2>&1
    expect_status 2 $? "run with an unreadable scene"
fi
rm -f "$tmp/unreadable.scene"

# --- FORMATS 6: a failed run leaves an existing trace untouched ---------
out="$tmp/out"
mkdir "$out"
"$F" run $SMALL --trace "$out/keep.csv" 2>/dev/null
expect_status 0 $? "run --trace FILE"
if cmp -s "$out/keep.csv" "$tmp/run.csv"; then ok "--trace FILE equals the stdout trace"; else fail "--trace FILE differs from stdout"; fi
cp "$out/keep.csv" "$tmp/keep.ref"

"$F" run $SMALL --trace "$out/keep.csv" --set seed=0 >/dev/null 2>&1
expect_status 2 $? "failed run (bad --set after an existing output)"
if cmp -s "$out/keep.csv" "$tmp/keep.ref"; then ok "trace untouched after bad --set"; else fail "trace changed after bad --set"; fi

"$F" run $SMALL --trace "$out/keep.csv" --final-map "$tmp/missing/f.map" >/dev/null 2>&1
expect_status 2 $? "failed run (--final-map in a missing directory)"
if cmp -s "$out/keep.csv" "$tmp/keep.ref"; then ok "trace untouched after a bad --final-map path"; else fail "trace changed after a bad --final-map path"; fi

if [ -w /dev/full ]; then
    # a different scene, so that a replaced trace would differ
    "$F" run --set seed=8 --set taps=3 --set width=6 --set height=6 \
        --trace "$out/keep.csv" --final-map /dev/full >/dev/null 2>&1
    expect_status 1 $? "failed run (--final-map /dev/full)"
    if cmp -s "$out/keep.csv" "$tmp/keep.ref"; then ok "trace untouched after --final-map /dev/full"; else fail "trace replaced although --final-map failed"; fi
    "$F" run --set seed=8 --set taps=3 --set width=6 --set height=6 \
        --trace "$out/keep.csv" --final-loads /dev/full >/dev/null 2>&1
    expect_status 1 $? "failed run (--final-loads /dev/full)"
    if cmp -s "$out/keep.csv" "$tmp/keep.ref"; then ok "trace untouched after --final-loads /dev/full"; else fail "trace replaced although --final-loads failed"; fi
fi

stray=$(find "$tmp" -name '*.tmp.*' | head -n 5)
if [ -z "$stray" ]; then ok "no temporary files left"; else fail "temporary files left: $stray"; fi

# --- FORMATS 2/5: --final-map reads back with check ---------------------
"$F" run $SMALL --trace "$out/t.csv" --final-map "$out/final.map" --final-loads "$out/final.loads" 2>/dev/null
expect_status 0 $? "run --final-map --final-loads"
"$F" check "$out/final.map" >"$tmp/check.out" 2>"$tmp/check.err"
expect_status 0 $? "check of the final map"
if grep -qx 'width 20' "$tmp/check.out" && grep -qx 'height 20' "$tmp/check.out" &&
    grep -qx 'relaxed yes' "$tmp/check.out"; then
    ok "final map: 20 x 20, relaxed"
else
    fail "check output: $(cat "$tmp/check.out" "$tmp/check.err")"
fi
n_trace=$(tail -n 1 "$out/t.csv" | awk -F, '{ print $6 }')
n_check=$(awk '$1 == "N" { print $2 }' "$tmp/check.out")
if [ -n "$n_trace" ] && [ "$n_trace" = "$n_check" ]; then ok "final map has the trace's N ($n_check)"; else fail "N: trace '$n_trace', check '$n_check'"; fi
"$F" loads "$out/final.map" --set w_c=8 >"$tmp/loads.out" 2>/dev/null
expect_status 0 $? "loads of the final map"
if cmp -s "$tmp/loads.out" "$out/final.loads"; then ok "--final-loads equals loads of the final map (w_c = 8)"; else fail "--final-loads differs from loads --set w_c=8"; fi
if tail -n +4 "$out/final.map" | grep -q ' $'; then fail "final map has trailing spaces"; else ok "final map has no trailing spaces"; fi

# --- FORMATS 6: a new output file gets the umask's mode -----------------
(umask 022 && "$F" run --set taps=1 --set width=4 --set height=4 --trace "$out/mode.csv" 2>/dev/null)
# shellcheck disable=SC2012 # a fixed name; ls -l is the portable way to a mode
mode=$(ls -l "$out/mode.csv" | cut -c1-10)
if [ "$mode" = "-rw-r--r--" ]; then ok "new trace file mode $mode"; else fail "new trace file mode $mode, expected -rw-r--r--"; fi

# --- outputs that are not regular files are written in place ------------
lines=$("$F" run --set taps=3 --set width=4 --set height=4 --trace /dev/stdout 2>/dev/null | wc -l | tr -d ' ')
if [ "$lines" = 5 ]; then ok "--trace /dev/stdout through a pipe"; else fail "--trace /dev/stdout gave $lines lines"; fi

# --- FORMATS 1: scene prints a scene that runs --------------------------
"$F" scene --set init=map:"$DATA/worked-example.map" --set taps=2 >"$tmp/printed.scene" 2>/dev/null
expect_status 0 $? "scene with init = map"
"$F" run "$tmp/printed.scene" >"$tmp/printed.csv" 2>/dev/null
expect_status 0 $? "run of the printed scene"
lines=$(wc -l <"$tmp/printed.csv" | tr -d ' ')
if [ "$lines" = 4 ]; then ok "printed scene runs 2 taps (4 lines)"; else fail "printed scene gave $lines lines"; fi

# init = map:PATH relative to the scene file's directory
mkdir "$tmp/sub"
cp "$DATA/worked-example.map" "$tmp/sub/m.map"
printf 'init = map:m.map\ntaps = 2\n' >"$tmp/sub/a.scene"
(cd "$tmp" && "$F" run sub/a.scene >/dev/null 2>&1)
expect_status 0 $? "init = map:m.map beside the scene, run from elsewhere"
printf 'init = map:m.map\nwidth = 4\n' >"$tmp/sub/b.scene"
"$F" run "$tmp/sub/b.scene" >/dev/null 2>&1
expect_status 2 $? "scene width disagreeing with the map"

# `frictris scene` makes the map path absolute: its output runs from anywhere
(cd "$tmp/sub" && "$F" scene a.scene >"$tmp/printed.scene" 2>/dev/null)
expect_status 0 $? "scene of a scene with a relative map path"
if grep -qx "init = map:$(cd "$tmp/sub" && pwd -P)/m.map" "$tmp/printed.scene"; then
    ok "scene prints the map path made absolute"
else
    fail "scene printed: $(grep '^init' "$tmp/printed.scene")"
fi
(cd / && "$F" run "$tmp/printed.scene" >/dev/null 2>&1)
expect_status 0 $? "the printed scene runs from another directory"

# an output path that is a symbolic link: the file it points to is replaced,
# the link stays a link
echo old >"$tmp/real.csv"
ln -s real.csv "$tmp/link.csv"
"$F" run $SMALL --trace "$tmp/link.csv" >/dev/null 2>&1
expect_status 0 $? "run --trace through a symbolic link"
if [ -L "$tmp/link.csv" ] && cmp -s "$tmp/real.csv" "$tmp/run.csv"; then
    ok "the link's target holds the trace, the link is kept"
else
    fail "symbolic link output: link kept? $([ -L "$tmp/link.csv" ] && echo yes || echo no)"
fi

# a run killed mid-way (SIGTERM, SIGINT) leaves no temporary behind and
# does not touch the trace it was replacing
for sig in TERM INT; do
    echo keep >"$tmp/killed.csv"
    "$F" run --set width=200 --set height=200 --set taps=100000 --trace "$tmp/killed.csv" \
        --final-map "$tmp/killed.map" 2>/dev/null &
    pid=$!
    sleep 1
    kill -s "$sig" "$pid"
    wait "$pid" 2>/dev/null
    left=$(find "$tmp" -name 'killed.*.tmp.*' | wc -l | tr -d ' ')
    if [ "$left" = 0 ] && [ "$(cat "$tmp/killed.csv")" = keep ] && [ ! -e "$tmp/killed.map" ]; then
        ok "SIG$sig mid-run: no temporary left, the old trace untouched"
    else
        fail "SIG$sig mid-run: $left temporaries left, trace '$(head -c 20 "$tmp/killed.csv")'"
    fi
done

# --- help and version ---------------------------------------------------
"$F" --help >"$tmp/help.out" 2>&1
expect_status 0 $? "--help"
if grep -q '^usage: frictris' "$tmp/help.out"; then ok "--help prints the usage"; else fail "--help output: $(head -n 2 "$tmp/help.out")"; fi
"$F" --version >/dev/null 2>&1
expect_status 0 $? "--version"
"$F" >/dev/null 2>&1
expect_status 2 $? "no command"
"$F" frobnicate >/dev/null 2>&1
expect_status 2 $? "unknown command"
"$F" run --frob >/dev/null 2>&1
expect_status 2 $? "unknown option"

if [ "$fails" -ne 0 ]; then
    echo "$fails check(s) failed"
    exit 1
fi
echo "all checks passed"
exit 0
