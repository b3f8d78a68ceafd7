/* engine_fast.c - the fast engine (engine = fast): the same model as the
 * reference engine, computed faster, with byte-identical results
 * (spec/MODEL.md R14; tests/engines/test_fast.c and ctest label `fast` prove
 * the equality on the vectors, the reference files and random scenes, and
 * fuzz/fuzz_dynamics.c on every input).
 *
 * What makes it fast, each permitted by R14's list, each measured by `make
 * bench` (spec/reports/bench/), each with the test that keeps its results:
 *  - a padded grid of cells (engine_fast.h): every neighbour is an offset,
 *    no bounds checks, R9's floor and walls are the margin's cells
 *    (fast_loads.c), and a vacated cell's seven dependants are marked
 *    without tests (the margin holds them) - every differential test;
 *  - what is kept per site (grain number, load, frozen flag, links) by slot
 *    (ft_fast_slot: the sites are even cells), positions in 32 bits: 24
 *    bytes a site at L = 1000 - every differential test;
 *  - R6's MT19937 drawn inline, its outputs tempered in blocks of 624 at
 *    each twist (rng_internal.h) - R6_known_answers_seed_5489,
 *    R6_state_saved_and_restored (a block rebuilt after a restore);
 *  - I(N) of a tap's picks without a division: a divisor made once a tap
 *    (rng_internal.h) - R6_index_divisor, every raw's k against R6's;
 *  - relaxation visits only candidate sites: a grain's stability depends on
 *    seven cells below and beside it (R9), and only a cell that loses its
 *    grain (or whose grain turns) can make a stable grain unstable, since an
 *    arrival only closes sites.  Candidates are visited in site order, and
 *    those found behind the sweep wait for the next sweep, so the falls -
 *    and their coins - come in exactly the order of R11(d)'s full sweeps -
 *    R14_fast_equals_ref_on_random_scenes, _on_larger_boxes;
 *  - a falling grain is held in hand: nothing of it is written until it
 *    stops (fall()); the rain's grains fall through open space as coins
 *    alone, branch-free (rules.h's ft_rule_fall_dx, R7's way for both
 *    engines), reading no cell (fall_in_open()) -
 *    R14_fast_rain_equals_ref_rain;
 *  - the loads (fast_loads.c) walk the grid in R10's order with R10's
 *    rules; schedule = tap computes the loads alone, and schedule = move
 *    keeps who gives what to whom (ft_fast_keep_links) and recomputes only
 *    the loads downstream of a change - R14_incremental_loads_equal_the_
 *    full_pass, after every changing step;
 *  - mu's bookkeeping happens only when mu is recorded -
 *    R14_fast_refuses_hooks_and_computes_only_what_is_recorded.
 * The decisions of a tap are rules.h's, as the reference engine's are. */
#include "engine_fast.h"

#include "engine.h"
#include "model_internal.h"
#include "rng_internal.h"
#include "rules.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- grid */

void ft_fast_free(ft_fast *f)
{
    if (f == NULL)
        return;
    ft_rng_free(f->rng);
    free(f->cell);
    free(f->gid);
    free(f->pos);
    free(f->now);
    free(f->next);
    free(f->grain_frozen);
    free(f->moved);
    free(f->load);
    free(f->frozen);
    free(f->dirty);
    free(f->out_a);
    free(f->out_b);
    free(f->sh_a);
    free(f->sh_b);
    free(f->kind_a);
    free(f->kind_b);
    free(f->geo);
    free(f);
}

/* The grid's arrays: FT_OK or FT_ERR_NOMEM. */
static ft_error allocate(ft_fast *f, size_t sites)
{
    size_t per_grain = sites ? sites : 1;
    f->cell = malloc(f->cells);
    f->gid = malloc(f->slots * sizeof *f->gid);
    f->pos = malloc(per_grain * sizeof *f->pos);
    f->now = calloc(f->words, sizeof *f->now);
    f->next = calloc(f->words, sizeof *f->next);
    f->load = calloc(f->slots, sizeof *f->load);
    f->frozen = calloc(f->slots, 1);
    f->grain_frozen = calloc(per_grain, 1);
    f->moved = calloc(per_grain, 1);
    bool ok = f->cell && f->gid && f->pos && f->now && f->next && f->load && f->frozen &&
              f->grain_frozen && f->moved;
    return ok ? FT_OK : FT_ERR_NOMEM;
}

