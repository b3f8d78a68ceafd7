#!/bin/sh
# layers.sh BUILD_DIR SOURCE_DIR [CC] - the layers' dependency rules (README,
# "Layout"), checked on the symbols of the static libraries' object files
# (nm), as zstd's build tests check its modules:
#
#   1. a library references frictris symbols of its own layer and of the
#      layers below it only: model none; exact, io, render model; analysis
#      and conformance io and model; no library references conformance;
#   2. third-party libraries stay in their layer: GSL (gsl_, cblas_) in
#      analysis, libpng (png_) in render, GMP (__gmp, mpz_, mpq_, mpf_) in
#      exact; the model references none of them;
#   3. the model has no FILE * and no paths: no stdio stream or file-system
#      call (common's assert.c, the debug-build invariant failure, excepted);
#   4. no library prints, aborts, exits, reads the environment, starts
#      processes or handles signals (the program's business), assert.c
#      excepted;
#   5. only the simulation module (sim.c) names the engines' tables, and
#      the two engines do not call each other;
#   6. the program calls only what the installed headers export
#      (FT_EXPORT), and every exported function is defined;
#   7. in the sources, each layer includes only the installed headers, its
#      own folder's private headers and common's assert.h; the program and
#      the installed headers only the installed headers (and the
#      program's own), so that no private header of another layer is
#      reachable, not even as "../model/x.h".
# The symbol lists cover glibc's fortified and 64-bit variants
# (__printf_chk, open64, ...), so that a build with _FORTIFY_SOURCE cannot
# slip a call past them.
#
# Each rule prints "ok" or every offending object and symbol.
set -u
B=$1
S=$2
CC=${3:-cc}
NM=${NM:-nm}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-layers.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

LAYERS="model exact io analysis render conformance"
for l in $LAYERS; do
    a=$B/src/libfrictris_$l.a
    [ -f "$a" ] || { echo "FAIL: no $a (a static build is needed)"; exit 1; }
    # "object symbol type" for every symbol of every object
    $NM -P -A "$a" | sed 's/^[^[]*\[\([^]]*\)\]: /\1 /' | awk -v lib="$l" '{print lib, $1, $2, $3}' \
        >"$tmp/$l.syms"
