#!/bin/sh
# help.sh FRICTRIS - the program's help: `frictris help` lists every command
# and every scene key of spec/FORMATS.md section 1 (the help's list comes
# from the library's key table: the spec's table, the library's and the
# help must agree); `frictris help COMMAND` and `frictris COMMAND --help`
# print that command's usage, the same bytes, with exit status 0; refusals
# exit 2 with the exact message on stderr and nothing on stdout.
set -u
F=$1
SPEC=$(dirname "$0")/../../spec/FORMATS.md
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-help.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

"$F" help >"$tmp/help" 2>"$tmp/err"
[ $? -eq 0 ] && [ ! -s "$tmp/err" ] && ok "help: exit 0, nothing on stderr" || fail "help"
"$F" --help | cmp -s - "$tmp/help" && ok "--help" || fail "--help differs"
"$F" -h | cmp -s "$tmp/help" - && ok "-h" || fail "-h differs"

# The scene keys: the help's list (after "scene keys (spec/FORMATS.md):",
# up to the blank line) against FORMATS.md section 1's table, in order.
help_keys=$(sed -n '/^scene keys (spec\/FORMATS.md):/,/^$/p' "$tmp/help" |
    sed 's/^scene keys (spec\/FORMATS.md)://' | tr -s ' \n' '  ' | sed 's/^ //; s/ $//')
spec_keys=$(sed -n '/^## 1\./,/^## 2\./p' "$SPEC" | sed -n 's/^| `\([a-z_]*\)` |.*/\1/p' |
    tr '\n' ' ' | sed 's/ $//')
[ -n "$spec_keys" ] || fail "no keys read from $SPEC"
[ "$help_keys" = "$spec_keys" ] && ok "help lists the spec's keys: $help_keys" ||
    fail "help's keys '$help_keys' != spec's '$spec_keys'"
for k in engine precision; do
    echo " $help_keys " | grep -q " $k " && ok "help lists $k" || fail "help omits $k"
done

# Every command the help lists has its own help, the same both ways.
cmds=$(sed -n 's/^  \([a-z][a-z]*\)\( .*\)*$/\1/p' "$tmp/help")
n=0
for c in $cmds; do
    "$F" help "$c" >"$tmp/a" 2>"$tmp/ea"
    sa=$?
    "$F" "$c" --help >"$tmp/b" 2>"$tmp/eb"
    sb=$?
    if [ $sa -ne 0 ] || [ $sb -ne 0 ] || [ -s "$tmp/ea" ] || [ -s "$tmp/eb" ]; then
        fail "help $c: exit $sa / $sb"
        continue
    fi
    cmp -s "$tmp/a" "$tmp/b" || fail "help $c and $c --help differ"
    head -n 1 "$tmp/a" | grep -q "^usage: frictris $c\b" || fail "help $c: $(head -n 1 "$tmp/a")"
    n=$((n + 1))
done
[ "$n" -ge 13 ] && ok "$n commands have their help: $(echo $cmds)" || fail "only $n commands"
# --help anywhere after the command, even after other arguments
"$F" help run >"$tmp/run"
"$F" run no-such.scene --help | cmp -s - "$tmp/run" && ok "run ARGS --help" || fail "run ARGS --help"
grep -q "engine precision" "$tmp/run" && ok "help run lists the keys" || fail "help run: keys"

# refusals: exit 2, the exact message, nothing on stdout
refused() {
    want=$1; shift
    "$@" >"$tmp/out" 2>"$tmp/err"
    st=$?
    if [ $st -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(cat "$tmp/err")" = "$want" ]; then
        ok "refused: $*"
    else
        fail "$*: exit $st, stdout '$(cat "$tmp/out")', stderr '$(cat "$tmp/err")'"
    fi
}
refused "frictris: error: help: unknown command 'nosuch' (see frictris --help)" "$F" help nosuch
refused "frictris: error: help takes one command at most (see frictris --help)" "$F" help run scene
refused "frictris: error: unknown command 'nosuch' (see frictris --help)" "$F" nosuch --help
refused "frictris: error: no command given (see frictris --help)" "$F"
refused "frictris: error: version takes no arguments (see frictris --help)" "$F" version x

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
