#!/usr/bin/env bash
# mutations.sh - do the test vectors pin the rules?  Each mutation below
# changes one rule of spec/MODEL.md in a copy of the sources; the copy is
# built and spec/vectors is regenerated and compared (tests/vectors.cmake).
# Every mutation must make the comparison fail.  A rule shared by both
# engines lives once in src/model/rules.h or rng_internal.h ("both
# engines"); a mutation of the fast engine alone (engine_fast.c,
# fast_loads.c) must be caught by the vectors computed with engine = fast
# or by tests/engines/test_fast.c.  Prints one line per mutation and exits
# 1 if any survived.
#
# Usage: tests/mutations.sh [ID...]   (default: all; `make mutations`)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/frictris-mutations.XXXXXX")
trap 'rm -rf "$work"' EXIT

# One mutation a line: id @@ rule @@ file @@ exact text @@ replacement.
# The first occurrence is replaced; \n in the text stands for a line break.
read -r -d '' mutations <<'LIST' || true
fall-order @@ R7: DL on tails, DR on heads @@ src/model/deposit.c @@ dx = ft_rng_coin(rng) ? -1 : +1; @@ dx = ft_rng_coin(rng) ? +1 : -1;
fall-coin-always @@ R7: a coin even with one open direction @@ src/model/deposit.c @@         if (dl && dr) { @@         if (dl || dr) {
rain-draw-order @@ R8: the orientation drawn before the site @@ src/model/deposit.c @@         uint32_t k = ft_rng_index(rng, row); @@         (void)ft_rng_coin(rng); uint32_t k = ft_rng_index(rng, row);
rain-no-stop-test @@ R8: the saturation test after the draws @@ src/model/deposit.c @@         if (admissible_pairs == 0)\n            return FT_OK; @@         if (admissible_pairs == 0 && ft_rng_coin(rng) >= 0)\n            return FT_OK;
tie @@ R10: a load equal to w_c is not frozen (both engines) @@ src/model/rules.h @@ { return load >= w_c; } @@ { return load > w_c; }
rows-ascending @@ R10: rows evaluated from the bottom (both engines) @@ src/model/rules.h @@     for (int32_t y = H - 1; y >= 0; y--) { @@     for (int32_t y = 0; y < H; y++) {
b-ascending @@ R10: B grains left to right (both engines) @@ src/model/rules.h @@         for (int32_t x = last; x >= first; x -= 2) @@         for (int32_t x = first; x <= last; x += 2)
floor-order @@ R10: FLOOR twice, the rest before s @@ src/model/loads.c @@     if (ea)\n        receive(cfg, loads, a, va); /* a first (it matters for FLOOR twice) */\n    if (eb)\n        receive(cfg, loads, b, vb); @@     if (eb)\n        receive(cfg, loads, b, vb);\n    if (ea)\n        receive(cfg, loads, a, va);
axis @@ R10: the axis share to the other obstacle @@ src/model/loads.c @@     *a = ft_config_obstacle(cfg, x, y, o == FT_A ? FT_DL : FT_DR); @@     *a = ft_config_obstacle(cfg, x, y, o == FT_A ? FT_DR : FT_DL);
walls-always @@ R10: walls effective for slipping grains too (both engines) @@ src/model/rules.h @@     case FT_OBS_WALL_RIGHT: return frozen; @@     case FT_OBS_WALL_RIGHT: return true;
lower-candidate @@ R9: the upper blocker preferred @@ src/model/loads.c @@     if (blocks(cfg, lx, ly, o, x, y)) @@     if (0 && blocks(cfg, lx, ly, o, x, y))
turn-two-free @@ R11(c): 2 free neighbours suffice to turn (both engines) @@ src/model/rules.h @@     return free_neighbours >= 3 && u3 < 0.5; @@     return free_neighbours >= 2 && u3 < 0.5;
outside-not-free @@ R11(c): outside the box blocks a turn @@ src/model/engine_ref.c @@ (c == FT_CELL_EMPTY || c == FT_CELL_NOT_SITE) @@ (c == FT_CELL_EMPTY)
frozen-skips-draws @@ R11(c): no uniforms for a frozen grain @@ src/model/engine_ref.c @@     ft_rng_set_purpose(e->rng, FT_PURPOSE_U1, t, step, (int64_t)i, frozen); @@     if (frozen)\n        return;\n    ft_rng_set_purpose(e->rng, FT_PURPOSE_U1, t, step, (int64_t)i, frozen);
move-stale-loads @@ R11(b): schedule = move reads the start-of-tap loads @@ src/model/engine_ref.c @@     return current_loads(e)->frozen[ @@     return e->loads.frozen[
no-renumber @@ R11(a): grains keep their old numbers @@ src/model/engine_ref.c @@     ft_config_renumber(cfg);\n    size_t n = cfg->n, region = 0; @@     size_t n = cfg->n, region = 0;
mu-no-relax @@ R12: falls do not count for mu @@ src/model/engine_ref.c @@                 if (m > 0)\n                    e->moved[g] = 1; @@                 if (0 && m > 0)\n                    e->moved[g] = 1;
region-third @@ R12: the bottom third, not the quarter (both engines) @@ src/model/rules.h @@ return H / 4 > 1 ? H / 4 : 1; @@ return H / 3 > 1 ? H / 3 : 1;
map-not-relaxed @@ init = map: the map not relaxed first @@ src/model/engine_ref.c @@         relax(e, 0); @@         (void)0;
uniform-int @@ R6: I(n) without rejection (both engines) @@ src/model/rng_internal.h @@     return *k < n; @@     *k %= n; return 1;
scale-2to32 @@ R6: I(n) with floor(2^32 / n) (both engines) @@ src/model/rng_internal.h @@     *k = raw / (UINT32_MAX / n); @@     *k = (uint32_t)(raw / (4294967296ull / n));
u1-not-strict @@ R11(c): u1 <= p_up moves up (both engines) @@ src/model/rules.h @@     *dy = u1 < p_up ? +1 : -1; @@     *dy = u1 <= p_up ? +1 : -1;
coin-not-strict @@ R6: coin() = U() <= 0.5 (both engines) @@ src/model/rng_internal.h @@ static inline int ft_coin_of(uint32_t raw) { return ft_u_of(raw) < 0.5; } @@ static inline int ft_coin_of(uint32_t raw) { return ft_u_of(raw) <= 0.5; }
fast-fall-coin @@ R14/R7: the fast engine's coin reversed @@ src/model/engine_fast.c @@ (ft_rng_coin_quiet(f->rng) ? dl : dr) @@ (ft_rng_coin_quiet(f->rng) ? dr : dl)
fast-stencil @@ R14/R9: a vacated cell forgets the grain two rows above @@ src/model/engine_fast.c @@     static const int dy[7] = {1, 1, 2, 2, 2, 0, 0}; @@     static const int dy[7] = {1, 1, 2, 2, 1, 0, 0};
fast-behind-sweep @@ R14/R11(d): candidates behind the sweep marked for this sweep @@ src/model/engine_fast.c @@     uint64_t *bits = c > at ? f->now : f->next; @@     uint64_t *bits = f->now;
fast-axis @@ R14/R10: the fast pass gives the axis share to the other obstacle @@ src/model/fast_loads.c @@ ft_obstacle_kind ka = obstacle(f, c, x, y, o, o == FT_FAST_A ? -1 : +1, &ta); @@ ft_obstacle_kind ka = obstacle(f, c, x, y, o, o == FT_FAST_A ? +1 : -1, &ta);
fast-row1-order @@ R14/R10: incremental loads add row y+1 in the wrong order @@ src/model/fast_loads.c @@         r1[0] = ul;\n        r1[1] = ur; @@         r1[0] = ur;\n        r1[1] = ul;
fast-same-row-stale @@ R14/R10: incremental loads read a neighbour's stale same-row share @@ src/model/fast_loads.c @@         if (k[g - 2] == FT_FAST_A) @@         if (1)
fast-mu @@ R14/R12: the fast engine forgets falls for mu @@ src/model/engine_fast.c @@                 if (m > 0 && g >= 0) @@                 if (0)
fast-rain-stop @@ R14/R8: the fast rain stops with one admissible pair left @@ src/model/engine_fast.c @@ if ((uint64_t)f->n == max_grains || admissible == 0) @@ if ((uint64_t)f->n == max_grains || admissible <= 1)
LIST

# One copy of the sources, configured once: each mutant is the copy with one
# file changed, rebuilt incrementally, and the file restored afterwards.
cp -r "$root/src" "$root/tests" "$root/fuzz" "$root/spec" "$root/CMakeLists.txt" "$work/"
cmake -S "$work" -B "$work/build" -DFRICTRIS_TESTS=ON >/dev/null 2>&1 || { echo "cannot configure"; exit 1; }
survived=0
caught=0
restore() { cp "$root/$1" "$work/$1" && touch "$work/$1"; }
while IFS= read -r line; do
    [ -n "$line" ] || continue
    id=${line%% @@ *}; rest=${line#* @@ }
    rule=${rest%% @@ *}; rest=${rest#* @@ }
    file=${rest%% @@ *}; rest=${rest#* @@ }
    text=${rest%% @@ *}; repl=${rest#* @@ }
    if [ $# -gt 0 ] && [[ " $* " != *" $id "* ]]; then continue; fi
    restore "$file"
    if ! t=$(printf '%b' "$text") r=$(printf '%b' "$repl") \
        perl -0pi -e 's/\Q$ENV{t}\E/$ENV{r}/ or die "no match\n"' "$work/$file" 2>/dev/null; then
        echo "ERROR    $id: the text to mutate is no longer in $file"
        survived=$((survived + 1))
        restore "$file"
        continue
    fi
    fast=0
    case $file in src/model/engine_fast.c | src/model/fast_loads.c) fast=1 ;; esac
    targets=frictris
    [ $fast -eq 1 ] && targets="frictris test_fast"
    # shellcheck disable=SC2086
    if ! cmake --build "$work/build" --target $targets -j2 >/dev/null 2>&1; then
        echo "ERROR    $id: the mutant does not build"
        survived=$((survived + 1))
        restore "$file"
        continue
    fi
    if [ $fast -eq 1 ]; then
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
    restore "$file"
done <<<"$mutations"
echo "mutations: $caught caught, $survived survived or broken"
[ "$survived" -eq 0 ]
