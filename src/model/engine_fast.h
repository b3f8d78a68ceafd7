/* engine_fast.h - the fast engine's grid and operations (not installed):
 * shared by engine_fast.c (the grid, the stream, relaxation, rain, taps)
 * and fast_loads.c (R10 on the grid, full and incremental), and used by
 * the tests and the benchmark that look inside the engine.
 *
 * The grid is the box with two cells of margin on every side: a cell holds
 * FT_FAST_EMPTY, FT_FAST_A, FT_FAST_B or FT_FAST_OUT (outside the box, or
 * not a site), so that every neighbour is an offset and nothing is bounds
 * checked.  Cells are numbered row by row from the bottom: cell order is
 * site order.  What is kept per grain site (its number, load, frozen flag
 * and links) is kept by slot, ft_fast_slot(c): a site per slot. */
#ifndef FT_ENGINE_FAST_H
#define FT_ENGINE_FAST_H

#include "frictris/model.h"
#include "rng_internal.h"

#include <stdbool.h>
#include <stddef.h>

enum { FT_FAST_EMPTY = 0, FT_FAST_A = 1, FT_FAST_B = 2, FT_FAST_OUT = 3 };
#define FT_FAST_PAD 2
#define FT_FAST_NONE SIZE_MAX /* no cell */

/* Counts for the benchmark (spec/reports/bench/), from the grid's creation. */
typedef struct ft_fast_stats {
    uint64_t changes;      /* excitation steps that moved or turned a grain */
    uint64_t load_updates; /* schedule = move: grains whose load was redone */
    uint64_t fall_steps;   /* R11(d): one-site falls during the relaxations */
    uint64_t rain_steps;   /* R8: one-site falls of the rain's grains */
} ft_fast_stats;

/* A tap's parameters. */
typedef struct ft_fast_params {
    double w_c, q, p_up;
    bool move_schedule;
    bool track_moves; /* mu or mu_pile recorded: keep the moved flags */
    bool track_pile;  /* mu_pile recorded: count them over every grain */
} ft_fast_params;

typedef struct ft_fast {
    int32_t L, H;
    size_t stride, cells;
    size_t slots; /* of the arrays kept by site (ft_fast_slot) */
    ptrdiff_t UL, UR, DL, DR;
    uint8_t *cell;
    int32_t *gid;  /* grain number on a site (by slot), or -1 */
    uint32_t *pos; /* cell of grain i (a box has fewer than 2^26 cells: R1's caps) */
    size_t n;
    ft_rng *rng; /* R6's stream, drawn quietly */
    /* relaxation candidates: bit c of now/next */
    uint64_t *now, *next;
    size_t words;
    /* loads by site (slot) */
    double *load;
    uint8_t *frozen;
    ft_totals totals;
    bool loads_valid;
    uint64_t load_passes;
    uint8_t *grain_frozen; /* by grain number, schedule = tap */
    uint8_t *moved;        /* by grain number, when mu is recorded */
    /* schedule = move: the cells whose loads need recomputing */
    uint64_t *dirty;
    size_t dirty_max; /* the highest dirty cell, or FT_FAST_NONE */
    /* every grain's grain receivers and the shares it gives them
     * (FT_FAST_NONE where it gives none), kept by the full pass and the
     * updates; NULL (with dirty, kind_a, kind_b, geo) unless
     * ft_fast_keep_links asked for them */
    size_t *out_a, *out_b;
    double *sh_a, *sh_b;
    /* the kinds of every grain's two obstacles, valid with out_a/out_b
     * except where geo marks a grain whose geometry changed */
    uint8_t *kind_a, *kind_b;
    uint64_t *geo;
    bool totals_valid; /* totals and n_frozen match the loads by cell */
    ft_fast_stats stats;
    /* the tap under way (ft_fast_tap_begin .. ft_fast_tap_end) */
    ft_fast_params tap;
    ft_index_divisor pick; /* I(N) of the tap's picks, N fixed for the tap */
    size_t tap_region;
    size_t tap_moved_pile; /* R12: the last tap's grains that moved (track_pile) */
    bool tap_changed;
} ft_fast;

