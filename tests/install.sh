#!/bin/sh
# install.sh KIND SOURCE_DIR BUILD_DIR WORK_DIR CC - frictris installed and
# consumed (README, "Install"), KIND = static or shared:
#
#   1. a fresh Release build of SOURCE_DIR (BUILD_SHARED_LIBS per KIND, no
#      tests) installed into WORK_DIR/prefix with cmake --install;
#   2. the installed headers: each compiles alone, in C11 and in C++;
#   3. three consumers of the model library alone (tests/api/consumer.c):
#      CMake's find_package(frictris COMPONENTS model) linking frictris::model,
#      pkg-config frictris-model (--static for a static install), and plain
#      cc ... -lfrictris_model -lm; each runs the default scene and prints a
#      trace that must equal `frictris run`'s (BUILD_DIR's program) byte for
#      byte; a shared consumer needs none of libgsl, libgmp, libpng;
#      and a fourth that embeds the sources (add_subdirectory, with the
#      layers that need GMP, GSL and libpng left out: tests/api/embed/),
#      which must configure without looking for any of them;
#   4. the API suite (tests/api/test_api.c) built against the installed
#      headers alone, every component;
#   5. the installed program runs from its prefix (a shared one finds its
#      libraries through its RPATH, $ORIGIN/../lib), finds the installed
#      vectors (no source path in it) and honours FRICTRIS_VECTORS.
set -u
KIND=$1
SRC=$2
BUILD=$3
WORK=$4
CC=$5
CXX=${CXX:-c++}
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
die() { echo "FAIL: $*"; exit 1; }
case $KIND in static) shared=OFF ;; shared) shared=ON ;; *) die "KIND must be static or shared" ;; esac
rm -rf "$WORK"
mkdir -p "$WORK" || exit 1
P=$WORK/prefix
jobs=$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2)

# --- 1. build and install -------------------------------------------------
cmake -S "$SRC" -B "$WORK/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER="$CC" \
    -DBUILD_SHARED_LIBS=$shared -DFRICTRIS_TESTS=OFF -DFRICTRIS_WERROR=ON \
    >"$WORK/configure.log" 2>&1 || { cat "$WORK/configure.log"; die "configure"; }
cmake --build "$WORK/build" -j "$jobs" >"$WORK/build.log" 2>&1 || { tail -n 30 "$WORK/build.log"; die "build"; }
cmake --install "$WORK/build" --prefix "$P" >"$WORK/install.log" 2>&1 || { cat "$WORK/install.log"; die "install"; }
LIBDIR=$(sed -n 's/^libdir=\${prefix}\///p' "$P"/lib*/pkgconfig/frictris-model.pc 2>/dev/null | head -n 1)
[ -n "$LIBDIR" ] || die "no frictris-model.pc installed"
for l in model exact io analysis render conformance; do
    [ -f "$P/$LIBDIR/pkgconfig/frictris-$l.pc" ] || fail "no frictris-$l.pc"
    if [ "$KIND" = static ]; then
        [ -f "$P/$LIBDIR/libfrictris_$l.a" ] || fail "no libfrictris_$l.a"
    else
        [ -L "$P/$LIBDIR/libfrictris_$l.so" ] && [ -f "$P/$LIBDIR/libfrictris_$l.so.3" ] ||
            fail "no libfrictris_$l.so -> .so.3 (SOVERSION)"
    fi
done
for f in frictris.h common.h model.h exact.h io.h analysis.h render.h conformance.h export.h version.h; do
    [ -f "$P/include/frictris/$f" ] || fail "header $f not installed"
done
[ -f "$P/$LIBDIR/cmake/frictris/frictrisConfig.cmake" ] && [ -f "$P/$LIBDIR/cmake/frictris/frictrisConfigVersion.cmake" ] ||
    fail "no frictrisConfig.cmake and its version file"
[ -f "$P/share/frictris/vectors/index.json" ] || fail "vectors not installed"
[ -x "$P/bin/frictris" ] || fail "program not installed"
[ "$fails" -eq 0 ] && ok "installed ($KIND): libraries, headers, CMake and pkg-config files, vectors, program"

