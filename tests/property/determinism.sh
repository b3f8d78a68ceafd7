#!/bin/sh
# determinism.sh FRICTRIS - R6's promise at the level of processes: a scene
# gives the same bytes every time it runs.  Each scene runs twice, in two
# processes started apart (the second from another working directory, with
# another locale and environment size, so that nothing but the scene can
# reach the outputs), and the trace, final map, final loads and draw log
# must be identical byte for byte; with engine = fast too (no draw log: the
# reference engine's to show), whose outputs must also equal the
# reference's (R14).  Scenes: every init kind, both schedules, finite and
# infinite w_c, a cap, recorded subsets, every precision (the reference
# engine only: R14).
set -u
F=$1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/frictris-determinism.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/a" "$tmp/b" "$tmp/elsewhere"
fails=0
ok() { echo "ok: $*"; }
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# A starting map for init = map (the rain of another scene).
"$F" run --set width=9 --set height=12 --set taps=0 --set seed=77 --final-map "$tmp/start.map" \
    >/dev/null || fail "start map"

# run DIR ENGINE SETS...: the scene's outputs into DIR.
run() {
    dir=$1 engine=$2
    shift 2
    extra="--draws $dir/run.draws"
    [ "$engine" = fast ] && extra=""
    # shellcheck disable=SC2086
    "$F" run "$@" --set engine="$engine" --trace "$dir/run.csv" --final-map "$dir/run.map" \
        --final-loads "$dir/run.loads" $extra
}

n=0
while IFS='|' read -r name engines sets; do
    [ -z "$name" ] && continue
    for engine in $engines; do
        rm -f "$tmp"/a/* "$tmp"/b/*
        # shellcheck disable=SC2086
        run "$tmp/a" "$engine" $sets || { fail "$name ($engine): first run"; continue; }
        # shellcheck disable=SC2086
        (cd "$tmp/elsewhere" && env LC_ALL=C.UTF-8 FRICTRIS_PADDING="$(printf '%4096s' x)" \
            "$F" run $sets --set engine="$engine" --trace "$tmp/b/run.csv" \
            --final-map "$tmp/b/run.map" --final-loads "$tmp/b/run.loads" \
            $([ "$engine" = ref ] && echo "--draws $tmp/b/run.draws")) ||
            { fail "$name ($engine): second run"; continue; }
        same=1
        for f in run.csv run.map run.loads run.draws; do
            [ "$engine" = fast ] && [ "$f" = run.draws ] && continue
            [ -s "$tmp/a/$f" ] || { fail "$name ($engine): $f is empty"; same=0; }
            cmp -s "$tmp/a/$f" "$tmp/b/$f" || { fail "$name ($engine): $f differs"; same=0; }
        done
        if [ "$engine" = ref ]; then
            mkdir -p "$tmp/ref"
            cp "$tmp/a/run.csv" "$tmp/a/run.map" "$tmp/a/run.loads" "$tmp/ref/"
        else
            for f in run.csv run.map run.loads; do
                cmp -s "$tmp/a/$f" "$tmp/ref/$f" || { fail "$name: fast's $f differs from ref's"; same=0; }
            done
        fi
        [ $same -eq 1 ] && n=$((n + 1))
    done
done <<SCENES
rain-tap|ref fast|--set width=12 --set height=14 --set taps=40 --set seed=3 --set w_c=4
rain-move|ref fast|--set width=10 --set height=10 --set taps=25 --set seed=8 --set w_c=3 --set schedule=move
tetris|ref fast|--set width=11 --set height=9 --set taps=30 --set seed=5 --set w_c=inf --set p_up=0.3
ground|ref fast|--set width=8 --set height=8 --set taps=20 --set init=ground --set q=0.1
map|ref fast|--set init=map:$tmp/start.map --set taps=15 --set w_c=2.5 --set seed=9
cap|ref fast|--set width=13 --set height=20 --set max_grains=40 --set taps=10 --set seed=2
record|ref fast|--set width=9 --set height=9 --set taps=12 --set record=mu,N
float|ref|--set width=9 --set height=11 --set taps=12 --set w_c=3 --set precision=float
long-double|ref|--set width=9 --set height=11 --set taps=12 --set w_c=3 --set precision=long_double
exact|ref|--set width=9 --set height=11 --set taps=12 --set w_c=3 --set precision=exact
SCENES

# 7 scenes with both engines, 3 with precisions only the reference engine has
[ "$n" -eq 17 ] && ok "17 scene runs: the same bytes in two processes, fast = ref" ||
    fail "only $n of 17 scene runs agreed"
[ "$fails" -eq 0 ] || { echo "$fails check(s) failed"; exit 1; }
echo "all checks passed"