ft_error ft_fast_keep_links(ft_fast *f)
{
    if (f->out_a != NULL)
        return FT_OK;
    f->dirty = calloc(f->words, sizeof *f->dirty);
    f->out_a = malloc(f->slots * sizeof *f->out_a);
    f->out_b = malloc(f->slots * sizeof *f->out_b);
    f->sh_a = calloc(f->slots, sizeof *f->sh_a);
    f->sh_b = calloc(f->slots, sizeof *f->sh_b);
    f->kind_a = calloc(f->slots, 1);
    f->kind_b = calloc(f->slots, 1);
    f->geo = calloc(f->words, sizeof *f->geo);
    if (!(f->dirty && f->out_a && f->out_b && f->sh_a && f->sh_b && f->kind_a && f->kind_b &&
          f->geo)) {
        free(f->dirty), free(f->out_a), free(f->out_b), free(f->sh_a), free(f->sh_b);
        free(f->kind_a), free(f->kind_b), free(f->geo);
        f->dirty = f->geo = NULL, f->out_a = f->out_b = NULL, f->sh_a = f->sh_b = NULL;
        f->kind_a = f->kind_b = NULL;
        return FT_ERR_NOMEM;
    }
    for (size_t k = 0; k < f->slots; k++)
        f->out_a[k] = f->out_b[k] = FT_FAST_NONE;
    f->loads_valid = false; /* the links are made by the next full pass */
    return FT_OK;
}

ft_error ft_fast_new(int32_t L, int32_t H, uint32_t seed, ft_fast **out)
{
    *out = NULL;
    size_t sites = 0;
    ft_error err = ft_config_check_box(L, H, &sites);
    if (err != FT_OK)
        return err;
    ft_fast *f = calloc(1, sizeof *f);
    if (f == NULL)
        return FT_ERR_NOMEM;
    f->L = L;
    f->H = H;
    f->stride = (size_t)(2 * L - 1 + 2 * FT_FAST_PAD);
    f->cells = f->stride * (size_t)(H + 2 * FT_FAST_PAD);
    f->slots = (f->cells + 1) / 2; /* the even cells, which hold the sites */
    if (f->cells > UINT32_MAX) {   /* pos holds cells in 32 bits: never, by R1's caps */
        free(f);
        return FT_ERR_SIZE;
    }
    f->UL = (ptrdiff_t)f->stride - 1;
    f->UR = (ptrdiff_t)f->stride + 1;
    f->DL = -(ptrdiff_t)f->stride - 1;
    f->DR = -(ptrdiff_t)f->stride + 1;
    f->words = (f->cells + 63) / 64;
    err = ft_rng_new(seed, &f->rng);
    if (err == FT_OK)
        err = allocate(f, sites);
    if (err != FT_OK) {
        ft_fast_free(f);
        return err;
    }
    for (size_t c = 0; c < f->cells; c++) {
        f->cell[c] = ft_is_site(L, H, ft_fast_x(f, c), ft_fast_y(f, c)) ? FT_FAST_EMPTY
                                                                        : FT_FAST_OUT;
    }
    for (size_t k = 0; k < f->slots; k++)
        f->gid[k] = -1;
    f->dirty_max = FT_FAST_NONE;
    *out = f;
    return FT_OK;
}

/* R4, for a grain of orientation o on cell c that is empty (the grain
 * itself, if it stands next to c, must have been lifted first). */
