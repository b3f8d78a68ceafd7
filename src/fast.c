/* fast.c - the fast engine (engine = fast): the same model as the
 * reference path, computed faster, with byte-identical results (spec/MODEL.md
 * "Engines"; tests/test_fast.c and ctest label `fast` prove the equality on
 * the vectors, the reference files and random scenes).
 *
 * What makes it fast, each measured (spec/reports/bench/):
 *  - a padded grid of cells (two cells of margin around the box): every
 *    neighbour is an offset, no bounds checks; a cell holds EMPTY, A, B or
 *    OUT (outside the box, or not a site);
 *  - MT19937 inlined, generating 624 outputs at a time: GSL's stream, raw
 *    output for raw output, without a call through a function pointer;
 *  - relaxation visits only candidate sites: a grain's stability depends on
 *    seven cells below and beside it (R9), and only a cell that loses its
 *    grain (or whose grain turns) can make a stable grain unstable, since an
 *    arrival only closes sites.  Candidates are visited in site order, and
 *    those found behind the sweep wait for the next sweep, so the falls -
 *    and their coins - come in exactly the order of R11(d)'s full sweeps;
 *  - the loads pass (R10) walks the grid in the same evaluation order and
 *    adds the same shares in the same order as loads.c: the same roundings;
 *  - schedule = move recomputes only the loads downstream of a change (see
 *    fast_update_loads); mu's bookkeeping happens only when mu is recorded. */
#include "ft_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { EMPTY = 0, CA = 1, CB = 2, OUT = 3 };
#define PAD 2
#define NONE_CELL SIZE_MAX

/* ------------------------------------------------------------- MT19937 */

typedef struct mt {
    uint32_t s[624];
    int i;
} mt;

static void mt_seed(mt *m, uint32_t seed)
{
    m->s[0] = seed;
    for (uint32_t k = 1; k < 624; k++)
        m->s[k] = 1812433253u * (m->s[k - 1] ^ (m->s[k - 1] >> 30)) + k;
    m->i = 624;
}

static void mt_twist(mt *m)
{
    uint32_t *s = m->s;
    int k;
    for (k = 0; k < 624 - 397; k++) {
        uint32_t y = (s[k] & 0x80000000u) | (s[k + 1] & 0x7fffffffu);
        s[k] = s[k + 397] ^ (y >> 1) ^ ((y & 1u) ? 0x9908b0dfu : 0u);
    }
    for (; k < 623; k++) {
        uint32_t y = (s[k] & 0x80000000u) | (s[k + 1] & 0x7fffffffu);
        s[k] = s[k + 397 - 624] ^ (y >> 1) ^ ((y & 1u) ? 0x9908b0dfu : 0u);
    }
    uint32_t y = (s[623] & 0x80000000u) | (s[0] & 0x7fffffffu);
    s[623] = s[396] ^ (y >> 1) ^ ((y & 1u) ? 0x9908b0dfu : 0u);
    m->i = 0;
}

static inline uint32_t mt_temper(uint32_t y)
{
    y ^= y >> 11;
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= y >> 18;
    return y;
}

static inline uint32_t mt_next(mt *m)
{
    if (m->i >= 624)
        mt_twist(m);
    return mt_temper(m->s[m->i++]);
}

static inline double mt_uniform(mt *m) { return ft_u_of(mt_next(m)); }
static inline int mt_coin(mt *m) { return ft_coin_of(mt_next(m)); }
static inline uint32_t mt_index(mt *m, uint32_t n)
{
    uint32_t k;
    while (!ft_index_of(mt_next(m), n, &k))
        ;
    return k;
}

/* ---------------------------------------------------------------- grid */