# --- 2. every header alone, C and C++ -------------------------------------
for h in "$P"/include/frictris/*.h; do
    n=$(basename "$h")
    printf '#include <frictris/%s>\ntypedef int header_alone; /* no empty unit */\n' "$n" >"$WORK/h.c"
    "$CC" -std=c11 -Wall -Wextra -Wpedantic -Wstrict-prototypes -Werror -fsyntax-only \
        -I"$P/include" "$WORK/h.c" 2>"$WORK/h.err" || fail "$n alone (C11): $(head -n 3 "$WORK/h.err")"
    if command -v "$CXX" >/dev/null 2>&1; then
        "$CXX" -x c++ -std=c++11 -Wall -Wextra -Werror -fsyntax-only -I"$P/include" "$WORK/h.c" \
            2>"$WORK/h.err" || fail "$n alone (C++): $(head -n 3 "$WORK/h.err")"
    fi
done
[ "$fails" -eq 0 ] && ok "every installed header compiles alone, in C11 and C++"

# --- 3. three consumers of the model --------------------------------------
"$BUILD/frictris" run >"$WORK/expected.csv" || die "frictris run (the expected trace)"
[ "$(wc -l <"$WORK/expected.csv")" -eq 1002 ] || fail "frictris run: not 1000 taps"
check_consumer() { # NAME BINARY
    if [ ! -x "$2" ]; then fail "$1: not built"; return; fi
    if [ "$KIND" = shared ]; then
        needs=$(readelf -d "$2" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | tr '\n' ' ')
        case $needs in *gsl* | *gmp* | *png*) fail "$1 needs $needs" ;; esac
        case $needs in *libfrictris_model.so.3*) ;; *) fail "$1 does not need libfrictris_model.so.3: $needs" ;; esac
    fi
    for engine in ref fast; do
        LD_LIBRARY_PATH="$P/$LIBDIR" "$2" $engine >"$WORK/$1.csv" || { fail "$1 $engine: exit $?"; continue; }
        cmp -s "$WORK/$1.csv" "$WORK/expected.csv" && ok "$1 ($engine engine): the trace of frictris run, byte for byte" ||
            fail "$1 ($engine): its trace differs from frictris run's"
    done
}
# (a) find_package(frictris COMPONENTS model), frictris::model; with a
# CMAKE_PREFIX_PATH that knows only frictris's prefix
cmake -S "$SRC/tests/api" -B "$WORK/cmake-consumer" -DCMAKE_C_COMPILER="$CC" \
    -DCMAKE_PREFIX_PATH="$P" -DCMAKE_BUILD_TYPE=Release >"$WORK/consumer.log" 2>&1 &&
    cmake --build "$WORK/cmake-consumer" --target consumer >>"$WORK/consumer.log" 2>&1 ||
    { tail -n 20 "$WORK/consumer.log"; fail "find_package consumer: build"; }
grep -qi 'gsl\|gmp\|png' "$WORK/cmake-consumer/CMakeCache.txt" &&
    fail "find_package(frictris COMPONENTS model) looked for GSL, GMP or libpng"
check_consumer find_package "$WORK/cmake-consumer/consumer"
# (b) pkg-config
static=""
[ "$KIND" = static ] && static=--static
pc=$(PKG_CONFIG_PATH="$P/$LIBDIR/pkgconfig" pkg-config $static --cflags --libs frictris-model) ||
    fail "pkg-config frictris-model"
case " $pc " in *gsl* | *gmp* | *png*) fail "pkg-config frictris-model: $pc" ;; esac
# shellcheck disable=SC2086
"$CC" -std=c11 -O2 -o "$WORK/pkgconfig-consumer" "$SRC/tests/api/consumer.c" $pc 2>"$WORK/pc.err" ||
    fail "pkg-config consumer: $(head -n 3 "$WORK/pc.err")"