static inline bool admits(const ft_fast *f, size_t c, uint8_t o)
{
    if (f->cell[c] != FT_FAST_EMPTY)
        return false;
    ptrdiff_t a1 = o == FT_FAST_A ? f->UR : f->UL, a2 = o == FT_FAST_A ? f->DL : f->DR;
    return f->cell[(size_t)((ptrdiff_t)c + a1)] != o && f->cell[(size_t)((ptrdiff_t)c + a2)] != o;
}

/* A cell lost its grain (or its grain turned): the grains whose stability
 * it decides (offsets (-1,1), (1,1), (-2,2), (2,2), (0,2), (-2,0), (2,0))
 * become candidates: in this sweep if they come after `at` in site order,
 * else in the next. */
static inline void mark(ft_fast *f, size_t c, size_t at)
{
    uint64_t *bits = c > at ? f->now : f->next;
    bits[c >> 6] |= 1ull << (c & 63);
}

static inline void vacated(ft_fast *f, size_t c, size_t at)
{
    /* c is a site, so the seven cells are within the margin of two; one
     * outside the box is marked too, and relax() passes over it as it
     * passes over an empty site (marking it costs less than testing it) */
    ptrdiff_t s = (ptrdiff_t)f->stride;
    static const int dx[7] = {-1, 1, -2, 2, 0, -2, 2};
    static const int dy[7] = {1, 1, 2, 2, 2, 0, 0};
    for (int k = 0; k < 7; k++)
        mark(f, (size_t)((ptrdiff_t)c + dy[k] * s + dx[k]), at);
}

static inline void move_grain(ft_fast *f, size_t from, size_t to)
{
    int32_t g = f->gid[ft_fast_slot(from)];
    f->cell[to] = f->cell[from];
    f->gid[ft_fast_slot(to)] = g;
    f->cell[from] = FT_FAST_EMPTY;
    f->gid[ft_fast_slot(from)] = -1;
    f->pos[g] = (uint32_t)to;
}

/* R7 for the grain on cell c; returns its final cell.  `at` is the sweep's
 * position; NO_MARKS (the rain, whose packing is relaxed by construction,
 * R8) marks no candidates.  The grain is held in hand while it falls: its
 * cell is empty (it never blocks itself, R7) and nothing of it is written
 * until it stops, so that a step through open space is two reads of R4's
 * cells and, where both ways are open, one coin. */
#define NO_MARKS (SIZE_MAX - 1)
static size_t fall(ft_fast *f, size_t c, size_t at, size_t *moves)
{
    const uint8_t o = f->cell[c];
    const size_t from = c;
    const ptrdiff_t DL = f->DL, DR = f->DR;
    size_t m = 0;
    f->cell[c] = FT_FAST_EMPTY; /* lift the grain */
    for (;;) {
        size_t dl = (size_t)((ptrdiff_t)c + DL), dr = (size_t)((ptrdiff_t)c + DR);
        bool l = admits(f, dl, o), r = admits(f, dr, o);
        if (!l && !r)
            break;
        size_t to = l && r ? (size_t)((ptrdiff_t)c - (ptrdiff_t)f->stride +
                                      ft_rule_fall_dx(ft_rng_coin_quiet(f->rng)))
                    : l    ? dl
                           : dr;
        if (at != NO_MARKS)
            vacated(f, c, at);
        m++;
        c = to;
    }
    f->cell[c] = o;
    if (c != from) {
        int32_t g = f->gid[ft_fast_slot(from)];
        f->gid[ft_fast_slot(from)] = -1;
        f->gid[ft_fast_slot(c)] = g;
        f->pos[g] = (uint32_t)c;
    }
    *moves += m;
    return c;
}