struct ft_fast {
    int32_t L, H;
    size_t stride, cells;
    ptrdiff_t UL, UR, DL, DR;
    uint8_t *cell;
    int32_t *gid;   /* grain number on a cell, or -1 */
    size_t *pos;    /* cell of grain i */
    size_t n;
    mt rng;
    /* relaxation candidates: bit c of now/next */
    uint64_t *now, *next;
    size_t words;
    /* loads by cell */
    double *load;
    uint8_t *frozen;
    ft_totals totals;
    bool loads_valid;
    uint64_t load_passes;
    uint8_t *grain_frozen; /* by grain number, schedule = tap */
    uint8_t *moved;        /* by grain number, when mu is recorded */
    /* schedule = move: the cells whose loads need recomputing */
    uint64_t *dirty;
    size_t dirty_max; /* the highest dirty cell (cells are in site order), or NONE_CELL */
    /* every grain's grain receivers and the shares it gives them (NONE_CELL
     * where it gives none), kept by both the full pass and the updates */
    size_t *out_a, *out_b;
    double *sh_a, *sh_b;
    /* the kinds of every grain's two obstacles (target.kind), valid with
     * out_a/out_b except where geo marks a grain whose geometry changed */
    uint8_t *kind_a, *kind_b;
    uint64_t *geo;
    bool totals_valid; /* totals and n_frozen match the loads by cell */
    ft_fast_stats stats;
};

static inline size_t cell_of(const ft_fast *f, int32_t x, int32_t y)
{
    return (size_t)(y + PAD) * f->stride + (size_t)(x + PAD);
}
static inline int32_t x_of(const ft_fast *f, size_t c) { return (int32_t)(c % f->stride) - PAD; }
static inline int32_t y_of(const ft_fast *f, size_t c) { return (int32_t)(c / f->stride) - PAD; }

/* The arrays of the load pass (what ft_fast_compare_loads copies). */
static void free_load_arrays(ft_fast *f)
{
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
}

void ft_fast_free(ft_fast *f)
{
    if (f == NULL)
        return;
    free(f->cell);
    free(f->gid);
    free(f->pos);
    free(f->now);
    free(f->next);
    free(f->grain_frozen);
    free(f->moved);
    free_load_arrays(f);
    free(f);
}

ft_error ft_fast_new(int32_t L, int32_t H, uint32_t seed, ft_fast **out)
{
    *out = NULL;
    ft_error err = ft_box_check(L, H, NULL);
    if (err != FT_OK)
        return err;
    ft_fast *f = calloc(1, sizeof *f);
    if (f == NULL)
        return FT_ERR_NOMEM;
    f->L = L;
    f->H = H;
    f->stride = (size_t)(2 * L - 1 + 2 * PAD);
    f->cells = f->stride * (size_t)(H + 2 * PAD);
    f->UL = (ptrdiff_t)f->stride - 1;
    f->UR = (ptrdiff_t)f->stride + 1;
    f->DL = -(ptrdiff_t)f->stride - 1;
    f->DR = -(ptrdiff_t)f->stride + 1;
    f->words = (f->cells + 63) / 64;
    size_t sites = 0;
    (void)ft_box_check(L, H, &sites);
    f->cell = malloc(f->cells);
    f->gid = malloc(f->cells * sizeof *f->gid);
    f->pos = malloc((sites ? sites : 1) * sizeof *f->pos);
    f->now = calloc(f->words, sizeof *f->now);
    f->next = calloc(f->words, sizeof *f->next);
    f->load = calloc(f->cells, sizeof *f->load);
    f->frozen = calloc(f->cells, 1);
    f->grain_frozen = calloc(sites ? sites : 1, 1);
    f->moved = calloc(sites ? sites : 1, 1);
    f->dirty = calloc(f->words, sizeof *f->dirty);
    f->out_a = malloc(f->cells * sizeof *f->out_a);
    f->out_b = malloc(f->cells * sizeof *f->out_b);
    f->sh_a = calloc(f->cells, sizeof *f->sh_a);
    f->sh_b = calloc(f->cells, sizeof *f->sh_b);
    f->kind_a = calloc(f->cells, 1);
    f->kind_b = calloc(f->cells, 1);
    f->geo = calloc(f->words, sizeof *f->geo);
    if (!f->kind_a || !f->kind_b || !f->geo ||!f->cell || !f->gid || !f->pos || !f->now || !f->next || !f->load || !f->frozen ||
        !f->grain_frozen || !f->moved || !f->dirty || !f->out_a || !f->out_b ||
        !f->sh_a || !f->sh_b) {
        ft_fast_free(f);
        return FT_ERR_NOMEM;
    }
    for (size_t c = 0; c < f->cells; c++) {
        int32_t x = x_of(f, c), y = y_of(f, c);
        f->cell[c] = ft_is_site(L, H, x, y) ? EMPTY : OUT;
        f->gid[c] = -1;
        f->out_a[c] = f->out_b[c] = NONE_CELL;
    }
    mt_seed(&f->rng, seed);
    f->dirty_max = NONE_CELL;
    *out = f;
    return FT_OK;
}

