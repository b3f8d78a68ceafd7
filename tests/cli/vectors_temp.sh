#!/bin/sh
# vectors_temp.sh FRICTRIS VECTORS - `frictris vectors DIR` builds DIR aside
# in a marked temporary folder, as merge and fit do (FORMATS.md sections 6
# and 8): one that a killed vectors left (kill -9) is removed by the next
# run, and a full disk is reported at the vector's own file with its reason
# (it named the temporary, "writing loads.json failed"), leaving nothing.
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

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-vectors-temp.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM
cd "$tmp" || exit 1

fails=0
ok() { echo "ok: $*"; }
fail() {
    echo "FAIL: $*"
    fails=$((fails + 1))
}
same_as_spec() { diff -r -x SHA256SUMS -x README.md "$V" "$1" >/dev/null; }

# --- a vectors killed by SIGKILL once its temporary exists, three times
for k in 1 2 3; do
    "$F" vectors out &
    pid=$!
    n=0
    while ! ls -d out.tmp.* >/dev/null 2>&1 && [ $n -lt 200000 ]; do n=$((n + 1)); done
    kill -KILL $pid 2>/dev/null
    wait $pid 2>/dev/null
done
left=$(ls -d out.tmp.* 2>/dev/null | wc -l | tr -d ' ')
if [ "$left" -ge 1 ]; then
    ok "a vectors killed by SIGKILL leaves its temporary folder ($left)"
else
    ok "(the runs ended before their kill: nothing to remove)"
fi
"$F" vectors out 2>err
st=$?
if [ $st -eq 0 ] && [ ! -s err ] && [ -z "$(ls -d out.tmp.* 2>/dev/null)" ] && same_as_spec out; then
    ok "the next vectors removes the temporaries the killed ones left, and writes the vectors"
else
    fail "after kill -9: exit $st, $(cat err), left: $(ls -d out.tmp.* 2>/dev/null)"
fi
# a live process's temporary folder, and a folder of that name without
# the marker that holds a user's file, are not removed
sleep 30 &
live=$!
mkdir "out.tmp.$live@00000000.aaaaaa" "out.tmp.999999999@ffffffff.bbbbbb"
"$F" vectors out 2>err
if [ $? -eq 0 ] && [ -d "out.tmp.$live@00000000.aaaaaa" ] && [ -d "out.tmp.999999999@ffffffff.bbbbbb" ]; then
    ok "a live process's, or another host's, temporary folder is left alone"
else
    fail "another's temporary folder was removed: $(cat err)"
fi
kill $live 2>/dev/null
wait $live 2>/dev/null

# --- a full disk: a 200 KiB tmpfs in a mount namespace of its own
mkdir small
if unshare -m sh -c 'mount -t tmpfs -o size=200k tmpfs small && ! [ -e small/x ]' 2>/dev/null; then
    unshare -m sh -c "mount -t tmpfs -o size=200k tmpfs small && cd small && \"\$0\" vectors v >../full.out 2>../full.err; echo \$? >../full.st; ls -A >../full.ls" "$F"
    st=$(cat full.st)
    line=$(cat full.err)
    if [ "$st" -eq 1 ] && [ "$(wc -l <full.err | tr -d ' ')" -eq 1 ] && [ ! -s full.out ] &&
        [ ! -s full.ls ] && case $line in
        "frictris: v/"*": error: write failed: No space left on device") true ;;
        *) false ;;
        esac && case $line in *.tmp.*) false ;; *) true ;; esac; then
        ok "a full disk: '$line', exit 1, nothing left"
    else
        fail "a full disk: exit $st, stderr '$line', left: $(cat full.ls)"
    fi
else
    echo "skip: a full disk (no mount namespace with a tmpfs here)"
fi

[ "$fails" -eq 0 ] || exit 1
exit 0
