/* fast_loads.c - R10 on the fast engine's grid (engine_fast.h): a full pass
 * in R10's order, and for schedule = move the incremental updates that
 * recompute only the loads a change can have changed.
 *
 * Both add the same shares in the same order as the reference path
 * (loads.c), with the same rules (rules.h): the same roundings, so the same
 * bits (tests/engines/test_fast.c compares every update with a full pass). */
#include "engine_fast.h"
#include "rules.h"

#include <string.h>

/* R9: the obstacle of the grain on c (at x, y, orientation o) towards d
 * (dx = -1 for DL, +1 for DR); *to receives the obstacle grain's cell. */
static inline ft_obstacle_kind obstacle(const ft_fast *f, size_t c, int32_t x, int32_t y, uint8_t o,
                                        int dx, size_t *to)
{
    *to = 0;
    (void)x;
    /* R9: the floor under row 0, else a wall beside the box: exactly where
     * the cell below is outside the box (the grid's margin holds
     * FT_FAST_OUT), so one read decides the three */
    size_t t = (size_t)((ptrdiff_t)c + (dx < 0 ? f->DL : f->DR));
    uint8_t k = f->cell[t];
    if (k == FT_FAST_OUT)
        return y == 0 ? FT_OBS_FLOOR : dx < 0 ? FT_OBS_WALL_LEFT : FT_OBS_WALL_RIGHT;
    if (ft_fast_is_grain(k)) {
        *to = t;
        return FT_OBS_GRAIN;
    }
    /* T is inadmissible for o when an o-grain stands at one of its o-axis
     * neighbours: the lower one first; the upper one may be the grain
     * itself, which never counts. */
    size_t lower = (size_t)((ptrdiff_t)t + (o == FT_FAST_A ? f->DL : f->DR));
    size_t upper = (size_t)((ptrdiff_t)t + (o == FT_FAST_A ? f->UR : f->UL));
    if (f->cell[lower] == o) {
        *to = lower;
        return FT_OBS_GRAIN;
    }
    if (upper != c && f->cell[upper] == o) {
        *to = upper;
        return FT_OBS_GRAIN;
    }
    return FT_OBS_NONE;
}

static inline void receive(ft_fast *f, ft_obstacle_kind kind, size_t cell, double v)
{
    switch (kind) {
    case FT_OBS_FLOOR: f->totals.F += v; break;
    case FT_OBS_WALL_LEFT: f->totals.WL += v; break;
    case FT_OBS_WALL_RIGHT: f->totals.WR += v; break;
    case FT_OBS_GRAIN: f->load[ft_fast_slot(cell)] += v; break;
    case FT_OBS_NONE: break; /* never reached: NONE is not effective */
    }
}

/* The two obstacles of the grain on c at (x, y), a in its axis direction
 * (DL for A, DR for B). */
static inline void obstacles(const ft_fast *f, size_t c, int32_t x, int32_t y, ft_obstacle_kind *ka,
                             size_t *ta, ft_obstacle_kind *kb, size_t *tb)
{
    uint8_t o = f->cell[c];
    *ka = obstacle(f, c, x, y, o, o == FT_FAST_A ? -1 : +1, ta);
    *kb = obstacle(f, c, x, y, o, o == FT_FAST_A ? +1 : -1, tb);
}

/* Records what grain c gives to whom, for the incremental updates. */
static inline void remember(ft_fast *f, size_t c, ft_obstacle_kind ka, size_t ta,
                            ft_obstacle_kind kb, size_t tb, double va, double vb)
{
    f->out_a[ft_fast_slot(c)] = ka == FT_OBS_GRAIN ? ta : FT_FAST_NONE;
    f->out_b[ft_fast_slot(c)] = kb == FT_OBS_GRAIN ? tb : FT_FAST_NONE;
    f->kind_a[ft_fast_slot(c)] = (uint8_t)ka;
    f->kind_b[ft_fast_slot(c)] = (uint8_t)kb;
    f->sh_a[ft_fast_slot(c)] = va;
    f->sh_b[ft_fast_slot(c)] = vb;
}