done
CLI=$B/src/cli/libfrictris_cli.a
$NM -P -A "$CLI" | sed 's/^[^[]*\[\([^]]*\)\]: /\1 /' | awk '{print "cli", $1, $2, $3}' >"$tmp/cli.syms"
cat "$tmp"/*.syms >"$tmp/all"
# defined (global) symbols: "lib symbol"
awk '$4 ~ /^[TDBRCVW]$/ {print $1, $3}' "$tmp/all" | sort -u >"$tmp/defined"
[ -s "$tmp/defined" ] || { echo "FAIL: nm found no symbols"; exit 1; }

# undefined LIB: "object symbol" for the symbols LIB's objects reference
undefined() { awk -v lib="$1" '$1 == lib && $4 == "U" {print $2, $3}' "$tmp/all"; }

# --- 1. frictris symbols from the layers allowed -------------------------
allowed_of() {
    case $1 in
    model) echo "model" ;;
    exact | io | render) echo "$1 model" ;;
    analysis | conformance) echo "$1 io model" ;;
    esac
}
for l in $LAYERS; do
    allowed=$(allowed_of "$l")
    bad=$(undefined "$l" | while read -r obj sym; do
        owner=$(awk -v s="$sym" '$2 == s {print $1; exit}' "$tmp/defined")
        [ -z "$owner" ] && continue # not frictris's
        case " $allowed " in *" $owner "*) ;; *) echo "$obj:$sym($owner)" ;; esac
    done)
    [ -z "$bad" ] && ok "1. $l uses only: $allowed" || fail "1. $l references another layer: $bad"
done

# --- 2. third-party libraries in their layer ----------------------------
third_party() { # LIB PATTERN NAME: objects of LIB that reference PATTERN
    undefined "$1" | awk -v p="$2" '$2 ~ p {print $1 ":" $2}' | head -n 5
}
for l in $LAYERS; do
    for dep in "gsl:^(gsl_|cblas_):analysis" "libpng:^png_:render" "gmp:^(__gmp|mpz_|mpq_|mpf_):exact"; do
        name=${dep%%:*}
        rest=${dep#*:}
        pat=${rest%:*}
        home=${rest##*:}
        [ "$l" = "$home" ] && continue
        bad=$(third_party "$l" "$pat")
        [ -z "$bad" ] || fail "2. $l references $name, which belongs to $home: $bad"
    done
done
[ -z "$(third_party model '^(gsl_|cblas_|png_|__gmp|mpz_|mpq_|mpf_)')" ] &&
    ok "2. the model library references no gsl_, png_, __gmp or mpz_ symbol" || true
for home in "analysis:^gsl_" "render:^png_" "exact:^__gmp"; do
    [ -n "$(third_party "${home%%:*}" "${home#*:}")" ] ||
        fail "2. ${home%%:*} references no ${home#*:} symbol: the check would see nothing"
done
[ "$fails" -eq 0 ] && ok "2. GSL in analysis only, libpng in render only, GMP in exact only"

# --- 3. the model: no FILE *, no paths -----------------------------------
STREAMS='^(fopen|fopen64|fdopen|freopen|freopen64|fclose|fprintf|__fprintf_chk|vfprintf|__vfprintf_chk|fputs|fputc|putc|fwrite|fread|__fread_chk|fgets|__fgets_chk|fgetc|getc|fscanf|__isoc99_fscanf|ferror|fflush|fseek|ftell|rewind|tmpfile|tmpfile64|open_memstream)$'
PATHS='^(open|open64|__open_2|__open64_2|openat|openat64|__openat_2|creat|creat64|close|read|__read_chk|write|stat|stat64|__xstat|__xstat64|lstat|lstat64|__lxstat|fstat|fstat64|mkdir|rmdir|rename|renameat|unlink|unlinkat|remove|access|faccessat|realpath|__realpath_chk|opendir|readdir|readdir64|closedir|getcwd|chdir|mkstemp|mkstemp64|readlink|__readlink_chk|truncate|ftruncate)$'
bad=$(undefined model | awk -v s="$STREAMS" -v p="$PATHS" '$1 != "assert.c.o" && ($2 ~ s || $2 ~ p) {print $1 ":" $2}')
[ -z "$bad" ] && ok "3. the model has no stdio stream and no file-system call" ||
    fail "3. the model uses streams or paths: $bad"
# io writes and reads the streams and texts it is given: it opens, creates
# and renames nothing (io.h); the stream functions are its business
bad=$(undefined io | awk -v p="$PATHS" '$2 ~ p || $2 ~ /^(fopen|fopen64|fdopen|freopen|freopen64|tmpfile|tmpfile64)$/ {print $1 ":" $2}')
[ -z "$bad" ] && ok "3. io opens, creates and renames no file" || fail "3. io uses paths: $bad"

# --- 4. libraries never print, abort, exit, ... --------------------------
PROGRAM='^(abort|__assert_fail|__assert_perror_fail|exit|_exit|_Exit|quick_exit|atexit|printf|__printf_chk|vprintf|__vprintf_chk|dprintf|__dprintf_chk|puts|putchar|perror|syslog|__syslog_chk|stdout|stderr|stdin|system|popen|pclose|fork|vfork|execv|execvp|execve|execl|execlp|posix_spawn|posix_spawnp|waitpid|wait|signal|__sysv_signal|sigaction|kill|raise|getenv|secure_getenv|setenv|unsetenv|isatty)$'
for l in $LAYERS; do
    bad=$(undefined "$l" | awk -v p="$PROGRAM" '$1 != "assert.c.o" && $2 ~ p {print $1 ":" $2}')
    [ -z "$bad" ] && ok "4. $l never prints, aborts, exits, forks or reads the environment" ||
        fail "4. $l does what the program does: $bad"
done
# the exception stays one file: only assert.c defines ft_assert_fail
awk '$1 == "model" && $3 == "ft_assert_fail" && $4 == "T" {print $2}' "$tmp/all" | grep -qv '^assert.c.o$' &&
    fail "4. ft_assert_fail defined outside assert.c"

# --- 5. one place knows the engines --------------------------------------
users=$(awk '$4 == "U" && ($3 == "ft_engine_ref" || $3 == "ft_engine_fast") {print $1 ":" $2}' "$tmp/all" | sort -u)
[ "$users" = "model:sim.c.o" ] && ok "5. only sim.c names the engines (ft_engine_ref, ft_engine_fast)" ||
    fail "5. the engines' tables are named by: $users"
awk '$1 == "model" && $4 ~ /^[TDBR]$/ {print $2, $3}' "$tmp/all" >"$tmp/model.defined"
cross() { # FROM_OBJS TO_OBJS: symbols FROM's objects take from TO's
    for from in $1; do
        awk -v o="$from" '$1 == "model" && $2 == o && $4 == "U" {print $3}' "$tmp/all" | while read -r sym; do
            for to in $2; do
                grep -qx "$to $sym" "$tmp/model.defined" && echo "$from->$to:$sym"
            done
        done
    done
}
bad="$(cross engine_ref.c.o "engine_fast.c.o fast_loads.c.o")$(cross "engine_fast.c.o fast_loads.c.o" engine_ref.c.o)"
[ -z "$bad" ] && ok "5. the reference and the fast engine do not call each other" ||
    fail "5. the engines call each other: $bad"

# --- 6. the program and the installed headers ----------------------------
# The exported functions: every declaration of the umbrella header that the
# compiler sees with FT_EXPORT's default visibility, as the library's own
# sources see it.
echo '#include "frictris/frictris.h"' | "$CC" -E -P -DFT_BUILDING_LIBRARY -I"$S/src/include" \
    -I"$B/include" -x c - >"$tmp/api.i" || fail "6. the installed headers do not preprocess"
tr '\n' ' ' <"$tmp/api.i" | tr ';' '\n' | grep 'visibility *( *"default" *)' |
    sed 's/.*visibility *( *"default" *) *) *)//; s/(.*//' |
    sed -n 's/.*[^A-Za-z0-9_]\([A-Za-z_][A-Za-z0-9_]*\) *$/\1/p' | sort -u >"$tmp/exported"