check_consumer pkg-config "$WORK/pkgconfig-consumer"
# (c) plain cc ... -lfrictris_model -lm
"$CC" -std=c11 -O2 -I"$P/include" -o "$WORK/plain-consumer" "$SRC/tests/api/consumer.c" \
    -L"$P/$LIBDIR" -lfrictris_model -lm 2>"$WORK/cc.err" || fail "plain cc consumer: $(head -n 3 "$WORK/cc.err")"
check_consumer "cc -lfrictris_model -lm" "$WORK/plain-consumer"

# (d) the sources embedded, the model only (once: the kind does not matter)
if [ "$KIND" = static ]; then
    cmake -S "$SRC/tests/api/embed" -B "$WORK/embed" -DCMAKE_C_COMPILER="$CC" -DFRICTRIS_SOURCE="$SRC" \
        -DCMAKE_BUILD_TYPE=Release >"$WORK/embed.log" 2>&1 &&
        cmake --build "$WORK/embed" --target consumer -j "$jobs" >>"$WORK/embed.log" 2>&1 ||
        { tail -n 20 "$WORK/embed.log"; fail "embedded consumer: build"; }
    grep -E '^(GSL|GMP|PNG|ZLIB)_[A-Z_]*:' "$WORK/embed/CMakeCache.txt" &&
        fail "the embedded model looked for GSL, GMP or libpng"
    [ -e "$WORK/embed/frictris/src/cli" ] && fail "the embedded model built the program"
    check_consumer add_subdirectory "$WORK/embed/consumer"
fi

# --- 4. the API suite, installed headers only ----------------------------
cmake -S "$SRC/tests/api" -B "$WORK/api" -DCMAKE_C_COMPILER="$CC" -DCMAKE_PREFIX_PATH="$P" \
    -DFRICTRIS_API_SUITE=ON -DCMAKE_BUILD_TYPE=Release >"$WORK/api.log" 2>&1 &&
    cmake --build "$WORK/api" --target test_api >>"$WORK/api.log" 2>&1 ||
    { tail -n 30 "$WORK/api.log"; fail "API suite: build"; }
grep -q -- "-I$SRC\|$SRC/src" "$WORK/api/CMakeFiles/test_api.dir/flags.make" 2>/dev/null &&
    fail "the API suite sees the source tree"
if [ -x "$WORK/api/test_api" ]; then
    LD_LIBRARY_PATH="$P/$LIBDIR" "$WORK/api/test_api" >"$WORK/api.out" 2>&1 && ok "API suite: $(tail -n 1 "$WORK/api.out")" ||
        { cat "$WORK/api.out"; fail "API suite"; }
fi

# --- 5. the installed program and its vectors ------------------------------
grep -q "$SRC" "$P/bin/frictris" && fail "the installed program holds the source path $SRC"
"$P/bin/frictris" run "$P/share/frictris/vectors/trajectories/tap-wc12.scene" \
    --trace "$WORK/tap.csv" || fail "installed program: run"
out=$(cd / && env -u FRICTRIS_VECTORS "$P/bin/frictris" verify trajectories/tap-wc12 --trace "$WORK/tap.csv")
[ $? -eq 0 ] && [ "$out" = "PASS trace $WORK/tap.csv" ] && ok "installed verify finds share/frictris/vectors" ||
    fail "installed verify: $out"
mkdir -p "$WORK/no-vectors"
err=$(FRICTRIS_VECTORS="$WORK/no-vectors" "$P/bin/frictris" verify trajectories/tap-wc12 \
    --trace "$WORK/tap.csv" 2>&1 >/dev/null)
st=$?
[ $st -eq 2 ] && [ "$err" = "frictris: error: no vector 'trajectories/tap-wc12' in $WORK/no-vectors (see $WORK/no-vectors/index.json) (see frictris --help)" ] &&
    ok "FRICTRIS_VECTORS overrides the installed folder" || fail "FRICTRIS_VECTORS: exit $st: $err"

[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed ($KIND)"
