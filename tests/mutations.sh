#!/usr/bin/env bash
# mutations.sh - do the test vectors pin the rules?  Each mutation below
# changes one rule of spec/MODEL.md in a copy of the sources; the copy is
# built and spec/vectors is regenerated and compared (tests/vectors.cmake).
# Every mutation must make the comparison fail.  A rule shared by both
# engines lives once in src/model/rules.h or rng_internal.h ("both
# engines"); a mutation of the fast engine alone (engine_fast.c,
# fast_loads.c) must be caught by the vectors computed with engine = fast
# or by tests/engines/test_fast.c.
#
# Three classes: `rule` (a rule changed), `fast` (the fast engine alone)
# and `misreading`: a plausible misreading of the spec by an implementer,
# written out faithfully in the reference path.  A misreading must be
# caught by the trajectories on their own: at least MIN_CATCH of
# spec/vectors/trajectories must have a NAME.csv or NAME.map that differs
# from the committed one (draw logs do not count), and the catch table of
# spec/vectors/README.md ("Misreadings") must give the counts measured.
# Prints one line per mutation and the catch table; exits 1 if any
# mutation survived, a misreading is caught by fewer than MIN_CATCH
# trajectories, or the README's table is not the one measured.
#
# Usage: tests/mutations.sh [ID...]   (default: all; `make mutations`)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/frictris-mutations.XXXXXX")
trap 'rm -rf "$work"' EXIT
MIN_CATCH=5
readme=$root/spec/vectors/README.md