/* R11(d) over the candidates: sweeps in site order until one moves nothing. */
static size_t relax(ft_fast *f)
{
    size_t total = 0;
    for (;;) {
        size_t moves = 0;
        for (size_t w = 0; w < f->words; w++) {
            while (f->now[w] != 0) {
                int b = __builtin_ctzll(f->now[w]);
                f->now[w] &= f->now[w] - 1;
                size_t c = w * 64 + (size_t)b;
                if (!ft_fast_is_grain(f->cell[c]))
                    continue;
                int32_t g = f->gid[ft_fast_slot(c)];
                size_t m = 0;
                (void)fall(f, c, c, &m);
                if (m > 0 && g >= 0)
                    f->moved[g] = 1;
                moves += m;
            }
        }
        total += moves;
        /* the next sweep: the candidates left behind this one */
        uint64_t *t = f->now;
        f->now = f->next;
        f->next = t;
        if (moves == 0) {
            memset(f->now, 0, f->words * sizeof *f->now);
            f->stats.fall_steps += total;
            return total;
        }
    }
}

/* ------------------------------------------------------ configurations */

ft_error ft_fast_place(ft_fast *f, int32_t x, int32_t y, ft_orient o)
{
    if (!ft_is_site(f->L, f->H, x, y))
        return FT_ERR_NOT_SITE;
    size_t c = ft_fast_cell(f, x, y);
    if (f->cell[c] != FT_FAST_EMPTY)
        return FT_ERR_OCCUPIED;
    f->cell[c] = o == FT_A ? FT_FAST_A : FT_FAST_B;
    f->gid[ft_fast_slot(c)] = (int32_t)f->n;
    f->pos[f->n++] = (uint32_t)c;
    f->loads_valid = false;
    return FT_OK;
}

/* R8 with this engine's view of the stream: the same draws as
 * ft_deposit_rain.  The stopping test keeps a count of the admissible (site
 * of the top row, orientation) pairs, updated where a drop changed the top
 * two rows (deposit.c says why that suffices). */
static int top_pairs(const ft_fast *f, int32_t x)
{
    if (x < 0 || x > 2 * f->L - 2)
        return 0;
    size_t c = ft_fast_cell(f, x, f->H - 1);
    return admits(f, c, FT_FAST_A) + admits(f, c, FT_FAST_B);
}

/* R7 for a grain of the rain held in hand on the empty cell c, through open
 * space: while every cell R4 reads for a step from row y (rows y - 2 to y)
 * is above the highest grain, a way down is open exactly where it stays in
 * the box, so a step is a coin where both are (DL on true, as fall()), and
 * nothing else: no cell is read or written.  Returns the cell where the
 * grain comes within reach of the pile (fall() goes on from there). */
static size_t fall_in_open(ft_fast *f, size_t c, int32_t highest)
{
    int32_t x = ft_fast_x(f, c), y = ft_fast_y(f, c), xmax = 2 * f->L - 2, y0 = y;
    while (y - 2 > highest) {
        bool l = x > 0, r = x < xmax;
        if (!l && !r)
            break;
        x += l && r ? ft_rule_fall_dx(ft_rng_coin_quiet(f->rng)) : l ? -1 : 1;
        y--;
    }
    f->stats.rain_steps += (uint64_t)(y0 - y);
    return ft_fast_cell(f, x, y);
}

ft_error ft_fast_rain(ft_fast *f, uint64_t max_grains, ft_rain_stop stop)
{
    int32_t highest = -1; /* the highest row that holds a grain */
    for (size_t i = 0; i < f->n; i++)
        if (ft_fast_y(f, f->pos[i]) > highest)
            highest = ft_fast_y(f, f->pos[i]);
    int32_t y = f->H - 1, first = y & 1;
    uint32_t row = (uint32_t)(y & 1 ? f->L - 1 : f->L);
    size_t admissible = 0;
    for (int32_t x = first; x <= 2 * f->L - 2; x += 2)
        admissible += (size_t)top_pairs(f, x);
    for (;;) {
        if ((uint64_t)f->n == max_grains || admissible == 0)
            return FT_OK;
        uint32_t k = ft_rng_index_quiet(f->rng, row);
        uint8_t o = ft_rng_coin_quiet(f->rng) ? FT_FAST_A : FT_FAST_B;
        int32_t x = (int32_t)(2 * k) + first;
        size_t c = ft_fast_cell(f, x, y);
        if (!admits(f, c, o)) {
            if (stop == FT_RAIN_FIRST_REJECT)
                return FT_OK; /* R8: rain_stop = first_reject, after its two draws */
            continue;
        }
        /* the pairs of the top sites this drop can change: its own site and
         * the two beside it (their DL or DR is where it may fall) */
        int before = top_pairs(f, x - 2) + top_pairs(f, x) + top_pairs(f, x + 2);
        c = fall_in_open(f, c, highest);
        f->cell[c] = o;
        f->gid[ft_fast_slot(c)] = (int32_t)f->n;
        f->pos[f->n++] = (uint32_t)c;
        size_t m = 0;
        c = fall(f, c, NO_MARKS, &m);
        f->stats.rain_steps += m;
        if (ft_fast_y(f, c) > highest)
            highest = ft_fast_y(f, c);
        int after = top_pairs(f, x - 2) + top_pairs(f, x) + top_pairs(f, x + 2);
        admissible = admissible - (size_t)before + (size_t)after;
    }
}