static inline size_t ft_fast_cell(const ft_fast *f, int32_t x, int32_t y)
{
    return (size_t)(y + FT_FAST_PAD) * f->stride + (size_t)(x + FT_FAST_PAD);
}
static inline int32_t ft_fast_x(const ft_fast *f, size_t c)
{
    return (int32_t)(c % f->stride) - FT_FAST_PAD;
}
static inline int32_t ft_fast_y(const ft_fast *f, size_t c)
{
    return (int32_t)(c / f->stride) - FT_FAST_PAD;
}
static inline bool ft_fast_is_grain(uint8_t k) { return k == FT_FAST_A || k == FT_FAST_B; }
/* The slot of site c in the arrays kept by site (gid, load, frozen, the
 * links): the stride is odd (2L - 1 plus twice the margin) and x + y is even
 * on a site, so every site is an even cell; c / 2 gives each site a slot of
 * its own, and the lattice's holes (the odd cells, half of all) take none. */
static inline size_t ft_fast_slot(size_t c) { return c >> 1; }

/* ------------------------------------------------------ engine_fast.c */

/* An empty grid of L x H with the stream of seed: FT_ERR_RANGE/SIZE (the
 * box), FT_ERR_NOMEM. */
ft_error ft_fast_new(int32_t L, int32_t H, uint32_t seed, ft_fast **out);
void ft_fast_free(ft_fast *f);
/* Keeps, from the next full load pass on, who gives what to whom (out_a ..
 * geo), which schedule = move's incremental loads need: FT_OK or
 * FT_ERR_NOMEM (the grid unchanged).  Without it a load pass computes the
 * loads alone, and schedule = move makes a full pass where it would update
 * (the same bits, slower). */
ft_error ft_fast_keep_links(ft_fast *f);
/* Places a grain (number N) on an empty site: FT_ERR_NOT_SITE,
 * FT_ERR_OCCUPIED. */
ft_error ft_fast_place(ft_fast *f, int32_t x, int32_t y, ft_orient o);
/* Places cfg's grains (numbers kept). */
ft_error ft_fast_from_config(ft_fast *f, const ft_config *cfg);
/* R8 with the grid's stream: the same draws as ft_deposit_rain_until. */
ft_error ft_fast_rain(ft_fast *f, uint64_t max_grains, ft_rain_stop stop);
/* R11(d) with every grain a candidate (init = map). */
void ft_fast_relax_all(ft_fast *f);
void ft_fast_clear_candidates(ft_fast *f);

/* R11: one tap.  *in_region and *moved as engine.h's tap. */
void ft_fast_tap(ft_fast *f, const ft_fast_params *p, size_t *in_region, size_t *moved);
/* The same tap in steps, for tests that look between excitation steps:
 * begin ((a), (b); returns N), N calls of step ((c); each returns whether
 * it moved or turned its grain), end ((d) and mu's counts). */
size_t ft_fast_tap_begin(ft_fast *f, const ft_fast_params *p);
bool ft_fast_tap_step(ft_fast *f);
void ft_fast_tap_end(ft_fast *f, size_t *in_region, size_t *moved);
/* R12's mu_pile count of the last tap: every grain that moved or turned
 * (0 unless the tap's track_pile). */
size_t ft_fast_moved_pile(const ft_fast *f);

/* Writes the grid into cfg, a box of the same size, replacing what it held:
 * grains in site order.  Cannot fail. */
void ft_fast_fill_config(const ft_fast *f, ft_config *cfg);
size_t ft_fast_count(const ft_fast *f);
double ft_fast_bottom_density(const ft_fast *f);
ft_fast_stats ft_fast_get_stats(const ft_fast *f);

/* ------------------------------------------------------- fast_loads.c */

/* R10 on the grid, a full pass, in R10's order and arithmetic. */
void ft_fast_compute_loads(ft_fast *f, double w_c, double q);
/* schedule = move: brings the loads of the cells marked since the last
 * pass or update up to date (no-op when none is). */
void ft_fast_update_loads(ft_fast *f, double w_c, double q);
/* The loads describe the grid as it stands (no update pending). */
bool ft_fast_loads_valid(const ft_fast *f);
/* schedule = move, around a change: the grain left cell c (its receivers
 * lose a giver); the grains whose obstacles depend on cell c. */
void ft_fast_loads_left(ft_fast *f, size_t c);
void ft_fast_loads_around(ft_fast *f, size_t c);
/* The loads by site, and the totals. */
void ft_fast_loads_by_site(const ft_fast *f, ft_loads *ld);
const ft_totals *ft_fast_totals(const ft_fast *f);
uint64_t ft_fast_load_passes(const ft_fast *f);

#endif /* FT_ENGINE_FAST_H */
