/* ft_internal.h - layouts shared by the library's modules (not installed).
 *
 * Tests include this header to check the site map and the grain list
 * against each other; users of the library need only frictris.h.
 */
#ifndef FT_INTERNAL_H
#define FT_INTERNAL_H

#include "frictris.h"

#include <stdbool.h>

/* R1/R2: the site map and the grain list of a configuration.  grain_at[s]
 * is the number of the grain on site s (site order) or -1; grains[i] is
 * where grain i stands.  They agree at all times: grain_at[index(grains[i])]
 * == i for every i < n, and exactly n sites are occupied. */
struct ft_config {
    int32_t L, H;
    size_t n_sites;
    int32_t *grain_at; /* n_sites entries */
    ft_grain *grains;  /* capacity n_sites, n used */
    size_t n;
};

/* Site index of (x, y), which must be a site: rows come in pairs of
 * 2L - 1 sites, an even row's L sites first. */
static inline size_t ft_site_index(int32_t L, int32_t x, int32_t y)
{
    size_t pair = (size_t)(y >> 1) * (size_t)(2 * L - 1);
    return pair + ((y & 1) ? (size_t)L + (size_t)(x >> 1) : (size_t)(x >> 1));
}

/* R1: (x, y) is a site. */
static inline bool ft_is_site(int32_t L, int32_t H, int32_t x, int32_t y)
{
    return y >= 0 && y < H && x >= 0 && x <= 2 * L - 2 && ((x + y) & 1) == 0;
}

/* The offsets of the neighbour directions of R1: UL (-1, +1), UR (+1, +1),
 * DL (-1, -1), DR (+1, -1). */
static inline int32_t ft_dx(ft_dir d) { return (d == FT_UL || d == FT_DL) ? -1 : +1; }
static inline int32_t ft_dy(ft_dir d) { return (d == FT_UL || d == FT_UR) ? +1 : -1; }

/* Moves grain g to (x, y), a site that must be empty; keeps the map and the
 * list in agreement. */
void ft_config_move_grain(ft_config *cfg, size_t g, int32_t x, int32_t y);

/* Sets grain g's orientation. */
void ft_config_turn_grain(ft_config *cfg, size_t g, ft_orient o);

/* R6's primitives on one raw output, inline for the fast engine; rng.c's
 * ft_rng_*_of (and so the reference path and the vectors) use these very
 * functions. */
static inline double ft_u_of(uint32_t raw) { return (double)raw / 4294967296.0; }
static inline int ft_index_of(uint32_t raw, uint32_t n, uint32_t *k)
{
    *k = raw / (UINT32_MAX / n);
    return *k < n;
}
static inline int ft_coin_of(uint32_t raw) { return ft_u_of(raw) < 0.5; }

/* R11(c)'s decisions from the uniforms: the target's direction (dx, dy),
 * and whether u3 allows a turn.  Shared by the taps and the vectors' edge
 * tables. */
void ft_excitation_target(double u1, double u2, double p_up, int32_t *dx, int32_t *dy);
int ft_excitation_turns(double u3);

/* The fast engine (fast.c): the model on a padded grid, byte-identical to
 * the reference path. */
typedef struct ft_fast ft_fast;
typedef struct ft_fast_params {
    double w_c, q, up_threshold; /* up_threshold = p_up */
    bool move_schedule;
    bool track_moves; /* mu recorded: keep the moved flags */
    /* tests: called after every changing excitation step of schedule =
     * move, with the loads brought up to date (NULL: none) */
    void (*after_change)(void *ctx, ft_fast *f);
    void *after_ctx;
} ft_fast_params;
/* Counts for the benchmark (spec/reports/bench/), from the grid's creation. */
typedef struct ft_fast_stats {
    uint64_t changes;      /* excitation steps that moved or turned a grain */
    uint64_t load_updates; /* schedule = move: grains whose load was redone */
    uint64_t fall_steps;   /* R11(d): one-site falls during the relaxations */
} ft_fast_stats;
typedef struct ft_fast_tap_result {
    size_t in_region, moved_in_region;
} ft_fast_tap_result;
ft_error ft_fast_new(int32_t L, int32_t H, uint32_t seed, ft_fast **out);
void ft_fast_free(ft_fast *f);
ft_error ft_fast_place(ft_fast *f, int32_t x, int32_t y, ft_orient o);
ft_error ft_fast_from_config(ft_fast *f, const ft_config *cfg);
ft_error ft_fast_rain(ft_fast *f, uint64_t max_grains);
void ft_fast_relax_all(ft_fast *f);
void ft_fast_clear_candidates(ft_fast *f);
ft_fast_tap_result ft_fast_tap(ft_fast *f, const ft_fast_params *p);
void ft_fast_compute_loads(ft_fast *f, double w_c, double q);
bool ft_fast_loads_valid(const ft_fast *f);
uint64_t ft_fast_load_passes(const ft_fast *f);
ft_fast_stats ft_fast_get_stats(const ft_fast *f);
const ft_totals *ft_fast_totals(const ft_fast *f);
size_t ft_fast_count(const ft_fast *f);
double ft_fast_bottom_density(const ft_fast *f);
void ft_fast_loads_by_site(const ft_fast *f, ft_loads *ld);
void ft_fast_fill_config(const ft_fast *f, ft_config *cfg); /* cfg: a box of the grid's size */
/* Tests: the grains whose load or frozen flag differs (bitwise) from a full
 * R10 pass on the grid as it stands (SIZE_MAX: out of memory). */
size_t ft_fast_compare_loads(const ft_fast *f, double w_c, double q);

/* R15's scratch space for one box and one arithmetic (precision.c), so
 * that a run allocates it once: ft_loads_compute_work cannot fail. */
typedef struct ft_precision_work ft_precision_work;
ft_error ft_precision_work_new(const ft_config *cfg, ft_precision p, ft_precision_work **out);
void ft_precision_work_free(ft_precision_work *w);
void ft_loads_compute_work(ft_precision_work *w, const ft_config *cfg, double w_c, double q,
                           ft_loads *loads);

/* Checks one line of a text format (scene or map, spec/FORMATS.md section
 * 0): a UTF-8 byte-order mark on line 1, the line's length against
 * max_line, and that every byte is printable ASCII (CR and tab get their own
 * messages).  len excludes the LF. */
ft_error ft_text_check_line(const char *text, size_t len, const char *file, size_t line,
                            size_t max_line, ft_diag *diag);

/* Fills diag (which may be NULL) with code, place and a printf message. */
void ft_diag_set(ft_diag *diag, ft_error code, const char *file, size_t line, size_t column,
                 const char *fmt, ...) __attribute__((format(printf, 6, 7)));

#endif /* FT_INTERNAL_H */
