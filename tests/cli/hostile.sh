#!/bin/sh
# hostile.sh FRICTRIS - the program against a careless or malicious user
# (issue 10), for what the bad-input catalogue cannot set up: symbolic
# links followed or refused (FORMATS 6, "links"), the temporaries of a
# killed run removed by the next one, scenes in folders whose names the
# line syntax gives a meaning read back (FORMATS 0, "Quoted paths"),
# --progress for logs, the advice of render for a map too tall to draw,
# and inputs read with bounded memory (/dev/zero).
#
# Prints "ok: ..." or "FAIL: ..." for every check and exits 1 if any failed.
set -u

if [ $# -ne 1 ] || [ ! -x "$1" ]; then
    echo "usage: $0 FRICTRIS" >&2
    exit 2
fi
F=$1
case $F in /*) ;; */*) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-hostile.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM
cd "$tmp" || exit 1

fails=0
ok() { echo "ok: $*"; }
fail() {
    echo "FAIL: $*"
    fails=$((fails + 1))
}
SMALL="--set width=6 --set height=6 --set taps=3"

# --- links (FORMATS 6): written through when the target's folder exists ---
# shellcheck disable=SC2086
"$F" run $SMALL >want.csv 2>/dev/null
mkdir sub
ln -s sub/new.csv link.csv
ln -s link.csv chain.csv
# shellcheck disable=SC2086
"$F" run $SMALL --trace chain.csv 2>err.txt
st=$?
if [ $st = 0 ] && [ -L link.csv ] && [ -L chain.csv ] && [ -f sub/new.csv ] && [ ! -L sub/new.csv ] &&
    cmp -s sub/new.csv want.csv && [ ! -s err.txt ]; then
    ok "a chain of links to a new file in an existing folder: the target written, the links kept"
else
    fail "links: status $st, $(ls -l . sub | tr '\n' ' ') $(cat err.txt)"
fi
# shellcheck disable=SC2086
"$F" run $SMALL --set seed=2 --trace link.csv 2>/dev/null
if [ -L link.csv ] && ! cmp -s sub/new.csv want.csv; then
    ok "a link to an existing file: the file it points to replaced"
else
    fail "a link to an existing file was not written through"
fi
# ... and refused, creating nothing, when the target's folder is missing
ln -s nowhere/deeper/x.csv dangling.csv
# shellcheck disable=SC2086
out=$("$F" run $SMALL --trace dangling.csv 2>&1)
st=$?
if [ $st = 2 ] && [ ! -e nowhere ] && [ -L dangling.csv ] &&
    [ "$out" = "frictris: dangling.csv: error: a symbolic link to nowhere/deeper/x.csv, whose folder nowhere/deeper does not exist" ]; then
    ok "a dangling link into a missing folder: refused, nothing created (bug 2)"
else
    fail "dangling link: status $st, '$out', $(ls)"
fi

# --- folders follow the same rule (vectors, paper) -----------------------------
ln -s made-here vlink
ln -s no/such/place vbad
"$F" vectors vlink >/dev/null 2>err.txt
st=$?
out=$("$F" vectors vbad 2>&1)
st2=$?
if [ $st = 0 ] && [ -L vlink ] && [ -f made-here/rng.json ] && [ ! -s err.txt ] && [ $st2 = 2 ] &&
    [ ! -e no ] && [ "$out" = "frictris: vbad: error: a symbolic link to no/such/place, whose folder no/such does not exist" ]; then
    ok "an output folder through a link: made where it points, or refused as files are"
else
    fail "folder links: $st $(cat err.txt) / $st2 $out"
fi