/* One grain's turn in R10, as loads.c's give(). */
static inline void give(ft_fast *f, size_t c, int32_t x, int32_t y, double w_c, double q)
{
    double load = f->load[ft_fast_slot(c)];
    bool frozen = ft_rule_frozen(load, w_c);
    f->frozen[ft_fast_slot(c)] = frozen;
    f->totals.n_frozen += frozen;
    uint8_t o = f->cell[c];
    size_t ta, tb;
    ft_obstacle_kind ka = obstacle(f, c, x, y, o, o == FT_FAST_A ? -1 : +1, &ta);
    ft_obstacle_kind kb = obstacle(f, c, x, y, o, o == FT_FAST_A ? +1 : -1, &tb);
    bool ea = ft_rule_effective(ka, frozen), eb = ft_rule_effective(kb, frozen);
    double va, vb;
    if (ft_rule_shares(load, q, ea, eb, &va, &vb)) {
        if (ea)
            receive(f, ka, ta, va); /* a first (it matters for FLOOR twice) */
        if (eb)
            receive(f, kb, tb, vb);
    } else {
        f->totals.U += load;
    }
    if (f->out_a != NULL) /* schedule = move's links */
        remember(f, c, ka, ta, kb, tb, va, vb);
}

/* A full pass of R10 on the grid. */
typedef struct full_pass {
    ft_fast *f;
    double w_c, q;
} full_pass;

static inline void visit_give(void *ctx, int32_t x, int32_t y, ft_orient o)
{
    full_pass *p = ctx;
    size_t c = ft_fast_cell(p->f, x, y);
    if (p->f->cell[c] == (o == FT_A ? FT_FAST_A : FT_FAST_B))
        give(p->f, c, x, y, p->w_c, p->q);
}

void ft_fast_compute_loads(ft_fast *f, double w_c, double q)
{
    bool links = f->out_a != NULL;
    if (links && f->dirty_max != FT_FAST_NONE) { /* a full pass supersedes pending updates */
        memset(f->dirty, 0, f->words * sizeof *f->dirty);
        memset(f->geo, 0, f->words * sizeof *f->geo);
        f->dirty_max = FT_FAST_NONE;
    }
    f->totals = (ft_totals){0.0, 0.0, 0.0, 0.0, 0};
    for (int32_t y = 0; y < f->H; y++) {
        size_t c0 = ft_fast_cell(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c0 += 2) {
            f->load[ft_fast_slot(c0)] = ft_fast_is_grain(f->cell[c0]) ? 1.0 : 0.0;
            f->frozen[ft_fast_slot(c0)] = 0;
            if (links)
                f->out_a[ft_fast_slot(c0)] = f->out_b[ft_fast_slot(c0)] = FT_FAST_NONE;
        }
    }
    full_pass p = {f, w_c, q};
    ft_rule_order(f->L, f->H, visit_give, &p);
    f->loads_valid = true;
    f->totals_valid = true;
    f->load_passes++;
}

/* ---------------------------------------------- incremental loads (move) */

static inline bool test_bit(const uint64_t *b, size_t c) { return (b[c >> 6] >> (c & 63)) & 1u; }
static inline void set_bit(uint64_t *b, size_t c) { b[c >> 6] |= 1ull << (c & 63); }
static inline void clear_bit(uint64_t *b, size_t c) { b[c >> 6] &= ~(1ull << (c & 63)); }

/* R10's load of the grain on g, pulled from its possible givers in the
 * order they are evaluated: row y+2 (A ascending: (x, y+2), (x+2, y+2);
 * then B descending: (x, y+2), (x-2, y+2)), row y+1 (A ascending, then B
 * descending, of (x-1, y+1) and (x+1, y+1)), and its own row (an A at
 * x-2 for an A, a B at x+2 for a B).  Each giver's stored share to g is
 * added in that order to 1.0, as give() adds them: the same roundings. */
static inline double share_of(const ft_fast *f, size_t h, size_t g)
{
    /* +0.0 for a cell that gives g nothing: adding it changes no sum */
    return f->out_a[ft_fast_slot(h)] == g   ? f->sh_a[ft_fast_slot(h)]
           : f->out_b[ft_fast_slot(h)] == g ? f->sh_b[ft_fast_slot(h)]
                                            : 0.0;
}