# One mutation a line: id @@ class @@ rule @@ file @@ exact text @@
# replacement [@@ text @@ replacement ...]: each text, in turn, has its first
# occurrence replaced; \n in a text stands for a line break.
read -r -d '' mutations <<'LIST' || true
fall-order @@ rule @@ R7: DL on tails, DR on heads (both engines) @@ src/model/rules.h @@ { return 1 - 2 * coin; } @@ { return 2 * coin - 1; }
fall-coin-always @@ rule @@ R7: a coin even with one open direction @@ src/model/deposit.c @@         if (dl && dr) { @@         if (dl || dr) {
rain-draw-order @@ rule @@ R8: the orientation drawn before the site @@ src/model/deposit.c @@         uint32_t k = ft_rng_index(rng, row); @@         (void)ft_rng_coin(rng); uint32_t k = ft_rng_index(rng, row);
rain-no-stop-test @@ rule @@ R8: the saturation test after the draws @@ src/model/deposit.c @@         if (admissible_pairs == 0)\n            return FT_OK; @@         if (admissible_pairs == 0 && ft_rng_coin(rng) >= 0)\n            return FT_OK;
rows-ascending @@ rule @@ R10: rows evaluated from the bottom (both engines) @@ src/model/rules.h @@     for (int32_t y = H - 1; y >= 0; y--) { @@     for (int32_t y = 0; y < H; y++) {
b-ascending @@ rule @@ R10: B grains left to right (both engines) @@ src/model/rules.h @@         for (int32_t x = last; x >= first; x -= 2) @@         for (int32_t x = first; x <= last; x += 2)
floor-order @@ rule @@ R10: FLOOR twice, the rest before s @@ src/model/loads.c @@     if (ea)\n        receive(cfg, loads, a, va); /* a first (it matters for FLOOR twice) */\n    if (eb)\n        receive(cfg, loads, b, vb); @@     if (eb)\n        receive(cfg, loads, b, vb);\n    if (ea)\n        receive(cfg, loads, a, va);
lower-candidate @@ rule @@ R9: the upper blocker preferred @@ src/model/loads.c @@     if (blocks(cfg, lx, ly, o, x, y)) @@     if (0 && blocks(cfg, lx, ly, o, x, y))
turn-two-free @@ rule @@ R11(c): 2 free neighbours suffice to turn (both engines) @@ src/model/rules.h @@     return free_neighbours >= 3 && u3 < 0.5; @@     return free_neighbours >= 2 && u3 < 0.5;
region-third @@ rule @@ R12: the bottom third, not the quarter (both engines) @@ src/model/rules.h @@ return H / 4 > 1 ? H / 4 : 1; @@ return H / 3 > 1 ? H / 3 : 1;
map-not-relaxed @@ rule @@ init = map: the map not relaxed first @@ src/model/engine_ref.c @@         relax(e, 0); @@         (void)0;
uniform-int @@ rule @@ R6: I(n) without rejection (both engines) @@ src/model/rng_internal.h @@ { return *k < n; } @@ { *k %= n; return 1; }
scale-2to32 @@ rule @@ R6: I(n) with floor(2^32 / n) (both engines) @@ src/model/rng_internal.h @@ { return UINT32_MAX / n; } @@ { return 4294967296ull / n; }
u1-not-strict @@ rule @@ R11(c): u1 <= p_up moves up (both engines) @@ src/model/rules.h @@     *dy = u1 < p_up ? +1 : -1; @@     *dy = u1 <= p_up ? +1 : -1;
coin-not-strict @@ rule @@ R6: coin() = U() <= 0.5 (both engines) @@ src/model/rng_internal.h @@ static inline int ft_coin_of(uint32_t raw) { return ft_u_of(raw) < 0.5; } @@ static inline int ft_coin_of(uint32_t raw) { return ft_u_of(raw) <= 0.5; }
axis @@ misreading @@ R10: the q share given to the obstacle opposite the axis @@ src/model/loads.c @@     *a = ft_config_obstacle(cfg, x, y, o == FT_A ? FT_DL : FT_DR);\n    *b = ft_config_obstacle(cfg, x, y, o == FT_A ? FT_DR : FT_DL); @@     *a = ft_config_obstacle(cfg, x, y, o == FT_A ? FT_DR : FT_DL);\n    *b = ft_config_obstacle(cfg, x, y, o == FT_A ? FT_DL : FT_DR);
mu-excitation-only @@ misreading @@ R12: mu counts the excitation's moves only, not the relaxation's falls @@ src/model/engine_ref.c @@                 if (m > 0)\n                    e->moved[g] = 1; @@                 if (0 && m > 0)\n                    e->moved[g] = 1;
frozen-strict @@ misreading @@ R10: frozen when load > w_c (a load equal to w_c slips) @@ src/model/rules.h @@ { return load >= w_c; } @@ { return load > w_c; }
free-before-move @@ misreading @@ R11(c): the free neighbours for the turn counted at the site before the move @@ src/model/engine_ref.c @@     bool changed = false;\n    if (ft_config_admissible( @@     bool changed = false;\n    int free_before = free_neighbours(cfg, g.x, g.y);\n    if (ft_config_admissible( @@     if (ft_rule_turns(free_neighbours(cfg, g.x, g.y), u3) && @@     if (ft_rule_turns(free_before, u3) &&
walls-always @@ misreading @@ R10: walls effective also when the grain is not frozen @@ src/model/rules.h @@     case FT_OBS_WALL_RIGHT: return frozen; @@     case FT_OBS_WALL_RIGHT: (void)frozen; return true;
turn-four-free @@ misreading @@ R11(c): a turn needs all 4 neighbour positions free @@ src/model/rules.h @@     return free_neighbours >= 3 && u3 < 0.5; @@     return free_neighbours >= 4 && u3 < 0.5;
no-renumber @@ misreading @@ R11(a): the grains numbered once, not again at each tap @@ src/model/engine_ref.c @@     ft_config_renumber(cfg);\n    size_t n = cfg->n, region = 0;\n    int32_t rows = ft_rule_region_rows(cfg->H);\n    while (region < n && cfg->grains[region].y < rows)\n        region++; @@     size_t n = cfg->n, region = 0;\n    int32_t rows = ft_rule_region_rows(cfg->H);\n    uint8_t *start_in = calloc(n + 1, 1);\n    if (start_in == NULL)\n        abort();\n    for (size_t j = 0; j < n; j++)\n        if (cfg->grains[j].y < rows) {\n            start_in[j] = 1;\n            region++;\n        } @@ (e->p.record & FT_REC_MU) && i < region; i++)\n        mobile += e->moved[i]; @@ (e->p.record & FT_REC_MU) && i < n; i++)\n        mobile += (size_t)(start_in[i] & e->moved[i]);\n    free(start_in);
outside-not-free @@ misreading @@ R11(c): positions outside the box block a turn @@ src/model/engine_ref.c @@ (c == FT_CELL_EMPTY || c == FT_CELL_NOT_SITE) @@ (c == FT_CELL_EMPTY)
move-stale-loads @@ misreading @@ R11(b): schedule = move reads the start-of-tap loads @@ src/model/engine_ref.c @@     if (e->p.schedule == FT_SCHEDULE_TAP)\n        return e->frozen[i]; @@     if (e->p.schedule == FT_SCHEDULE_TAP || e->p.schedule == FT_SCHEDULE_MOVE)\n        return e->frozen[i]; @@     if (e->p.schedule == FT_SCHEDULE_TAP && !isinf(e->p.w_c)) { @@     if (!isinf(e->p.w_c)) {
frozen-skips-draws @@ misreading @@ R11(c): a frozen grain draws no uniforms @@ src/model/engine_ref.c @@     ft_rng_set_purpose(e->rng, FT_PURPOSE_U1, t, step, (int64_t)i, frozen); @@     if (frozen)\n        return;\n    ft_rng_set_purpose(e->rng, FT_PURPOSE_U1, t, step, (int64_t)i, frozen);
relax-one-sweep @@ misreading @@ R11(d): the relaxation makes one sweep only @@ src/model/engine_ref.c @@         show(e, FT_STEP_SWEEP, -1);\n        if (moves == 0)\n            return;\n        e->loads_valid = false; @@         show(e, FT_STEP_SWEEP, -1);\n        if (moves > 0)\n            e->loads_valid = false;\n        return;
turn-before-move @@ misreading @@ R11(c): the turn tried before the move, at the old site @@ src/model/engine_ref.c @@     bool changed = false;\n    if (ft_config_admissible(cfg, g.x + dx, g.y + dy, g.o, (int64_t)i)) {\n        ft_config_move_grain(cfg, i, g.x + dx, g.y + dy);\n        changed = true;\n        show(e, FT_STEP_MOVE, (int64_t)i);\n    }\n    g = cfg->grains[i];\n    if (ft_rule_turns(free_neighbours(cfg, g.x, g.y), u3) &&\n        ft_config_admissible(cfg, g.x, g.y, ft_other(g.o), (int64_t)i)) {\n        ft_config_turn_grain(cfg, i, ft_other(g.o));\n        changed = true;\n        show(e, FT_STEP_TURN, (int64_t)i);\n    } @@     bool changed = false;\n    if (ft_rule_turns(free_neighbours(cfg, g.x, g.y), u3) &&\n        ft_config_admissible(cfg, g.x, g.y, ft_other(g.o), (int64_t)i)) {\n        ft_config_turn_grain(cfg, i, ft_other(g.o));\n        changed = true;\n        show(e, FT_STEP_TURN, (int64_t)i);\n    }\n    g = cfg->grains[i];\n    if (ft_config_admissible(cfg, g.x + dx, g.y + dy, g.o, (int64_t)i)) {\n        ft_config_move_grain(cfg, i, g.x + dx, g.y + dy);\n        changed = true;\n        show(e, FT_STEP_MOVE, (int64_t)i);\n    }
pick-excludes-frozen @@ misreading @@ R11(c): I(n) picks among the grains that are not frozen @@ src/model/engine_ref.c @@     ft_rng_set_purpose(e->rng, FT_PURPOSE_PICK, t, step, -1, 0);\n    size_t i = ft_rng_index(e->rng, (uint32_t)cfg->n); @@     size_t eligible = 0, i = 0;\n    for (size_t j = 0; j < cfg->n; j++)\n        if (!is_frozen(e, j))\n            eligible++;\n    if (eligible == 0)\n        return;\n    ft_rng_set_purpose(e->rng, FT_PURPOSE_PICK, t, step, -1, 0);\n    for (size_t k = ft_rng_index(e->rng, (uint32_t)eligible);; i++)\n        if (!is_frozen(e, i) && k-- == 0)\n            break;
mu-whole-pile @@ misreading @@ R12: mu counted over the whole pile, not the bottom region @@ src/model/engine_ref.c @@     while (region < n && cfg->grains[region].y < rows)\n        region++; @@     region = n; /* mu over every grain */\n    (void)rows;
rain-first-reject-goes-on @@ rule @@ R8: rain_stop = first_reject rains on past a rejected drop @@ src/model/deposit.c @@             if (stop == FT_RAIN_FIRST_REJECT)\n                return FT_OK; @@             if (stop == FT_RAIN_FIRST_REJECT && drop == 0)\n                return FT_OK;
fast-first-reject @@ fast @@ R14/R8: the fast rain with first_reject rains on past a rejected drop @@ src/model/engine_fast.c @@             if (stop == FT_RAIN_FIRST_REJECT)\n                return FT_OK; @@             if (stop == FT_RAIN_FIRST_REJECT && f->n == 0)\n                return FT_OK;
fast-open-fall @@ fast @@ R14/R7: the rain's fall through open space one row too far @@ src/model/engine_fast.c @@     while (y - 2 > highest) { @@     while (y - 1 > highest) {
fast-stencil @@ fast @@ R14/R9: a vacated cell forgets the grain two rows above @@ src/model/engine_fast.c @@     static const int dy[7] = {1, 1, 2, 2, 2, 0, 0}; @@     static const int dy[7] = {1, 1, 2, 2, 1, 0, 0};
fast-behind-sweep @@ fast @@ R14/R11(d): candidates behind the sweep marked for this sweep @@ src/model/engine_fast.c @@     uint64_t *bits = c > at ? f->now : f->next; @@     uint64_t *bits = f->now;
fast-axis @@ fast @@ R14/R10: the fast pass gives the axis share to the other obstacle @@ src/model/fast_loads.c @@ ft_obstacle_kind ka = obstacle(f, c, x, y, o, o == FT_FAST_A ? -1 : +1, &ta); @@ ft_obstacle_kind ka = obstacle(f, c, x, y, o, o == FT_FAST_A ? +1 : -1, &ta);
fast-row1-order @@ fast @@ R14/R10: incremental loads add row y+1 in the wrong order @@ src/model/fast_loads.c @@         r1[0] = ul;\n        r1[1] = ur; @@         r1[0] = ur;\n        r1[1] = ul;
fast-same-row-stale @@ fast @@ R14/R10: incremental loads read a neighbour's stale same-row share @@ src/model/fast_loads.c @@         if (k[g - 2] == FT_FAST_A) @@         if (1)
fast-mu @@ fast @@ R14/R12: the fast engine forgets falls for mu @@ src/model/engine_fast.c @@                 if (m > 0 && g >= 0) @@                 if (0)
fast-rain-stop @@ fast @@ R14/R8: the fast rain stops with one admissible pair left @@ src/model/engine_fast.c @@ if ((uint64_t)f->n == max_grains || admissible == 0) @@ if ((uint64_t)f->n == max_grains || admissible <= 1)
LIST

# One copy of the sources, configured once: each mutant is the copy with one
# file changed, rebuilt incrementally, and the file restored afterwards.
cp -r "$root/src" "$root/tests" "$root/fuzz" "$root/spec" "$root/CMakeLists.txt" "$work/"
cmake -S "$work" -B "$work/build" -DFRICTRIS_TESTS=ON >/dev/null 2>&1 || { echo "cannot configure"; exit 1; }
survived=0
caught=0
table=""
restore() { cp "$root/$1" "$work/$1" && touch "$work/$1"; }

# mutate FILE TEXT REPL [TEXT REPL ...]: each replacement in turn in the copy.
mutate() {
    local file=$1
    shift
    while [ $# -ge 2 ]; do
        t=$(printf '%b' "$1") r=$(printf '%b' "$2") \
            perl -0pi -e 's/\Q$ENV{t}\E/$ENV{r}/ or die "no match\n"' "$work/$file" 2>/dev/null || return 1
        shift 2
    done
}

# The trajectories whose trace or final map the mutant changed (regenerated
# into $work/out by vectors.cmake), as "COUNT TOTAL NAMES...".  None when the
# generator failed (it writes $work/out only when every vector is written).
trajectory_catches() {
    local total=0 n=0 names=""
    [ -d "$work/out/trajectories" ] || n=-1
    for scene in "$root"/spec/vectors/trajectories/*.scene; do
        name=$(basename "$scene" .scene)
        total=$((total + 1))
        [ "$n" -ge 0 ] || continue
        for ext in csv map; do
            if ! cmp -s "$work/out/trajectories/$name.$ext" "$root/spec/vectors/trajectories/$name.$ext"; then
                n=$((n + 1))
                names="$names $name"
                break
            fi
        done
    done
    [ "$n" -ge 0 ] || n=0
    echo "$n $total$names"
}

# misreading ID RULE: the catch count of the last mutant, into the table.
misreading() {
    local id=$1 rule=$2 n total names
    read -r n total names <<<"$(trajectory_catches)"
    table="$table$id|${rule%%: *}|${rule#*: }|$n|$total|$names"$'\n'
    if [ "$n" -lt "$MIN_CATCH" ]; then
        echo "WEAK     $id: caught by $n of $total trajectories, fewer than $MIN_CATCH"
        survived=$((survived + 1))
    fi
}

us=$'\x1f' # the unit separator: the fields of a line, split
while IFS= read -r line; do
    [ -n "$line" ] || continue
    IFS=$us read -r -a f <<<"${line// @@ /$us}"
    id=${f[0]} class=${f[1]} rule=${f[2]} file=${f[3]}
    if [ $# -gt 0 ] && [[ " $* " != *" $id "* ]]; then continue; fi
    restore "$file"
    if ! mutate "$file" "${f[@]:4}"; then
        echo "ERROR    $id: the text to mutate is no longer in $file"
        survived=$((survived + 1))
        restore "$file"
        continue
    fi
    targets=frictris
    [ "$class" = fast ] && targets="frictris test_fast"
    # shellcheck disable=SC2086
    if ! cmake --build "$work/build" --target $targets -j2 >/dev/null 2>&1; then
        echo "ERROR    $id: the mutant does not build"
        survived=$((survived + 1))
        restore "$file"
        continue
    fi
    if [ "$class" = fast ]; then
        # a mutant may hang (a rain that never stops): 124 is timeout's status
        by=""
        st=0
        timeout 60 "$root/tests/verify.sh" "$work/build/frictris" "$root/spec/vectors" fast >"$work/log" 2>&1 || st=$?
        case $st in 0) ;; 124) by="the vectors with engine = fast (a hang)" ;; *) by="the vectors with engine = fast" ;; esac
        (cd "$work/build/tests" && CK_VERBOSITY=silent timeout 60 ./test_fast) >"$work/log2" 2>&1 ||
            by="${by:+$by and }tests/engines/test_fast.c"
        if [ -z "$by" ]; then
            echo "SURVIVED $id ($rule)"
            survived=$((survived + 1))
        else
            echo "caught   $id ($rule): by $by"
            caught=$((caught + 1))
        fi
        restore "$file"
        continue
    fi
    st=0
    rm -rf "$work/out"
    timeout 60 cmake -DFRICTRIS="$work/build/frictris" -DVECTORS="$root/spec/vectors" -DOUT="$work/out" \
        -DMODE=check -P "$root/tests/vectors.cmake" >"$work/log" 2>&1 || st=$?
    if [ "$st" -eq 0 ]; then
        echo "SURVIVED $id ($rule)"
        survived=$((survived + 1))
    elif [ "$st" -eq 124 ]; then
        echo "caught   $id ($rule): the generator hangs"
        caught=$((caught + 1))
    else
        n=$( (grep -m 1 -o '[0-9]* vector problems' "$work/log" ||
              grep -m 1 -o 'frictris vectors failed ([^)]*)' "$work/log" || echo "failed") |
            sed 's/ problems/ files differ/; s/frictris vectors failed/the generator crashed or failed: status/')
        first=$( (grep -m 1 -E '^ *(differs|generated|committed|SHA256SUMS|not in):' "$work/log" || true) | sed 's/^ *//')
        echo "caught   $id ($rule): $n${first:+, first $first}"
        caught=$((caught + 1))
    fi
    if [ "$class" = misreading ] && [ "$st" -ne 0 ]; then misreading "$id" "$rule"; fi
    restore "$file"
done <<<"$mutations"

# The catch table, and the README's copy of it (between its two markers,
# one row a misreading: | `ID` | RULE | WHAT | N / TOTAL |).
if [ -n "$table" ]; then
    echo "misreadings: trajectories whose NAME.csv or NAME.map the misreading changes"
    printf '  %-22s %-7s %9s  %s\n' misreading rule caught trajectories
    bad_readme=0
    expected=""
    while IFS='|' read -r id rule what n total names; do
        [ -n "$id" ] || continue
        printf '  %-22s %-7s %4s / %-3s %s\n' "$id" "$rule" "$n" "$total" "$names"
        row="| \`$id\` | $rule | $what | $n / $total |"
        expected="$expected$row"$'\n'
        if ! grep -qxF -- "$row" "$readme"; then
            bad_readme=1
        fi
    done <<<"$table"
    if [ $# -eq 0 ]; then
        listed=$(sed -n '/^<!-- misreadings: begin/,/^<!-- misreadings: end/p' "$readme" | grep -c '^| `' || true)
        [ "$listed" -eq "$(printf '%s' "$expected" | grep -c '^|')" ] || bad_readme=1
    fi
    if [ "$bad_readme" -ne 0 ]; then
        echo "ERROR    spec/vectors/README.md's table of misreadings is not the one measured; its rows:"
        printf '%s' "$expected"
        survived=$((survived + 1))
    fi
fi
echo "mutations: $caught caught, $survived survived, broken or weak"
[ "$survived" -eq 0 ]
