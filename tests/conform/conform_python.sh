#!/bin/sh
# conform_python.sh FRICTRIS VECTORS [full | misreadings]
#
# frictris conform against the worked example of tests/conform/python/
# (a second implementation written from spec/ alone, Python 3, standard
# library only):
#   full         the vector stage (every trajectory with its draw log, every
#                loads case) and 200 random scenes: everything must pass;
#   misreadings  a copy of the example for each line of misreadings.txt,
#                with that misreading injected: conform must report it (exit
#                1) on the random stage alone, with a shrunk scene, and
#                either the first differing draw or, when the draw logs
#                agree (a misreading of the observables only), the trace's
#                first divergence.  Prints the size of each shrunk scene.
# Prints "ok: ..." or "FAIL: ..." for every check and exits 1 if any failed.
set -u

if [ $# -lt 2 ] || [ ! -x "$1" ] || [ ! -d "$2" ]; then
    echo "usage: $0 FRICTRIS VECTORS [full | misreadings [ID...]]" >&2
    exit 2
fi
F=$1
case $F in /*) ;; */*) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
V=$(cd "$2" && pwd)
mode=${3:-full}
[ $# -gt 3 ] && shift 3 || set --
here=$(cd "$(dirname "$0")" && pwd)
PY=$here/python/frictris.py
command -v python3 >/dev/null || { echo "python3 is needed"; exit 1; }
# The interpreter itself: a version manager's shim (pyenv) costs a second a
# start, and conform starts it once a scene.
PY3=$(python3 -c 'import sys; print(sys.executable)') || exit 1

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-conform-python.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM
cd "$tmp" || exit 1

fails=0
ok() { echo "ok: $*"; }
fail() {
    echo "FAIL: $*"
    fails=$((fails + 1))
}
run_tpl() { echo "$PY3 $1 run {scene} --trace {trace} --map {map} --draws {draws}"; }

if [ "$mode" = full ]; then
    start=$(date +%s)
    "$F" conform --vectors "$V" --run "$(run_tpl "$PY")" \
        --loads "$PY3 $PY loads {map} {w_c} {q} {loads}" --random 200 --seed 1 \
        --junit python.xml >python.out 2>&1
    st=$?
    if [ $st -eq 0 ] && grep -q "^conform: PASS" python.out; then
        ok "the Python example conforms: $(grep -E '^(vectors|random)' python.out | tr '\n' ' ')($(($(date +%s) - start)) s)"
    else
        fail "the Python example does not conform (exit status $st)"
        grep -v "^PASS" python.out | head -60
    fi
else
    # One misreading a line: id @@ rule @@ exact text @@ replacement (the
    # first occurrence; \n is a line break), as tests/mutations.sh reads.
    printf '%-22s %-8s %s\n' misreading runs "the shrunk scene (first seen -> shrunk)"
    while IFS= read -r line; do
        [ -n "$line" ] || continue
        case $line in \#*) continue ;; esac
        id=${line%% @@ *}; rest=${line#* @@ }
        rest=${rest#* @@ }
        text=${rest%% @@ *}; repl=${rest#* @@ }
        if [ $# -gt 0 ] && ! echo " $* " | grep -qF " $id "; then continue; fi
        cp "$PY" "$id.py"
        if ! t=$(printf '%b' "$text") r=$(printf '%b' "$repl") \
            perl -0pi -e 's/\Q$ENV{t}\E/$ENV{r}/ or die "no match\n"' "$id.py" 2>/dev/null; then
            fail "$id: the text to change is no longer in frictris.py"
            continue
        fi
        "$F" conform --no-vectors --random 100 --seed 1 --run "$(run_tpl "$tmp/$id.py")" \
            --keep "kept-$id" >"$id.out" 2>&1
        st=$?
        first=$(sed -n 's/^  the scene first seen: //p' "$id.out")
        shrunk=$(sed -n 's/^    # //p' "$id.out")
        runs=$(sed -n 's/^  shrunk in \([0-9]*\) runs.*/\1/p' "$id.out")
        if [ $st -ne 1 ] || [ -z "$shrunk" ] || ! ls -d "kept-$id"/random-* >/dev/null 2>&1; then
            fail "$id: not reported with a shrunk scene (exit status $st)"
            tail -20 "$id.out"
        elif grep -q "^  first differing draw: record" "$id.out"; then
            ok "$id: first differing draw: $(sed -n 's/^  first differing draw: \(record [0-9]*, [^:]*\):.*/\1/p' "$id.out")"
        elif grep -q "^PASS draws" "$id.out" && grep -q "^FAIL trace" "$id.out"; then
            ok "$id: the draw logs agree; $(sed -n 's/^FAIL trace \(.*\)/\1/p' "$id.out")"
        else
            fail "$id: neither a differing draw nor a trace divergence named"
            tail -20 "$id.out"
        fi
        printf '%-22s %-8s %s -> %s\n' "$id" "$runs" "$first" "$shrunk"
    done <"$here/python/misreadings.txt"
fi
[ $fails -eq 0 ] || { echo "$fails checks failed"; exit 1; }
echo "all checks passed"