static double pull(const ft_fast *f, size_t g)
{
    ptrdiff_t s = (ptrdiff_t)f->stride;
    size_t up2 = (size_t)((ptrdiff_t)g + 2 * s), ul = (size_t)((ptrdiff_t)g + f->UL),
           ur = (size_t)((ptrdiff_t)g + f->UR);
    const uint8_t *k = f->cell;
    /* Row y+2: an A at (x, y+2) comes before the A at (x+2, y+2); otherwise
     * (x, y+2) is a B, after it and before the B at (x-2, y+2).  Row y+1:
     * an A at (x-1, y+1) comes first; otherwise (x+1, y+1) does (an A before
     * a B, or the B of larger x).  Then the row itself. */
    size_t r2[3], r1[2];
    if (k[up2] == FT_FAST_A) {
        r2[0] = up2;
        r2[1] = up2 + 2;
    } else {
        r2[0] = up2 + 2;
        r2[1] = up2;
    }
    r2[2] = up2 - 2;
    if (k[ul] == FT_FAST_A) {
        r1[0] = ul;
        r1[1] = ur;
    } else {
        r1[0] = ur;
        r1[1] = ul;
    }
    double load = 1.0;
    load += share_of(f, r2[0], g);
    load += share_of(f, r2[1], g);
    load += share_of(f, r2[2], g);
    load += share_of(f, r1[0], g);
    load += share_of(f, r1[1], g);
    /* The same row: only an A at x-2 gives to an A, only a B at x+2 to a B,
     * and only while they are that: a neighbour whose orientation just
     * changed may still hold its old link to g until it is redone, which
     * for a B happens after the A grains of its row. */
    if (k[g] == FT_FAST_A) {
        if (k[g - 2] == FT_FAST_A)
            load += share_of(f, g - 2, g);
    } else if (k[g + 2] == FT_FAST_B) {
        load += share_of(f, g + 2, g);
    }
    return load;
}

static inline void dirty_cell(ft_fast *f, size_t c)
{
    if (c == FT_FAST_NONE)
        return;
    set_bit(f->dirty, c);
    if (f->dirty_max == FT_FAST_NONE || c > f->dirty_max)
        f->dirty_max = c;
}

void ft_fast_loads_around(ft_fast *f, size_t c)
{
    /* c and the stencil of R9 above and beside it (engine_fast.c's
     * vacated()): their obstacles may have changed. */
    ptrdiff_t s = (ptrdiff_t)f->stride;
    static const int dx[8] = {0, -1, 1, -2, 2, 0, -2, 2};
    static const int dy[8] = {0, 1, 1, 2, 2, 2, 0, 0};
    for (int k = 0; k < 8; k++) {
        size_t h = (size_t)((ptrdiff_t)c + dy[k] * s + dx[k]);
        if (h < f->cells && ft_fast_is_grain(f->cell[h])) {
            dirty_cell(f, h);
            set_bit(f->geo, h);
        }
    }
}

void ft_fast_loads_left(ft_fast *f, size_t c)
{
    dirty_cell(f, f->out_a[ft_fast_slot(c)]);
    dirty_cell(f, f->out_b[ft_fast_slot(c)]);
    f->out_a[ft_fast_slot(c)] = f->out_b[ft_fast_slot(c)] = FT_FAST_NONE;
    f->load[ft_fast_slot(c)] = 0.0;
    f->frozen[ft_fast_slot(c)] = 0;
}

