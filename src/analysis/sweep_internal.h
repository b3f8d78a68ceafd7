/* sweep_internal.h - what the sweep analysis's files share (not installed):
 * sweep_analysis.c (pooling runs into points, analysing them, duplicates),
 * sweep_stats.c (F2 per box, the rise, F3, F4, F7 and A6's bootstrap) and
 * sweep_tables.c (the tables of `frictris fit --sweep`). */
#ifndef FT_SWEEP_INTERNAL_H
#define FT_SWEEP_INTERNAL_H

#include "analysis_internal.h"

#include <stdbool.h>
#include <stdint.h>

#define FT_SWEEP_MAX_BOXES 256 /* boxes, and points of one box, F2 and F3 take */
#define FT_SWEEP_MAX_F4 1024   /* points F4 and F7 take */

/* A run: row r of index d. */
typedef struct sweep_member {
    size_t d, r;
} sweep_member;

typedef struct sweep_point {
    const ft_sweep_index *tab;
    size_t first_row;
    size_t first_member, members; /* in ft_sweep_analysis.member */
    double width, height, w_c;
    ft_point_analysis pa;
    ft_seed_summary sum; /* its loaded replicates' summaries (A6) */
    size_t loaded;       /* replicates analysed (the run's first .. + count) */
    uint64_t *digest;    /* per loaded replicate: FNV-1a of its rho and mu (D) */
    bool phi_zero;       /* phi(t) = 0 at every t of every loaded run */
    bool duplicate;      /* D */
    size_t box;          /* its box (SIZE_MAX: none) */
    double h;            /* F7's h: the pile's mean height (rows) */
    double f2_pull;      /* (rho_inf - F2) / rho_inf_err, NaN when F2 did not take it */
    ft_bootstrap_summary boot_rho_inf;
} sweep_point;

/* A box: the points of one width and height. */
typedef struct sweep_box {
    double width, height;
    size_t inf_point, low_point; /* the rise's points (SIZE_MAX: none) */
} sweep_box;

/* The inputs of the sweep's statistics from one point: all seeds, or a
 * resample's. */
typedef struct sweep_in {
    double rho_inf, rho_inf_err, R, R_err, h;
} sweep_in;

typedef struct sweep_box_stats {
    ft_fit_result f2;
    size_t points;
    double wc_star, wc_err; /* NaN unless F2 converged; wc_err Birge-scaled */
    double rise, rise_err;  /* rise_err: the two errors through the ratio */
} sweep_box_stats;

/* The sweep's statistics on one set of inputs. */
typedef struct sweep_stats {
    sweep_box_stats *box; /* n_boxes */
    ft_fit_result f4[3];  /* chi_0 in rows, H, W */
    size_t f4_points, f4_floored;
    int f4_weighted;
    ft_fit_result f7_slope, f7_chi0;
    double f7_birge;
} sweep_stats;

/* Quantities of A6, indexes into boot[]: per box its w_c* and rise, then
 * F3's three, F4's three and F7's slope, then per point its rho_inf. */
enum {
    Q_F3_ORIGIN = 0,
    Q_F3_INTERCEPT,
    Q_F3_SLOPE,
    Q_F4_ROWS,
    Q_F4_H,
    Q_F4_W,
    Q_F7_SLOPE,
    Q_GLOBAL
};

struct ft_sweep_analysis {
    const ft_sweep_index *const *index;
    const char *const *folder;
    size_t n_index, runs;
    int c_seed, c_trace, c_width, c_height, c_wc; /* columns, the same in every index */
    sweep_member *member;
    sweep_point *pt;
    size_t n_pts;
    bool has_boxes;
    bool ran;  /* ft_sweep_analysis_run was called (once only) */
    bool boot; /* ft_sweep_analysis_bootstrap was called */
    sweep_box *boxes;
    size_t n_boxes;
    sweep_stats st; /* on every seed */
    /* F3 over the boxes with H = W whose w_c* is determined, weighted by
     * the w_c* errors reported (A6) */
    ft_fit_result f3_origin, f3_line;
    size_t f3_in[FT_SWEEP_MAX_BOXES], n_f3; /* the boxes F3 took */
    double f3_sigma[FT_SWEEP_MAX_BOXES];    /* their weights' errors */
    size_t resamples;                       /* A6's B (0: none) */
    ft_bootstrap_summary *q;                /* 2 n_boxes + Q_GLOBAL, per box and global */
};

/* Index of quantity j of box b, of the global ones. */
#define Q_BOX_WC(b) (2 * (b))
#define Q_BOX_RISE(b) (2 * (b) + 1)
#define Q_AT(a, g) (2 * (a)->n_boxes + (g))

/* sweep_analysis.c: the key columns (all but run, seed, trace and map);
 * row r of index t's point name (FORMATS.md 8). */
bool ft_sweep_is_key(const ft_sweep_analysis *a, const ft_sweep_index *t, size_t c);
void ft_sweep_name_of(const ft_sweep_analysis *a, const ft_sweep_index *t, size_t r, char *buf,
                      size_t size);

/* sweep_stats.c */
ft_error ft_sweep_stats_alloc(const ft_sweep_analysis *a, sweep_stats *st);
void ft_sweep_stats_free(sweep_stats *st);
/* Every statistic of the sweep on in[0..n_pts): F2 per box, the rise, F4
 * and F7 (F3 apart: ft_sweep_f3).  FT_OK or FT_ERR_NOMEM. */
ft_error ft_sweep_stats_compute(const ft_sweep_analysis *a, const sweep_in *in, sweep_stats *st);
/* F3 on the w_c* values wc[b] of the boxes a->f3_in with a->f3_sigma. */
ft_error ft_sweep_f3(const ft_sweep_analysis *a, const double *wc, ft_fit_result *origin,
                     ft_fit_result *line);
/* The boxes F3 takes and their errors, from the reported w_c* errors. */
void ft_sweep_f3_choose(ft_sweep_analysis *a);
/* The reported error of a quantity: max(A6's, the scaled fit error). */
double ft_sweep_reported_err(const ft_bootstrap_summary *q, double fit_err_scaled);
/* x = w_c / w_c* of point p on the statistics st (NaN: no w_c*). */
double ft_sweep_x(const ft_sweep_analysis *a, const sweep_stats *st, size_t p);

#endif /* FT_SWEEP_INTERNAL_H */