# --- descriptors: written where they stand, never replaced -------------------
echo old >appended.txt
# shellcheck disable=SC2086
"$F" run $SMALL --trace /dev/stdout >>appended.txt 2>err.txt
{ echo header; "$F" run $SMALL --trace /dev/stdout 2>>err.txt; echo footer; } >framed.txt
if [ "$(head -n 1 appended.txt)" = old ] && [ "$(tail -n +2 appended.txt)" = "$(cat want.csv)" ] &&
    [ "$(head -n 1 framed.txt)" = header ] && [ "$(tail -n 1 framed.txt)" = footer ] && [ ! -s err.txt ]; then
    ok "--trace /dev/stdout appends to the caller's file instead of replacing it"
else
    fail "/dev/stdout: $(head -c 200 appended.txt) / $(cat err.txt)"
fi

# --- an output name too long for the temporary's suffix (230 to 255 bytes) ---
long=$(printf '%0250d' 0).csv
# shellcheck disable=SC2086
"$F" run $SMALL --trace "$long" 2>err.txt
if cmp -s "$long" want.csv && [ ! -s err.txt ] && [ "$(find . -name '*.tmp.*' | wc -l | tr -d ' ')" = 0 ]; then
    ok "a 254-byte output name is written (through .frictris.tmp.*)"
else
    fail "254-byte name: $(cat err.txt)"
fi
rm -f "$long"

# --- an ignored SIGPIPE: a closed pipe is a write error, exit 1 -----------------
st=$( (trap '' PIPE && { "$F" run --set width=100 --set height=100 --set taps=2000 2>err.txt; echo $? >pipe.st; } | head -n 1 >/dev/null) ; cat pipe.st)
if [ "$st" = 1 ] && [ "$(wc -l <err.txt)" = 1 ] && grep -q 'standard output: error: write failed: Broken pipe' err.txt; then
    ok "SIGPIPE ignored by the caller: exit 1 and one message"
else
    fail "ignored SIGPIPE: status $st, $(cat err.txt)"
fi

# --- temporaries of a killed run (NAME.tmp.PID@HOST.XXXXXX) -------------------
"$F" run --set width=300 --set height=300 --set taps=1000000 --trace killed.csv 2>/dev/null &
pid=$!
n=0
while [ "$(find . -name 'killed.csv.tmp.*' | wc -l)" = 0 ] && [ $n -lt 100 ]; do
    sleep 0.05
    n=$((n + 1))
