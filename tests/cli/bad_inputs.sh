#!/bin/sh
# bad_inputs.sh FRICTRIS BAD_INPUTS_DIR - runs the catalogue of bad inputs
# (BAD_INPUTS_DIR/CATALOGUE, its format described at its top): every case's
# command, from a scratch copy of BAD_INPUTS_DIR, must give exactly the exit
# status and the one line of stderr the catalogue states, write nothing to
# stdout, and leave every file as it was (spec/FORMATS.md sections 0, 6).
#
# Prints "ok: ID", "skip: ID (why)" or "FAIL: ID ..." for every case; exits 1
# if any case failed, if the catalogue is malformed, or if it holds fewer
# than 40 cases.
set -u

if [ $# -ne 2 ]; then
    echo "usage: $0 FRICTRIS BAD_INPUTS_DIR" >&2
    exit 2
fi
F=$1
SRC=$2
if [ ! -x "$F" ] || [ ! -f "$SRC/CATALOGUE" ]; then
    echo "FAIL: $F is not an executable or $SRC/CATALOGUE not a file" >&2
    exit 1
fi
case $F in /*) ;; *) F=$(cd "$(dirname "$F")" && pwd)/$(basename "$F") ;; esac
SRC=$(cd "$SRC" && pwd)
MIN_CASES=40

# messages and strerror texts as the catalogue has them
LC_ALL=C
export LC_ALL

tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-bad-inputs.XXXXXX") || exit 1
# shellcheck disable=SC2317 # called by the trap
cleanup() {
    chmod -R u+rwx "$tmp" 2>/dev/null
    rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' HUP INT TERM

# The trace that every `run` case without an output option of its own is
# given (--trace sentinel.csv): a failed run must leave it byte-identical.
printf 't,rho,mu,R,phi,N\n0,0.5,0,0.25,0.5,42\n' >"$tmp/sentinel.ref"

# The scratch copy of the inputs, in which the cases run.
work=$tmp/work
fresh_copy() {
    chmod -R u+rwx "$work" 2>/dev/null
    rm -rf "$work"
    mkdir "$work" && cp -R "$SRC/." "$work/" || exit 1
    rm -f "$work/CATALOGUE" "$work/README.md"
    cp "$tmp/sentinel.ref" "$work/sentinel.csv"
}
fresh_copy

root=no
[ "$(id -u)" -eq 0 ] && root=yes

n_cases=0 n_ok=0 n_failed=0 n_skipped=0 bad_catalogue=0
ids=" "

# (printf, not echo: the texts hold backslashes)
say() { printf '%s\n' "$*"; }

malformed() {
    say "FAIL: CATALOGUE:$lineno: $*"
    bad_catalogue=1
}

# requirement_missing REQ: prints why the case cannot run here, if so.
requirement_missing() {
    case $1 in
    non-root) [ "$root" = no ] || echo "running as root, chmod 000 does not stop reading" ;;
    /dev/full) [ -w /dev/full ] || echo "no writable /dev/full" ;;
    /proc/self/mem)
        # it must open() but fail to read() (EIO: address 0 is not mapped),
        # also for root
        if [ ! -r /proc/self/mem ]; then
            echo "no /proc/self/mem"
        elif head -c 1 /proc/self/mem >/dev/null 2>&1; then
            echo "/proc/self/mem is readable here"
        fi
        ;;
    *) echo "unknown requirement '$1'" ;;
    esac
}

# generate FILE PREFIX CHAR COUNT SUFFIX: creates FILE in the scratch copy.
# shellcheck disable=SC2317 # called through eval
generate() {
    if [ $# -ne 5 ]; then
        malformed "case $c_id: generate needs FILE PREFIX CHAR COUNT SUFFIX"
        return 1
    fi
    # CHAR may be a longer unit (with printf %b escapes), repeated COUNT times
    { printf '%b' "$2" && if [ ${#3} -eq 1 ]; then head -c "$4" /dev/zero | tr '\0' "$3"; else
        awk -v u="$3" -v n="$4" 'BEGIN { for (i = 0; i < n; i++) printf "%s", u }'
    fi && printf '%b' "$5"; } >"$work/$1" || {
        malformed "case $c_id: cannot generate $1"
        return 1
    }
    generated=$1
}

# snapshot: every path of the scratch copy, and every file's checksum.
snapshot() {
    (cd "$work" && find . | sort && find . -type f -exec cksum {} + 2>/dev/null | sort)
}

run_case() {
    n_cases=$((n_cases + 1))
    if [ -z "$c_cmd" ] || [ -z "$c_status" ] || [ -z "$c_err_set" ]; then
        malformed "case $c_id lacks command, status or stderr"
        return
    fi
    for req in $c_requires; do
        why=$(requirement_missing "$req")
        if [ -n "$why" ]; then
            say "skip: $c_id ($why)"
            n_skipped=$((n_skipped + 1))
            return
        fi
    done
    case $c_cmd in
    frictris) rest="" ;;
    "frictris "*) rest=${c_cmd#frictris } ;;
    *)
        malformed "case $c_id: the command must start with 'frictris '"
        return
        ;;
    esac
    case $rest in
    run | "run "*)
        case $rest in
        *--trace* | *--final-map* | *--final-loads* | *'>'*) ;;
        *) rest="run --trace sentinel.csv${rest#run}" ;;
        esac
        ;;
    esac

    # the case's own inputs
    generated=""
    if [ -n "$c_generate" ]; then
        eval "generate $c_generate" || return
    fi
    for fifo in $c_mkfifo; do
        # a FIFO cannot live in git: made here, removed after the case
        (cd "$work" && mkfifo "$fifo") || {
            malformed "case $c_id: mkfifo $fifo failed"
            return
        }
    done
    if [ -n "$c_chmod" ]; then
        # shellcheck disable=SC2086 # MODE FILE
        (cd "$work" && chmod $c_chmod) || {
            malformed "case $c_id: chmod $c_chmod failed"
            return
        }
    fi

    snapshot >"$tmp/before"
    (cd "$work" && eval "timeout 30 \"\$F\" $rest") </dev/null >"$tmp/out" 2>"$tmp/err"
    got=$?
    snapshot >"$tmp/after"
    printf '%s\n' "$c_err" >"$tmp/err.expected"

    problems=""
    if [ "$got" -eq 124 ]; then
        problems="$problems; timed out after 30 s"
    elif [ "$got" -ne "$c_status" ]; then
        problems="$problems; exit status $got, expected $c_status"
    fi
    if ! cmp -s "$tmp/err" "$tmp/err.expected"; then
        problems="$problems; stderr differs"
    fi
    if [ -s "$tmp/out" ]; then
        problems="$problems; wrote $(wc -c <"$tmp/out" | tr -d ' ') bytes to stdout"
    fi
    if ! cmp -s "$work/sentinel.csv" "$tmp/sentinel.ref"; then
        problems="$problems; sentinel.csv was changed"
    fi
    if ! cmp -s "$tmp/before" "$tmp/after"; then
        problems="$problems; files created, removed or changed: $(diff "$tmp/before" \
            "$tmp/after" | sed -n 's/^[<>] //p' | sed 's/^[0-9]* [0-9]* //' | sort -u |
            tr '\n' ' ')"
    fi

    if [ -z "$problems" ]; then
        n_ok=$((n_ok + 1))
        say "ok: $c_id"
    else
        n_failed=$((n_failed + 1))
        say "FAIL: $c_id: $c_title${problems}"
        say "  command:  frictris $rest"
        say "  expected: exit $c_status, stderr:"
        sed 's/^/    /' "$tmp/err.expected"
        say "  actual:   exit $got, stderr ($(wc -l <"$tmp/err" | tr -d ' ') lines):"
        sed 's/^/    /' "$tmp/err"
    fi

    # restore the scratch copy for the next case
    if [ -n "$c_chmod" ]; then
        # shellcheck disable=SC2086
        (cd "$work" && chmod u+rw ${c_chmod#* })
    fi
    [ -n "$generated" ] && rm -f "$work/$generated"
    for fifo in $c_mkfifo; do
        rm -f "$work/$fifo"
    done
    # what a failed case left behind must not disturb the next one
    [ -n "$problems" ] && fresh_copy
    return 0
}

reset_case() {
    c_id="" c_title="" c_cmd="" c_status="" c_err="" c_err_set=""
    c_generate="" c_chmod="" c_requires="" c_mkfifo=""
}
reset_case
in_case=no
lineno=0
while IFS= read -r line || [ -n "$line" ]; do
    lineno=$((lineno + 1))
    case $line in
    "#"*) continue ;;
    "")
        if [ "$in_case" = yes ]; then
            run_case
            reset_case
            in_case=no
        fi
        continue
        ;;
    esac
    field=${line%%:*}
    value=${line#*:}
    value=${value# }
    if [ "$in_case" = no ] && [ "$field" != case ]; then
        malformed "expected 'case: ID TITLE', found '$line'"
        continue
    fi
    case $field in
    case)
        if [ "$in_case" = yes ]; then
            malformed "a case must end with a blank line before the next"
            continue
        fi
        in_case=yes
        c_id=${value%% *}
        c_title=${value#"$c_id"}
        c_title=${c_title# }
        case $c_id in
        "" | *[!A-Za-z0-9._-]*) malformed "bad case id '$c_id'" ;;
        esac
        case $ids in
        *" $c_id "*) malformed "duplicate case id '$c_id'" ;;
        esac
        ids="$ids$c_id "
        ;;
    command) c_cmd=$value ;;
    status)
        case $value in
        0 | 1 | 2) c_status=$value ;;
        *) malformed "status must be 0, 1 or 2, found '$value'" ;;
        esac
        ;;
    stderr)
        c_err=$value
        c_err_set=yes
        ;;
    generate) c_generate=$value ;;
    chmod) c_chmod=$value ;;
    requires) c_requires="$c_requires $value" ;;
    mkfifo) c_mkfifo="$c_mkfifo $value" ;;
    *) malformed "unknown field '$field'" ;;
    esac
done <"$SRC/CATALOGUE"
[ "$in_case" = yes ] && run_case

say "$n_cases cases: $n_ok ok, $n_failed failed, $n_skipped skipped"
status=0
if [ "$n_cases" -lt "$MIN_CASES" ]; then
    say "FAIL: the catalogue has $n_cases cases, fewer than $MIN_CASES"
    status=1
fi
[ "$bad_catalogue" -ne 0 ] && status=1
[ "$n_failed" -ne 0 ] && status=1
[ $((n_ok + n_skipped)) -ne "$n_cases" ] && status=1
exit $status
