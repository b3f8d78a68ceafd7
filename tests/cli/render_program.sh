#!/bin/sh
# render_program.sh FRICTRIS DATA_DIR - program-level checks of
# `frictris render` (src/cli/cmd_render.c): a PNG for every view of the worked
# example, the same bytes from run to run, and the exit statuses and
# one-line messages of spec/FORMATS.md section 6 (2 for bad input or usage,
# 1 for an output that fails), with no temporary left behind.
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
case $F in /*) ;; */*) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
DATA=$(cd "$DATA" && pwd)
MAP=$DATA/worked-example.map
LC_ALL=C
export LC_ALL

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-render.XXXXXX") || exit 1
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
# one_line FILE WHAT: stderr is exactly one line starting with "frictris: "
one_line() {
    if [ "$(wc -l <"$1" | tr -d ' ')" = 1 ] && grep -q '^frictris: ' "$1"; then
        ok "$2: one message line"
    else
        fail "$2: stderr is '$(cat "$1")'"
    fi
}
# png_signature FILE: the 8 bytes 89 50 4e 47 0d 0a 1a 0a
png_signature() {
    [ "$(od -An -tx1 -N8 "$1" | tr -d ' \n')" = 89504e470d0a1a0a ]
}
# no_temporaries DIR WHAT
no_temporaries() {
    for t in "$1"/*.tmp.*; do
        if [ -e "$t" ]; then
            fail "$2: a temporary was left: $t"
            return
        fi
    done
    ok "$2: no temporary left"
}

# --- a PNG for every view; worked example: L = 3, H = 3, cell 8 -> 48 x 32
for view in grains frozen loads; do
    out=$tmp/$view.png
    "$F" render "$MAP" --png "$out" --view "$view" --set w_c=3 --set q=0.5 \
        >"$tmp/$view.out" 2>"$tmp/$view.err"
    expect_status 0 $? "render --view $view"
    if [ -s "$tmp/$view.out" ] || [ -s "$tmp/$view.err" ]; then
        fail "render --view $view printed something"
    else
        ok "render --view $view is silent"
    fi
    if [ -s "$out" ] && png_signature "$out"; then ok "$view.png has the PNG signature"; else fail "$view.png is not a PNG"; fi
    if command -v file >/dev/null 2>&1; then
        desc=$(file -b "$out")
        case $desc in
        "PNG image data, 48 x 32, 8-bit/color RGB, non-interlaced"*) ok "file: $desc" ;;
        *) fail "file says '$desc'" ;;
        esac
    fi
done
no_temporaries "$tmp" "three renders"

# --- the same bytes again, --opt=value spelling, --cell ----------------
"$F" render "$MAP" --png="$tmp/again.png" --view=grains --set w_c=3 2>/dev/null
expect_status 0 $? "render --png=FILE --view=grains"
if cmp -s "$tmp/grains.png" "$tmp/again.png"; then ok "two renders give the same bytes"; else fail "two renders differ"; fi
"$F" render "$MAP" --png "$tmp/default.png" 2>/dev/null
expect_status 0 $? "render with the defaults (grains view)"
if cmp -s "$tmp/grains.png" "$tmp/default.png"; then ok "grains view ignores w_c"; else fail "the grains view depends on w_c"; fi
if cmp -s "$tmp/grains.png" "$tmp/frozen.png"; then fail "frozen view equals grains view"; else ok "frozen view differs from grains view"; fi
"$F" render "$MAP" --png "$tmp/big.png" --cell 20 2>/dev/null
expect_status 0 $? "render --cell 20"
if command -v file >/dev/null 2>&1; then
    case $(file -b "$tmp/big.png") in
    "PNG image data, 120 x 80,"*) ok "--cell 20 gives 120 x 80" ;;
    *) fail "--cell 20: $(file -b "$tmp/big.png")" ;;
    esac
fi
"$F" render "$MAP" --png - >"$tmp/stdout.png" 2>/dev/null
expect_status 0 $? "render --png - (standard output)"
if cmp -s "$tmp/grains.png" "$tmp/stdout.png"; then ok "--png - writes the same PNG"; else fail "--png - differs"; fi

# an existing file is replaced and keeps its mode
cp "$tmp/frozen.png" "$tmp/replace.png"
chmod 640 "$tmp/replace.png"
"$F" render "$MAP" --png "$tmp/replace.png" 2>/dev/null
expect_status 0 $? "render over an existing file"
if cmp -s "$tmp/grains.png" "$tmp/replace.png"; then ok "existing file replaced"; else fail "existing file not replaced"; fi
mode=$(stat -c %a "$tmp/replace.png" 2>/dev/null || echo 640)
if [ "$mode" = 640 ]; then ok "replaced file keeps mode 640"; else fail "replaced file has mode $mode"; fi

# --- bad input: exit 2, one line, nothing written ----------------------
printf 'frictris-map 1\nwidth 3\nheight 3\n. / /\n . \\\n/ / x\n' >"$tmp/bad.map"
"$F" render "$tmp/bad.map" --png "$tmp/bad.png" 2>"$tmp/bad.err"
expect_status 2 $? "render of a bad map"
one_line "$tmp/bad.err" "bad map"
if grep -q "bad.map:6:5: error: " "$tmp/bad.err"; then ok "bad map: FILE:LINE:COL"; else fail "bad map message: $(cat "$tmp/bad.err")"; fi
if [ -e "$tmp/bad.png" ]; then fail "bad map: a PNG was written"; else ok "bad map: no PNG written"; fi

printf 'frictris-map 1\nwidth 3\nheight 3\n. / /\n . /\n/ / /\n' >"$tmp/r3.map"
"$F" render "$tmp/r3.map" --png "$tmp/r3.png" 2>"$tmp/r3.err"
expect_status 2 $? "render of a map that violates R3"
one_line "$tmp/r3.err" "R3 map"

"$F" render "$tmp/missing.map" --png "$tmp/m.png" 2>"$tmp/missing.err"
expect_status 2 $? "render of a missing map"
one_line "$tmp/missing.err" "missing map"

"$F" render "$MAP" --png "$tmp/no/such/dir/x.png" 2>"$tmp/nodir.err"
expect_status 2 $? "render --png into a missing directory"
one_line "$tmp/nodir.err" "missing directory"
if grep -q "does not exist" "$tmp/nodir.err"; then ok "missing directory named"; else fail "missing directory: $(cat "$tmp/nodir.err")"; fi

"$F" render "$MAP" --png "$tmp" 2>"$tmp/isdir.err"
expect_status 2 $? "render --png DIRECTORY"

for args in "--png $tmp/u.png --view pretty" "--png $tmp/u.png --cell 0" \
    "--png $tmp/u.png --cell 65" "--png $tmp/u.png --cell 8x" "--png $tmp/u.png --set seed=3" \
    "--png $tmp/u.png --set w_c=-1" "--png $tmp/u.png --set q=2" "--png $tmp/u.png --trace t" \
    "--png $tmp/u.png --w_c=3" "--view grains" "--png" "--png $tmp/u.png $MAP"; do
    # shellcheck disable=SC2086 # split on purpose
    "$F" render "$MAP" $args 2>"$tmp/usage.err"
    expect_status 2 $? "render MAP $args"
    one_line "$tmp/usage.err" "render MAP $args"
done
"$F" render --png "$tmp/u.png" 2>"$tmp/nomap.err"
expect_status 2 $? "render without a map"
"$F" render "$MAP" --png "" 2>"$tmp/empty.err"
expect_status 2 $? "render --png ''"
if [ -e "$tmp/u.png" ]; then fail "a refused render wrote u.png"; else ok "refused renders wrote nothing"; fi

# too large an image: a 1000 x 1000 box at --cell 64 is over 256 MiB
{
    printf 'frictris-map 1\nwidth 1000\nheight 1000\n'
    awk 'BEGIN { e = "."; for (i = 1; i < 1000; i++) e = e " ."; o = " " substr(e, 1, 1997);
                 for (y = 999; y >= 0; y--) print (y % 2 ? o : e) }'
} >"$tmp/huge.map"
"$F" render "$tmp/huge.map" --png "$tmp/huge.png" --cell 64 2>"$tmp/huge.err"
expect_status 2 $? "render of an image over the cap"
one_line "$tmp/huge.err" "image over the cap"
if [ -e "$tmp/huge.png" ]; then fail "over the cap: a PNG was written"; else ok "over the cap: nothing written"; fi

# --- an output that fails: exit 1 --------------------------------------
if [ -w /dev/full ]; then
    "$F" render "$MAP" --png /dev/full 2>"$tmp/full.err"
    expect_status 1 $? "render --png /dev/full"
    one_line "$tmp/full.err" "/dev/full"
    if grep -q "/dev/full: error: write failed: No space left on device" "$tmp/full.err"; then
        ok "/dev/full: write failed named"
    else
        fail "/dev/full message: $(cat "$tmp/full.err")"
    fi
else
    echo "skip: /dev/full not writable"
fi
no_temporaries "$tmp" "all runs"

if [ "$fails" -ne 0 ]; then
    echo "$fails check(s) failed"
    exit 1
fi
echo "all checks passed"