done
kill -9 "$pid"
wait "$pid" 2>/dev/null
left=$(find . -name "killed.csv.tmp.$pid@*" | wc -l | tr -d ' ')
if [ "$left" = 1 ]; then ok "SIGKILL leaves its temporary, named by pid and host"; else fail "SIGKILL left $left temporaries: $(ls)"; fi
# a live process's and another host's temporaries are not touched (the
# host is a hash of its name: take this host's from the dead run's)
dead=$(find . -name "killed.csv.tmp.$pid@*" | head -n 1)
host=${dead#*@}
host=${host%.*}
touch "killed.csv.tmp.$$@$host.abcdef" killed.csv.tmp.1@0badbeef.abcdef
# shellcheck disable=SC2086
"$F" run $SMALL --trace killed.csv 2>/dev/null
if [ ! -e "$(find . -name "killed.csv.tmp.$pid@*" | head -n 1)" ] &&
    [ "$(find . -name 'killed.csv.tmp.*' | wc -l | tr -d ' ')" = 2 ] && cmp -s killed.csv want.csv; then
    ok "the next run of that output removes the dead run's temporary, and only it"
else
    fail "temporaries after the next run: $(ls)"
fi

# --- a scene in folders whose names the line syntax reads: read back ----------
for d in 'a #b' 'trailing ' 'q"uote' 'back\slash' "$(printf 'caf\303\251')" '"start'; do
    mkdir -p "$d"
    # shellcheck disable=SC2086
    "$F" run $SMALL --set taps=0 --final-map "$d/m.map" >/dev/null 2>&1
    printf 'init = map:m.map\ntaps = 2\n' >"$d/s.scene"
    "$F" scene "$d/s.scene" >printed.scene 2>err.txt
    "$F" scene printed.scene >again.scene 2>>err.txt
    "$F" run "$d/s.scene" >direct.csv 2>>err.txt
    "$F" run printed.scene >printed.csv 2>>err.txt
    if cmp -s printed.scene again.scene && cmp -s direct.csv printed.csv && [ ! -s err.txt ]; then
        ok "scene in folder '$d' prints a scene that reads back and runs the same (bug 11)"
    else
        fail "scene in folder '$d': $(cat err.txt) / $(grep init printed.scene)"
    fi
done

# --- --progress: lines for logs, the trace unchanged --------------------------
# shellcheck disable=SC2086
"$F" run $SMALL --progress >progress.csv 2>progress.txt
if cmp -s progress.csv want.csv && grep -q '^frictris: rain: 6 x 6 box, about [0-9]* grains' progress.txt &&
    grep -q '^frictris: initial packing done in [0-9.]* s: [0-9]* grains$' progress.txt &&
    grep -q '^frictris: 3 taps done in [0-9.]* s$' progress.txt && [ "$(wc -l <progress.txt)" = 3 ]; then
    ok "--progress writes the rain's estimate, the packing and the end to stderr"
else
    fail "--progress: $(cat progress.txt)"
fi

# --- render: a map too tall to draw at any cell --------------------------------
"$F" run --set width=2 --set height=1048576 --set init=ground --set taps=0 --final-map tall.map \
    --trace /dev/null 2>/dev/null
out=$("$F" render tall.map --png tall.png --cell 3 2>&1)
st=$?
case $out in
*"the map is too large to draw whole, even at --cell 1") good=1 ;;
*) good=0 ;;
esac
if [ $st = 2 ] && [ $good = 1 ] && [ ! -e tall.png ]; then
    ok "render of a map too tall at every cell says so, not 'a smaller --cell'"
else
    fail "render tall: $st '$out'"
fi

# --- inputs read with bounded memory -------------------------------------------
# (a sanitizer build reserves terabytes of shadow memory: no ulimit -v there)
if ! (ulimit -v 400000 && "$F" version >/dev/null 2>&1); then
    echo "skip: bounded memory (ulimit -v unavailable, or a sanitizer build)"
    set --
else
    set -- x
fi
if [ $# = 1 ]; then
    # issue 10, bug 8: an index of 50 MB of blank lines under a memory limit
    # was exit 1 with no message; now one line, whatever the cause named
    printf 'width = 4\nheight = 4\ntaps = 1\nw_c = 2 4\n' >blank.sweep
    "$F" sweep blank.sweep >/dev/null 2>&1
    head -c 50000000 /dev/zero | tr '\0' '\n' >>blank.sweep.out/index.csv
    out=$(ulimit -v 300000 && timeout 20 "$F" fit --sweep blank.sweep.out 2>&1 >/dev/null)
    st=$?
    if { [ $st = 1 ] || [ $st = 2 ]; } && [ "$(printf '%s\n' "$out" | wc -l)" = 1 ] &&
        [ -n "$out" ] && [ ! -e blank.sweep.out/analysis ]; then
        ok "fit --sweep of an index with 50 MB of blank lines: one message ($out)"
    else
        fail "blank index: status $st, '$out'"
    fi
fi
[ $# = 1 ] && for cmd in "fit /dev/zero" "run /dev/zero" "check /dev/zero" "fit --sweep /dev/zero"; do
    # shellcheck disable=SC2086
    out=$(ulimit -v 400000 && timeout 20 "$F" $cmd 2>&1 >/dev/null)
    st=$?
    if [ $st = 2 ] && [ "$(printf '%s\n' "$out" | wc -l)" = 1 ]; then
        ok "$cmd: refused in bounded memory: $out"
    else
        fail "$cmd: status $st, '$out'"
    fi
done

if [ "$fails" -ne 0 ]; then
    echo "$fails check(s) failed"
    exit 1
fi
echo "all checks passed"
exit 0