void ft_fast_fill_config(const ft_fast *f, ft_config *cfg)
{
    /* No allocation: the box has room for every site. */
    for (size_t i = 0; i < cfg->n; i++)
        cfg->grain_at[ft_site_index(cfg->L, cfg->grains[i].x, cfg->grains[i].y)] = -1;
    cfg->n = 0;
    for (int32_t y = 0; y < f->H; y++) {
        size_t c = ft_fast_cell(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c += 2)
            if (ft_fast_is_grain(f->cell[c]))
                (void)ft_config_place_unchecked(cfg, x, y, f->cell[c] == FT_FAST_A ? FT_A : FT_B);
    }
}

ft_error ft_fast_from_config(ft_fast *f, const ft_config *cfg)
{
    for (size_t i = 0; i < cfg->n; i++) {
        ft_grain g = cfg->grains[i];
        ft_error err = ft_fast_place(f, g.x, g.y, g.o);
        if (err != FT_OK)
            return err;
    }
    return FT_OK;
}

/* R11(d) for a configuration as given (init = map): every grain a
 * candidate; grains keep the numbers they were placed with. */
void ft_fast_relax_all(ft_fast *f)
{
    for (size_t i = 0; i < f->n; i++)
        f->now[f->pos[i] >> 6] |= 1ull << (f->pos[i] & 63);
    if (relax(f) > 0)
        f->loads_valid = false;
}

void ft_fast_clear_candidates(ft_fast *f)
{
    memset(f->now, 0, f->words * sizeof *f->now);
    memset(f->next, 0, f->words * sizeof *f->next);
}

/* R11(a): numbers in site order.  Returns the grains of the bottom region
 * (they come first). */
static size_t renumber(ft_fast *f, int32_t region_rows)
{
    size_t i = 0, in_region = 0;
    for (int32_t y = 0; y < f->H; y++) {
        size_t c = ft_fast_cell(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c += 2)
            if (ft_fast_is_grain(f->cell[c])) {
                f->gid[ft_fast_slot(c)] = (int32_t)i;
                f->pos[i++] = (uint32_t)c;
            }
        if (y == region_rows - 1)
            in_region = i;
    }
    return region_rows >= f->H ? i : in_region;
}

/* ----------------------------------------------------------------- tap */

/* R11(c): the free neighbour positions of cell c: not a grain (an empty
 * site, or outside the box). */
static inline int free_around(const ft_fast *f, size_t c)
{
    const uint8_t *k = f->cell;
    return !ft_fast_is_grain(k[(size_t)((ptrdiff_t)c + f->UL)]) +
           !ft_fast_is_grain(k[(size_t)((ptrdiff_t)c + f->UR)]) +
           !ft_fast_is_grain(k[(size_t)((ptrdiff_t)c + f->DL)]) +
           !ft_fast_is_grain(k[(size_t)((ptrdiff_t)c + f->DR)]);
}