[ "$(wc -l <"$tmp/exported")" -gt 100 ] || fail "6. only $(wc -l <"$tmp/exported") exported functions read"
awk '$1 != "cli" {print $2}' "$tmp/defined" | sort -u >"$tmp/lib.defined"
bad=$(undefined cli | awk '$2 ~ /^ft_/ {print $2}' | sort -u | while read -r sym; do
    grep -qx "$sym" "$tmp/lib.defined" || continue # the program's own (ft_cli_main)
    grep -qx "$sym" "$tmp/exported" || echo "$sym"
done)
[ -z "$bad" ] && ok "6. the program calls only functions the installed headers export" ||
    fail "6. the program calls private library functions: $bad"
bad=$(while read -r sym; do grep -qx "$sym" "$tmp/lib.defined" || echo "$sym"; done <"$tmp/exported")
[ -z "$bad" ] && ok "6. every exported function ($(wc -l <"$tmp/exported")) is defined" ||
    fail "6. declared FT_EXPORT but defined nowhere: $bad"

# --- 7. what the sources include ---------------------------------------
# check_includes DIR ALLOWED_PATTERN: every #include "..." of DIR's files
# names a file that matches the pattern (an extended regex)
check_includes() {
    bad=$(grep -Hn '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$1"/*.c "$1"/*.h 2>/dev/null |
        sed 's/^\([^:]*:[0-9]*\):.*"\([^"]*\)".*/\1 \2/' | while read -r where inc; do
        echo "$inc" | grep -Eq "$2" || echo "$where:$inc"
    done)
    [ -z "$bad" ] && ok "7. $(basename "$1") includes only what it may" ||
        fail "7. $(basename "$1") includes a private header of another layer: $bad"
}
own() { # the headers of folder $1, as an alternation
    for h in "$S/src/$1"/*.h; do [ -f "$h" ] && basename "$h"; done | sed 's/\./\\./g' |
        paste -sd '|' -
}
PUBLIC='frictris/[a-z]+\.h'
for l in common model exact io analysis render conformance; do
    mine=$(own "$l")
    check_includes "$S/src/$l" "^($PUBLIC|${mine:-none}|common/assert\.h)\$"
done
check_includes "$S/src/cli" "^($PUBLIC|$(own cli))\$"
check_includes "$S/src/include/frictris" "^$PUBLIC\$"

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