/* R4, for a grain of orientation o on cell c that is empty (the grain
 * itself, if it stands next to c, must have been lifted first). */
static inline bool admits(const ft_fast *f, size_t c, uint8_t o)
{
    if (f->cell[c] != EMPTY)
        return false;
    ptrdiff_t a1 = o == CA ? f->UR : f->UL, a2 = o == CA ? f->DL : f->DR;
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

static void vacated(ft_fast *f, size_t c, size_t at)
{
    ptrdiff_t s = (ptrdiff_t)f->stride;
    static const int dx[7] = {-1, 1, -2, 2, 0, -2, 2};
    static const int dy[7] = {1, 1, 2, 2, 2, 0, 0};
    for (int k = 0; k < 7; k++) {
        size_t q = (size_t)((ptrdiff_t)c + dy[k] * s + dx[k]);
        if (q < f->cells && f->cell[q] != OUT)
            mark(f, q, at);
    }
}

static inline void move_grain(ft_fast *f, size_t from, size_t to)
{
    int32_t g = f->gid[from];
    f->cell[to] = f->cell[from];
    f->gid[to] = g;
    f->cell[from] = EMPTY;
    f->gid[from] = -1;
    f->pos[g] = to;
}

/* R7 for the grain on cell c; returns its final cell.  `at` is the sweep's
 * position; NO_MARKS (the rain, whose packing is relaxed by construction,
 * R8) marks no candidates. */
#define NO_MARKS (SIZE_MAX - 1)
static size_t fall(ft_fast *f, size_t c, size_t at, size_t *moves)
{
    for (;;) {
        uint8_t o = f->cell[c];
        f->cell[c] = EMPTY; /* lift the grain: it never blocks itself */
        size_t dl = (size_t)((ptrdiff_t)c + f->DL), dr = (size_t)((ptrdiff_t)c + f->DR);
        bool l = admits(f, dl, o), r = admits(f, dr, o);
        f->cell[c] = o;
        if (!l && !r)
            return c;
        size_t to = l && r ? (mt_coin(&f->rng) ? dl : dr) : l ? dl : dr;
        move_grain(f, c, to);
        if (at != NO_MARKS)
            vacated(f, c, at);
        (*moves)++;
        c = to;
    }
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
                if (f->cell[c] != CA && f->cell[c] != CB)
                    continue;
                int32_t g = f->gid[c];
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

/* ------------------------------------------------------------- loads */

typedef struct target {
    int kind; /* 0 none, 1 floor, 2 left wall, 3 right wall, 4 grain */
    size_t cell;
} target;

/* R9: the obstacle of the grain on c (at x, y, orientation o) towards d
 * (dx = -1 for DL, +1 for DR). */
static inline target obstacle(const ft_fast *f, size_t c, int32_t x, int32_t y, uint8_t o, int dx)
{
    if (y == 0)
        return (target){1, 0};
    int32_t tx = x + dx;
    if (tx < 0)
        return (target){2, 0};
    if (tx > 2 * f->L - 2)
        return (target){3, 0};
    size_t t = (size_t)((ptrdiff_t)c + (dx < 0 ? f->DL : f->DR));
    uint8_t ct = f->cell[t];
    if (ct == CA || ct == CB)
        return (target){4, t};
    size_t lower = (size_t)((ptrdiff_t)t + (o == CA ? f->DL : f->DR));
    size_t upper = (size_t)((ptrdiff_t)t + (o == CA ? f->UR : f->UL));
    if (f->cell[lower] == o)
        return (target){4, lower};
    if (upper != c && f->cell[upper] == o)
        return (target){4, upper};
    return (target){0, 0};
}

static inline void receive(ft_fast *f, target t, double v)
{
    switch (t.kind) {
    case 1: f->totals.F += v; break;
    case 2: f->totals.WL += v; break;
    case 3: f->totals.WR += v; break;
    default: f->load[t.cell] += v; break;
    }
}

/* One grain's turn in R10, as loads.c's give(). */
static inline void give(ft_fast *f, size_t c, int32_t x, int32_t y, uint8_t o, double w_c, double q)
{
    double load = f->load[c];
    bool frozen = load >= w_c;
    f->frozen[c] = frozen;
    f->totals.n_frozen += frozen;
    target a = obstacle(f, c, x, y, o, o == CA ? -1 : +1);
    target b = obstacle(f, c, x, y, o, o == CA ? +1 : -1);
    bool ea = a.kind == 1 || a.kind == 4 || ((a.kind == 2 || a.kind == 3) && frozen);
    bool eb = b.kind == 1 || b.kind == 4 || ((b.kind == 2 || b.kind == 3) && frozen);
    double va = 0.0, vb = 0.0;
    if (ea && eb) {
        double share = q * load;
        va = share;
        vb = load - share;
        receive(f, a, va);
        receive(f, b, vb);
    } else if (ea) {
        va = load;
        receive(f, a, va);
    } else if (eb) {
        vb = load;
        receive(f, b, vb);
    } else {
        f->totals.U += load;
    }
    f->out_a[c] = a.kind == 4 ? a.cell : NONE_CELL;
    f->out_b[c] = b.kind == 4 ? b.cell : NONE_CELL;
    f->kind_a[c] = (uint8_t)a.kind;
    f->kind_b[c] = (uint8_t)b.kind;
    f->sh_a[c] = va;
    f->sh_b[c] = vb;
}

void ft_fast_compute_loads(ft_fast *f, double w_c, double q)
{
    if (f->dirty_max != NONE_CELL) { /* a full pass supersedes pending updates */
        memset(f->dirty, 0, f->words * sizeof *f->dirty);
        memset(f->geo, 0, f->words * sizeof *f->geo);
        f->dirty_max = NONE_CELL;
    }
    f->totals = (ft_totals){0.0, 0.0, 0.0, 0.0, 0};
    for (int32_t y = 0; y < f->H; y++) {
        size_t c0 = cell_of(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c0 += 2) {
            uint8_t o = f->cell[c0];
            f->load[c0] = (o == CA || o == CB) ? 1.0 : 0.0;
            f->frozen[c0] = 0;
            f->out_a[c0] = f->out_b[c0] = NONE_CELL;
        }
    }
    for (int32_t y = f->H - 1; y >= 0; y--) {
        int32_t first = y & 1, last = 2 * f->L - 2 - (y & 1);
        size_t c = cell_of(f, first, y);
        for (int32_t x = first; x <= last; x += 2, c += 2)
            if (f->cell[c] == CA)
                give(f, c, x, y, CA, w_c, q);
        c = cell_of(f, last, y);
        for (int32_t x = last; x >= first; x -= 2, c -= 2)
            if (f->cell[c] == CB)
                give(f, c, x, y, CB, w_c, q);
    }
    f->loads_valid = true;
    f->totals_valid = true;
    f->load_passes++;
}

/* ---------------------------------------------- incremental loads (move) */

static inline bool test_bit(const uint64_t *b, size_t c) { return (b[c >> 6] >> (c & 63)) & 1u; }
static inline void set_bit(uint64_t *b, size_t c) { b[c >> 6] |= 1ull << (c & 63); }
static inline void clear_bit(uint64_t *b, size_t c) { b[c >> 6] &= ~(1ull << (c & 63)); }

static inline bool is_grain(uint8_t k) { return k == CA || k == CB; }

/* R10's load of the grain on g, pulled from its possible givers in the
 * order they are evaluated: row y+2 (A ascending: (x, y+2), (x+2, y+2);
 * then B descending: (x, y+2), (x-2, y+2)), row y+1 (A ascending, then B
 * descending, of (x-1, y+1) and (x+1, y+1)), and its own row (an A at
 * x-2 for an A, a B at x+2 for a B).  Each giver's stored share to g is
 * added in that order to 1.0, as give() adds them: the same roundings. */
static inline double share_of(const ft_fast *f, size_t h, size_t g)
{
    /* +0.0 for a cell that gives g nothing: adding it changes no sum */
    return f->out_a[h] == g ? f->sh_a[h] : f->out_b[h] == g ? f->sh_b[h] : 0.0;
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
    if (k[up2] == CA) {
        r2[0] = up2;
        r2[1] = up2 + 2;
    } else {
        r2[0] = up2 + 2;
        r2[1] = up2;
    }
    r2[2] = up2 - 2;
    if (k[ul] == CA) {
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
    if (k[g] == CA) {
        if (k[g - 2] == CA)
            load += share_of(f, g - 2, g);
    } else if (k[g + 2] == CB) {
        load += share_of(f, g + 2, g);
    }
    return load;
}

static inline void dirty_cell(ft_fast *f, size_t c)
{
    if (c == NONE_CELL)
        return;
    set_bit(f->dirty, c);
    if (f->dirty_max == NONE_CELL || c > f->dirty_max)
        f->dirty_max = c;
}

/* After a change at cell c: the grains whose obstacles may have changed (c
 * and its stencil, as vacated()) need their loads and shares redone. */
static void around(ft_fast *f, size_t c)
{
    ptrdiff_t s = (ptrdiff_t)f->stride;
    static const int dx[8] = {0, -1, 1, -2, 2, 0, -2, 2};
    static const int dy[8] = {0, 1, 1, 2, 2, 2, 0, 0};
    for (int k = 0; k < 8; k++) {
        size_t h = (size_t)((ptrdiff_t)c + dy[k] * s + dx[k]);
        if (h < f->cells && is_grain(f->cell[h])) {
            dirty_cell(f, h);
            set_bit(f->geo, h);
        }
    }
}

/* A grain left cell c: its receivers lose a giver, and c keeps no load. */
static void left(ft_fast *f, size_t c)
{
    dirty_cell(f, f->out_a[c]);
    dirty_cell(f, f->out_b[c]);
    f->out_a[c] = f->out_b[c] = NONE_CELL;
    f->load[c] = 0.0;
    f->frozen[c] = 0;
}

static void update_one(ft_fast *f, size_t g, double w_c, double q)
{
    clear_bit(f->dirty, g);
    f->stats.load_updates++;
    double load = pull(f, g);
    bool frozen = load >= w_c;
    f->load[g] = load;
    f->frozen[g] = frozen;
    /* its obstacles: recomputed where the geometry changed, else cached */
    target a, b;
    if (test_bit(f->geo, g)) {
        clear_bit(f->geo, g);
        uint8_t o = f->cell[g];
        int32_t x = x_of(f, g), y = y_of(f, g);
        a = obstacle(f, g, x, y, o, o == CA ? -1 : +1);
        b = obstacle(f, g, x, y, o, o == CA ? +1 : -1);
        f->kind_a[g] = (uint8_t)a.kind;
        f->kind_b[g] = (uint8_t)b.kind;
    } else {
        a = (target){f->kind_a[g], f->out_a[g]};
        b = (target){f->kind_b[g], f->out_b[g]};
    }
    /* its shares, as give() computes them */
    bool ea = a.kind == 1 || a.kind == 4 || ((a.kind == 2 || a.kind == 3) && frozen);
    bool eb = b.kind == 1 || b.kind == 4 || ((b.kind == 2 || b.kind == 3) && frozen);
    double va = 0.0, vb = 0.0;
    if (ea && eb) {
        double share = q * load;
        va = share;
        vb = load - share;
    } else if (ea) {
        va = load;
    } else if (eb) {
        vb = load;
    }
    size_t na = a.kind == 4 ? a.cell : NONE_CELL, nb = b.kind == 4 ? b.cell : NONE_CELL;
    /* a receiver whose share changed, gained or lost needs its load redone */
    if (na != f->out_a[g] || memcmp(&va, &f->sh_a[g], sizeof va) != 0) {
        dirty_cell(f, f->out_a[g]);
        dirty_cell(f, na);
    }
    if (nb != f->out_b[g] || memcmp(&vb, &f->sh_b[g], sizeof vb) != 0) {
        dirty_cell(f, f->out_b[g]);
        dirty_cell(f, nb);
    }
    f->out_a[g] = na;
    f->out_b[g] = nb;
    f->sh_a[g] = va;
    f->sh_b[g] = vb;
}

/* Recomputes the dirty loads in R10's order: rows from the top; in a row
 * the A grains left to right, then the B grains right to left.  A change
 * only travels down or along its row in that order, so one pass does. */
static void update_loads(ft_fast *f, double w_c, double q)
{
    int32_t top_row = y_of(f, f->dirty_max);
    for (int32_t y = top_row < f->H ? top_row : f->H - 1; y >= 0; y--) {
        size_t lo = cell_of(f, y & 1, y), hi = cell_of(f, 2 * f->L - 2 - (y & 1), y);
        for (size_t c = lo; c <= hi;) { /* A, ascending */
            size_t w = c >> 6;
            uint64_t bits = f->dirty[w] & (~0ull << (c & 63));
            if (bits == 0) {
                c = (w + 1) << 6;
                continue;
            }
            size_t at = (w << 6) + (size_t)__builtin_ctzll(bits);
            if (at > hi)
                break;
            if (f->cell[at] == CA)
                update_one(f, at, w_c, q);
            c = at + 1;
        }
        for (size_t c = hi + 1; c > lo;) { /* B, descending */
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
            if (f->cell[at] == CB)
                update_one(f, at, w_c, q);
            else
                clear_bit(f->dirty, at); /* an empty cell or an A already done */
            c = at;
        }
    }
    f->dirty_max = NONE_CELL;
}

/* ------------------------------------------------------ configurations */

ft_error ft_fast_place(ft_fast *f, int32_t x, int32_t y, ft_orient o)
{
    if (!ft_is_site(f->L, f->H, x, y))
        return FT_ERR_NOT_SITE;
    size_t c = cell_of(f, x, y);
    if (f->cell[c] != EMPTY)
        return FT_ERR_OCCUPIED;
    f->cell[c] = o == FT_A ? CA : CB;
    f->gid[c] = (int32_t)f->n;
    f->pos[f->n++] = c;
    f->loads_valid = false;
    return FT_OK;
}

/* R8 with this engine's stream: the same draws as ft_rain().  The stopping
 * test keeps a count of the admissible (site of the top row, orientation)
 * pairs, updated where a drop changed the top two rows. */
static int top_pairs(const ft_fast *f, int32_t x)
{
    if (x < 0 || x > 2 * f->L - 2)
        return 0;
    size_t c = cell_of(f, x, f->H - 1);
    return admits(f, c, CA) + admits(f, c, CB);
}

ft_error ft_fast_rain(ft_fast *f, uint64_t max_grains)
{
    int32_t y = f->H - 1, first = y & 1;
    uint32_t row = (uint32_t)(y & 1 ? f->L - 1 : f->L);
    size_t admissible = 0;
    for (int32_t x = first; x <= 2 * f->L - 2; x += 2)
        admissible += (size_t)top_pairs(f, x);
    for (;;) {
        if ((uint64_t)f->n == max_grains || admissible == 0)
            return FT_OK;
        uint32_t k = mt_index(&f->rng, row);
        uint8_t o = mt_coin(&f->rng) ? CA : CB;
        int32_t x = (int32_t)(2 * k) + first;
        size_t c = cell_of(f, x, y);
        if (!admits(f, c, o))
            continue;
        /* the pairs of the top sites this drop can change: its own site and
         * the two beside it (their DL or DR is where it may fall) */
        int before = top_pairs(f, x - 2) + top_pairs(f, x) + top_pairs(f, x + 2);
        f->cell[c] = o;
        f->gid[c] = (int32_t)f->n;
        f->pos[f->n++] = c;
        size_t m = 0;
        (void)fall(f, c, NO_MARKS, &m);
        int after = top_pairs(f, x - 2) + top_pairs(f, x) + top_pairs(f, x + 2);
        admissible = admissible - (size_t)before + (size_t)after;
    }
}

/* Writes the grid into cfg, a box of the same size, replacing what it
 * held: grains in site order, as the reference path numbers them.  No
 * allocation (the box has room for every site), so it cannot fail. */
void ft_fast_fill_config(const ft_fast *f, ft_config *cfg)
{
    for (size_t i = 0; i < cfg->n; i++)
        cfg->grain_at[ft_site_index(cfg->L, cfg->grains[i].x, cfg->grains[i].y)] = -1;
    cfg->n = 0;
    for (int32_t y = 0; y < f->H; y++) {
        size_t c = cell_of(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c += 2) {
            uint8_t o = f->cell[c];
            if (o == CA || o == CB)
                (void)ft_config_place_unchecked(cfg, x, y, o == CA ? FT_A : FT_B);
        }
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
        size_t c = cell_of(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c += 2)
            if (f->cell[c] == CA || f->cell[c] == CB) {
                f->gid[c] = (int32_t)i;
                f->pos[i++] = c;
            }
        if (y == region_rows - 1)
            in_region = i;
    }
    return region_rows >= f->H ? i : in_region;
}

/* ----------------------------------------------------------------- tap */

/* The free neighbour positions of R11(c): empty or outside the box. */
static inline int free_around(const ft_fast *f, size_t c)
{
    const uint8_t *k = f->cell;
    return (k[(size_t)((ptrdiff_t)c + f->UL)] != CA && k[(size_t)((ptrdiff_t)c + f->UL)] != CB) +
           (k[(size_t)((ptrdiff_t)c + f->UR)] != CA && k[(size_t)((ptrdiff_t)c + f->UR)] != CB) +
           (k[(size_t)((ptrdiff_t)c + f->DL)] != CA && k[(size_t)((ptrdiff_t)c + f->DL)] != CB) +
           (k[(size_t)((ptrdiff_t)c + f->DR)] != CA && k[(size_t)((ptrdiff_t)c + f->DR)] != CB);
}

ft_fast_tap_result ft_fast_tap(ft_fast *f, const ft_fast_params *p)
{
    ft_fast_tap_result res = {0, 0};
    int32_t rows = ft_region_rows(f->H);
    size_t n = f->n;
    size_t in_region = renumber(f, rows);
    res.in_region = in_region;
    if (p->track_moves)
        memset(f->moved, 0, n);
    bool finite = !isinf(p->w_c);
    if (finite && !p->move_schedule) {
        if (!f->loads_valid)
            ft_fast_compute_loads(f, p->w_c, p->q);
        for (size_t i = 0; i < n; i++)
            f->grain_frozen[i] = f->frozen[f->pos[i]];
    }
    bool changed_any = false;
    for (size_t step = 0; step < n; step++) {
        size_t i = mt_index(&f->rng, (uint32_t)n);
        bool frozen = false;
        if (finite) {
            if (p->move_schedule) {
                if (!f->loads_valid)
                    ft_fast_compute_loads(f, p->w_c, p->q);
                else if (f->dirty_max != NONE_CELL)
                    update_loads(f, p->w_c, p->q);
                frozen = f->frozen[f->pos[i]];
            } else {
                frozen = f->grain_frozen[i];
            }
        }
        double u1 = mt_uniform(&f->rng), u2 = mt_uniform(&f->rng), u3 = mt_uniform(&f->rng);
        if (frozen)
            continue;
        size_t c = f->pos[i], pos_before = c;
        uint8_t o = f->cell[c];
        int32_t dx, dy;
        ft_excitation_target(u1, u2, p->up_threshold, &dx, &dy);
        size_t t = (size_t)((ptrdiff_t)c + dy * (ptrdiff_t)f->stride + dx);
        bool changed = false;
        f->cell[c] = EMPTY; /* lift: the grain does not block its own target */
        bool go = admits(f, t, o);
        f->cell[c] = o;
        uint8_t other = o == CA ? CB : CA;
        bool incremental = finite && p->move_schedule && f->loads_valid;
        if (go) {
            if (incremental)
                left(f, c);
            move_grain(f, c, t);
            vacated(f, c, SIZE_MAX);
            f->now[t >> 6] |= 1ull << (t & 63); /* it may hang in the air */
            c = t;
            changed = true;
        }
        if (free_around(f, c) >= 3 && ft_excitation_turns(u3)) {
            ptrdiff_t a1 = other == CA ? f->UR : f->UL, a2 = other == CA ? f->DL : f->DR;
            if (f->cell[(size_t)((ptrdiff_t)c + a1)] != other &&
                f->cell[(size_t)((ptrdiff_t)c + a2)] != other) {
                f->cell[c] = other;
                vacated(f, c, SIZE_MAX);
                f->now[c >> 6] |= 1ull << (c & 63);
                changed = true;
            }
        }
        if (changed) {
            if (p->track_moves)
                f->moved[i] = 1;
            changed_any = true;
            f->stats.changes++;
            if (incremental) {
                /* the grains whose obstacles changed, around the grain's
                 * old and new sites; loads redone at the next pick */
                around(f, c);
                if (go)
                    around(f, pos_before);
                f->totals_valid = false;
                if (p->after_change != NULL) { /* tests: now, and compare */
                    update_loads(f, p->w_c, p->q);
                    p->after_change(p->after_ctx, f);
                }
            } else {
                f->loads_valid = false;
            }
        }
    }
    if (changed_any) {
        /* candidates marked "next" during the excitation belong to the
         * first sweep too: nothing has been swept yet */
        for (size_t w = 0; w < f->words; w++) {
            f->now[w] |= f->next[w];
            f->next[w] = 0;
        }
        if (relax(f) > 0)
            f->loads_valid = false;
    }
    if (p->track_moves)
        for (size_t i = 0; i < in_region; i++)
            res.moved_in_region += f->moved[i];
    return res;
}

/* ------------------------------------------------------ observations */

size_t ft_fast_compare_loads(const ft_fast *f, double w_c, double q)
{
    /* a full pass on a copy, compared bit for bit with the loads by cell */
    ft_fast copy = *f;
    copy.load = malloc(f->cells * sizeof *copy.load);
    copy.frozen = malloc(f->cells);
    copy.dirty = calloc(f->words, sizeof *copy.dirty);
    copy.out_a = malloc(f->cells * sizeof *copy.out_a);
    copy.out_b = malloc(f->cells * sizeof *copy.out_b);
    copy.sh_a = malloc(f->cells * sizeof *copy.sh_a);
    copy.sh_b = malloc(f->cells * sizeof *copy.sh_b);
    copy.kind_a = malloc(f->cells);
    copy.kind_b = malloc(f->cells);
    copy.geo = calloc(f->words, sizeof *copy.geo);
    if (!copy.kind_a || !copy.kind_b || !copy.geo || !copy.load || !copy.frozen || !copy.dirty || !copy.out_a || !copy.out_b || !copy.sh_a ||
        !copy.sh_b) {
        free_load_arrays(&copy);
        return SIZE_MAX;
    }
    copy.dirty_max = NONE_CELL;
    ft_fast_compute_loads(&copy, w_c, q);
    size_t bad = 0;
    for (size_t i = 0; i < f->n; i++) {
        size_t c = f->pos[i];
        bad += memcmp(&copy.load[c], &f->load[c], sizeof(double)) != 0 || copy.frozen[c] != f->frozen[c];
    }
    free_load_arrays(&copy);
    return bad;
}

size_t ft_fast_count(const ft_fast *f) { return f->n; }
bool ft_fast_loads_valid(const ft_fast *f)
{
    return f->loads_valid && f->totals_valid && f->dirty_max == NONE_CELL;
}
uint64_t ft_fast_load_passes(const ft_fast *f) { return f->load_passes; }
ft_fast_stats ft_fast_get_stats(const ft_fast *f) { return f->stats; }
const ft_totals *ft_fast_totals(const ft_fast *f) { return &f->totals; }

double ft_fast_bottom_density(const ft_fast *f)
{
    int32_t rows = ft_region_rows(f->H);
    size_t sites = 0, grains = 0;
    for (int32_t y = 0; y < rows && y < f->H; y++) {
        size_t c = cell_of(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c += 2) {
            sites++;
            grains += f->cell[c] == CA || f->cell[c] == CB;
        }
    }
    return (double)grains / (double)sites;
}

void ft_fast_loads_by_site(const ft_fast *f, ft_loads *ld)
{
    size_t s = 0;
    for (int32_t y = 0; y < f->H; y++) {
        size_t c = cell_of(f, y & 1, y);
        for (int32_t x = y & 1; x <= 2 * f->L - 2; x += 2, c += 2, s++) {
            ld->load[s] = f->load[c];
            ld->frozen[s] = f->frozen[c];
        }
    }
    ld->totals = f->totals;
}

ft_error ft_loads_compute_fast(const ft_config *cfg, double w_c, double q, ft_loads *loads)
{
    ft_fast *f = NULL;
    ft_error err = ft_fast_new(cfg->L, cfg->H, 1, &f);
    if (err == FT_OK)
        err = ft_fast_from_config(f, cfg);
    if (err == FT_OK) {
        ft_fast_compute_loads(f, w_c, q);
        ft_fast_loads_by_site(f, loads);
    }
    ft_fast_free(f);
    return err;
}