size_t ft_fast_tap_begin(ft_fast *f, const ft_fast_params *p)
{
    f->tap = *p;
    f->tap_changed = false;
    /* (a) grains in site order, the bottom region's first */
    f->tap_region = renumber(f, ft_rule_region_rows(f->H));
    if (f->n > 0)
        f->pick = ft_index_divisor_of((uint32_t)f->n);
    if (p->track_moves)
        memset(f->moved, 0, f->n);
    /* (b) schedule = tap: frozen fixed by the loads at the start of the tap */
    if (!isinf(p->w_c) && !p->move_schedule) {
        if (!f->loads_valid)
            ft_fast_compute_loads(f, p->w_c, p->q);
        for (size_t i = 0; i < f->n; i++)
            f->grain_frozen[i] = f->frozen[ft_fast_slot(f->pos[i])];
    }
    return f->n;
}

/* R11(b) for grain i, drawn now: schedule = move reads the loads of the
 * configuration as it stands, brought up to date first. */
static inline bool frozen_now(ft_fast *f, size_t i)
{
    const ft_fast_params *p = &f->tap;
    if (isinf(p->w_c))
        return false; /* R13 */
    if (!p->move_schedule)
        return f->grain_frozen[i];
    if (!f->loads_valid)
        ft_fast_compute_loads(f, p->w_c, p->q);
    else
        ft_fast_update_loads(f, p->w_c, p->q);
    return f->frozen[ft_fast_slot(f->pos[i])];
}

/* The turn of R11(c) on cell c, where R4 admits the other orientation. */
static inline bool turn(ft_fast *f, size_t c, double u3)
{
    uint8_t other = f->cell[c] == FT_FAST_A ? FT_FAST_B : FT_FAST_A;
    if (!ft_rule_turns(free_around(f, c), u3))
        return false;
    ptrdiff_t a1 = other == FT_FAST_A ? f->UR : f->UL, a2 = other == FT_FAST_A ? f->DL : f->DR;
    if (f->cell[(size_t)((ptrdiff_t)c + a1)] == other ||
        f->cell[(size_t)((ptrdiff_t)c + a2)] == other)
        return false;
    f->cell[c] = other;
    vacated(f, c, SIZE_MAX);
    f->now[c >> 6] |= 1ull << (c & 63);
    return true;
}

/* R11(c): one excitation step; returns whether its grain moved or turned.
 * Inlined into the tap's loop (a call per step costs about a tenth of it). */
static inline __attribute__((always_inline)) bool step(ft_fast *f)
{
    const ft_fast_params *p = &f->tap;
    size_t i = ft_rng_index_quiet_d(f->rng, &f->pick); /* I(N), R11(c) */
    bool frozen = frozen_now(f, i);
    double u1 = ft_rng_uniform_quiet(f->rng), u2 = ft_rng_uniform_quiet(f->rng),
           u3 = ft_rng_uniform_quiet(f->rng);
    if (frozen)
        return false;
    size_t c = f->pos[i], before = c;
    uint8_t o = f->cell[c];
    int32_t dx, dy;
    ft_rule_target(u1, u2, p->p_up, &dx, &dy);
    size_t t = (size_t)((ptrdiff_t)c + dy * (ptrdiff_t)f->stride + dx);
    f->cell[c] = FT_FAST_EMPTY; /* lift: the grain does not block its own target */
    bool go = admits(f, t, o);
    f->cell[c] = o;
    bool incremental = !isinf(p->w_c) && p->move_schedule && f->loads_valid && f->out_a != NULL;
    if (go) {
        if (incremental)
            ft_fast_loads_left(f, c);
        move_grain(f, c, t);
        vacated(f, c, SIZE_MAX);
        f->now[t >> 6] |= 1ull << (t & 63); /* it may hang in the air */
        c = t;
    }
    bool turned = turn(f, c, u3);
    if (!go && !turned)
        return false;
    if (p->track_moves)
        f->moved[i] = 1;
    f->tap_changed = true;
    f->stats.changes++;
    if (incremental) {
        /* the grains whose obstacles changed, around the grain's old and
         * new sites; their loads are redone at the next pick */
        ft_fast_loads_around(f, c);
        if (go)
            ft_fast_loads_around(f, before);
        f->totals_valid = false;
    } else {
        f->loads_valid = false;
    }
    return true;
}