static void update_one(ft_fast *f, size_t g, double w_c, double q)
{
    clear_bit(f->dirty, g);
    f->stats.load_updates++;
    double load = pull(f, g);
    bool frozen = ft_rule_frozen(load, w_c);
    f->load[ft_fast_slot(g)] = load;
    f->frozen[ft_fast_slot(g)] = frozen;
    /* its obstacles: recomputed where the geometry changed, else cached */
    ft_obstacle_kind ka, kb;
    size_t ta, tb;
    if (test_bit(f->geo, g)) {
        clear_bit(f->geo, g);
        obstacles(f, g, ft_fast_x(f, g), ft_fast_y(f, g), &ka, &ta, &kb, &tb);
    } else {
        ka = (ft_obstacle_kind)f->kind_a[ft_fast_slot(g)];
        kb = (ft_obstacle_kind)f->kind_b[ft_fast_slot(g)];
        ta = f->out_a[ft_fast_slot(g)];
        tb = f->out_b[ft_fast_slot(g)];
    }
    double va, vb; /* its shares, as give() computes them */
    (void)ft_rule_shares(load, q, ft_rule_effective(ka, frozen), ft_rule_effective(kb, frozen), &va,
                         &vb);
    size_t na = ka == FT_OBS_GRAIN ? ta : FT_FAST_NONE, nb = kb == FT_OBS_GRAIN ? tb : FT_FAST_NONE;
    /* a receiver whose share changed, gained or lost needs its load redone */
    if (na != f->out_a[ft_fast_slot(g)] || memcmp(&va, &f->sh_a[ft_fast_slot(g)], sizeof va) != 0) {
        dirty_cell(f, f->out_a[ft_fast_slot(g)]);
        dirty_cell(f, na);
    }
    if (nb != f->out_b[ft_fast_slot(g)] || memcmp(&vb, &f->sh_b[ft_fast_slot(g)], sizeof vb) != 0) {
        dirty_cell(f, f->out_b[ft_fast_slot(g)]);
        dirty_cell(f, nb);
    }
    remember(f, g, ka, ta, kb, tb, va, vb);
}

/* The dirty A grains of row y (cells lo..hi), ascending. */
static void update_row_a(ft_fast *f, size_t lo, size_t hi, double w_c, double q)
{
    for (size_t c = lo; c <= hi;) {
        size_t w = c >> 6;
        uint64_t bits = f->dirty[w] & (~0ull << (c & 63));
        if (bits == 0) {
            c = (w + 1) << 6;
            continue;
        }
        size_t at = (w << 6) + (size_t)__builtin_ctzll(bits);
        if (at > hi)
            break;
        if (f->cell[at] == FT_FAST_A)
            update_one(f, at, w_c, q);
        c = at + 1;
    }
}

/* The dirty B grains of row y (cells lo..hi), descending; a dirty cell
 * that is empty, or an A already done, is cleared. */
static void update_row_b(ft_fast *f, size_t lo, size_t hi, double w_c, double q)
{
    for (size_t c = hi + 1; c > lo;) {
        size_t top = c - 1, w = top >> 6;
        uint64_t bits = f->dirty[w] & (~0ull >> (63 - (top & 63)));
        if (bits == 0) {
            if (w == 0 || (w << 6) <= lo)
                break;
            c = w << 6;
            continue;
        }
        size_t at = (w << 6) + 63 - (size_t)__builtin_clzll(bits);
        if (at < lo)
            break;
        if (f->cell[at] == FT_FAST_B)
            update_one(f, at, w_c, q);
        else
            clear_bit(f->dirty, at);
        c = at;
    }
}

void ft_fast_update_loads(ft_fast *f, double w_c, double q)
{
    /* R10's order restricted to the dirty cells: rows from the top; in a
     * row the A grains left to right, then the B grains right to left.  A
     * change only travels down, or along its row in that order, so one pass
     * does. */
    if (f->dirty_max == FT_FAST_NONE)
        return;
    int32_t top_row = ft_fast_y(f, f->dirty_max);
    for (int32_t y = top_row < f->H ? top_row : f->H - 1; y >= 0; y--) {
        size_t lo = ft_fast_cell(f, y & 1, y), hi = ft_fast_cell(f, 2 * f->L - 2 - (y & 1), y);
        update_row_a(f, lo, hi, w_c, q);
        update_row_b(f, lo, hi, w_c, q);
    }
    f->dirty_max = FT_FAST_NONE;
}

bool ft_fast_loads_valid(const ft_fast *f)
{
    return f->loads_valid && f->totals_valid && f->dirty_max == FT_FAST_NONE;
}

uint64_t ft_fast_load_passes(const ft_fast *f) { return f->load_passes; }
const ft_totals *ft_fast_totals(const ft_fast *f) { return &f->totals; }

void ft_fast_loads_by_site(const ft_fast *f, ft_loads *ld)
{
    size_t s = 0;
    for (int32_t y = 0; y < f->H; y++) {
        size_t c = ft_fast_cell(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c += 2, s++) {
            ld->load[s] = f->load[ft_fast_slot(c)];
            ld->frozen[s] = f->frozen[ft_fast_slot(c)];
        }
    }
    ld->totals = f->totals;
}