bool ft_fast_tap_step(ft_fast *f) { return step(f); }

void ft_fast_tap_end(ft_fast *f, size_t *in_region, size_t *moved)
{
    if (f->tap_changed) {
        /* (d) candidates marked "next" during the excitation belong to the
         * first sweep too: nothing has been swept yet */
        for (size_t w = 0; w < f->words; w++) {
            f->now[w] |= f->next[w];
            f->next[w] = 0;
        }
        if (relax(f) > 0)
            f->loads_valid = false;
    }
    size_t mobile = 0, pile = 0;
    for (size_t i = 0; f->tap.track_moves && i < f->tap_region; i++)
        mobile += f->moved[i];
    /* R12's mu_pile: the moved flags of every grain */
    for (size_t i = 0; f->tap.track_pile && i < f->n; i++)
        pile += f->moved[i];
    *in_region = f->tap_region;
    *moved = mobile;
    f->tap_moved_pile = pile;
}

void ft_fast_tap(ft_fast *f, const ft_fast_params *p, size_t *in_region, size_t *moved)
{
    size_t n = ft_fast_tap_begin(f, p);
    for (size_t k = 0; k < n; k++)
        (void)step(f);
    ft_fast_tap_end(f, in_region, moved);
}

size_t ft_fast_count(const ft_fast *f) { return f->n; }
size_t ft_fast_moved_pile(const ft_fast *f) { return f->tap_moved_pile; }
ft_fast_stats ft_fast_get_stats(const ft_fast *f) { return f->stats; }

double ft_fast_bottom_density(const ft_fast *f)
{
    int32_t rows = ft_rule_region_rows(f->H);
    size_t grains = 0;
    for (int32_t y = 0; y < rows; y++) {
        size_t c = ft_fast_cell(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c += 2)
            grains += ft_fast_is_grain(f->cell[c]);
    }
    return (double)grains / (double)ft_rule_region_sites(f->L, f->H);
}

/* ----------------------------------------------------- the engine (sim) */

/* The engine as sim.c sees it: the grid, and a configuration and loads by
 * site that are copies of the grid's, made when asked for. */
typedef struct fast_engine {
    ft_fast *f;
    ft_params p;
    ft_config *cfg;
    ft_loads loads;
    bool loads_copied; /* loads holds the grid's current loads */
    bool cfg_stale;    /* cfg must be rebuilt from the grid */
} fast_engine;

static void fast_destroy(void *state)
{
    fast_engine *e = state;
    if (e == NULL)
        return;
    ft_fast_free(e->f);
    ft_config_free(e->cfg);
    ft_loads_clear(&e->loads);
    free(e);
}

/* The initial packing on the grid, with the same draws as the reference
 * path's. */
static ft_error fast_start(fast_engine *e, const ft_config *initial)
{
    ft_error err = ft_fast_new(e->p.width, e->p.height, e->p.seed, &e->f);
    if (err != FT_OK)
        return err;
    switch (e->p.init) {
    case FT_INIT_RAIN: err = ft_fast_rain(e->f, e->p.max_grains, e->p.rain_stop); break;
    case FT_INIT_GROUND:
        for (int32_t y = 0; y < e->p.height; y++)
            for (int32_t x = y & 1; x <= 2 * e->p.width - 2; x += 2)
                (void)ft_fast_place(e->f, x, y, (y & 1) ? FT_B : FT_A);
        break;
    case FT_INIT_MAP:
        err = ft_fast_from_config(e->f, initial);
        if (err == FT_OK)
            ft_fast_relax_all(e->f);
        break;
    }
    ft_fast_clear_candidates(e->f);
    return err;
}

static ft_error fast_create(const ft_params *p, const ft_config *initial,
                            const ft_sim_options *options, void **state)
{
    (void)options; /* sim.c refused what this engine does not support */
    *state = NULL;
    fast_engine *e = calloc(1, sizeof *e);
    if (e == NULL)
        return FT_ERR_NOMEM;
    e->p = *p;
    e->cfg_stale = true;
    ft_error err = fast_start(e, initial);
    if (err == FT_OK && p->schedule == FT_SCHEDULE_MOVE && !isinf(p->w_c))
        err = ft_fast_keep_links(e->f); /* the incremental loads of schedule = move */
    if (err == FT_OK)                   /* a box for the configuration's copy, and loads by site */
        err = ft_config_new(p->width, p->height, &e->cfg);
    if (err == FT_OK)
        err = ft_loads_init(&e->loads, e->cfg);
    if (err != FT_OK) {
        fast_destroy(e);
        return err;
    }
    *state = e;
    return FT_OK;
}

static void fast_tap(void *state, uint64_t t, size_t *in_region, size_t *moved, size_t *moved_pile)
{
    (void)t;
    fast_engine *e = state;
    bool pile = (e->p.record & FT_REC_MU_PILE) != 0;
    ft_fast_params fp = {e->p.w_c,
                         e->p.q,
                         e->p.p_up,
                         e->p.schedule == FT_SCHEDULE_MOVE,
                         (e->p.record & FT_REC_MU) != 0 || pile,
                         pile};
    ft_fast_tap(e->f, &fp, in_region, moved);
    *moved_pile = ft_fast_moved_pile(e->f);
    e->cfg_stale = true;
    e->loads_copied = false;
}

static size_t fast_grain_count(const void *state) { return ((const fast_engine *)state)->f->n; }

static double fast_bottom_density(const void *state)
{
    return ft_fast_bottom_density(((const fast_engine *)state)->f);
}

static const ft_totals *fast_totals(void *state)
{
    fast_engine *e = state;
    if (!ft_fast_loads_valid(e->f)) {
        ft_fast_compute_loads(e->f, e->p.w_c, e->p.q);
        e->loads_copied = false;
    }
    return ft_fast_totals(e->f);
}

static const ft_loads *fast_loads(void *state)
{
    fast_engine *e = state;
    if (!ft_fast_loads_valid(e->f) || !e->loads_copied) {
        (void)fast_totals(e);
        ft_fast_loads_by_site(e->f, &e->loads);
        e->loads_copied = true;
    }
    return &e->loads;
}

static const ft_config *fast_config(void *state)
{
    fast_engine *e = state;
    if (e->cfg_stale) {
        ft_fast_fill_config(e->f, e->cfg);
        e->cfg_stale = false;
    }
    return e->cfg;
}

static ft_rng *fast_rng(void *state) { return ((fast_engine *)state)->f->rng; }

static uint64_t fast_load_passes(const void *state)
{
    return ft_fast_load_passes(((const fast_engine *)state)->f);
}

static ft_error fast_set_hook(void *state, ft_step_hook fn, void *ctx)
{
    (void)state;
    (void)ctx;
    return fn == NULL ? FT_OK : FT_ERR_UNSUPPORTED; /* no steps to show */
}

/* R10 on the grid for a configuration as it stands: the same bits as
 * ft_loads_compute. */
static ft_error fast_loads_of(const ft_params *p, const ft_sim_options *options,
                              const ft_config *cfg, ft_loads *loads)
{
    (void)options;
    ft_fast *f = NULL;
    ft_error err = ft_fast_new(cfg->L, cfg->H, 1, &f);
    if (err == FT_OK)
        err = ft_fast_from_config(f, cfg);
    if (err == FT_OK) {
        ft_fast_compute_loads(f, p->w_c, p->q);
        ft_fast_loads_by_site(f, loads);
    }
    ft_fast_free(f);
    return err;
}

const ft_engine_ops ft_engine_fast = {
    fast_create, fast_destroy, fast_tap, fast_grain_count, fast_bottom_density, fast_totals,
    fast_loads,  fast_config,  fast_rng, fast_load_passes, fast_set_hook,       fast_loads_of,
};
