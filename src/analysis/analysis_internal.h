/* analysis_internal.h - what the analysis modules share (not installed). */
#ifndef FT_ANALYSIS_INTERNAL_H
#define FT_ANALYSIS_INTERNAL_H

#include "frictris/analysis.h"

#include <stddef.h>

/* Mean and standard error of the mean of v[0..k) (the error NaN for k = 1). */
void ft_mean_err(const double *v, size_t k, double *mean, double *err);

/* A1's seed means of one trace column: for every window w < windows
 * (start[w] .. start[w + 1] of the taps), each seed's mean of the column
 * over the window, then their mean over the seeds in mean[w] and its
 * standard error in err[w].  column is the offset of the column's pointer
 * in ft_trace (offsetof(ft_trace, mu)); per_seed is scratch of seeds
 * values. */
void ft_window_seed_means(const ft_trace *tr, size_t seeds, size_t column, const size_t *start,
                          size_t windows, double *per_seed, double *mean, double *err);

/* The column at offset column of trace tr (see above). */
const double *ft_trace_column_at(const ft_trace *tr, size_t column);

/* F5 (ft_fit_mobility) from one start: start = mu_0, c > 0, beta, e.g. a
 * fit of the same law on fewer points; its refusals and errors. */
ft_error ft_fit_mobility_from(const double *rho, const double *mu, const double *sigma, size_t n,
                              double rho_inf, const double *start, ft_fit_result *r);

/* The one-sided 95% quantile of Student's t with dof degrees of freedom
 * (A5's drift test: 6.31 at 1, 2.13 at 4, 1.64 for large dof). */
double ft_student_t95(double dof);
/* The quantile of Student's t at Phi(1) = 0.8413 (A5's plateau error: the
 * half-width of a 68.3% interval from S seeds, 1.84, 1.32, 1.20, 1.14 for
 * S = 2 ... 5, -> 1). */
double ft_student_t68(double dof);

/* A3's "below rho_inf": by more than FT_RHO_ROUNDING, far below any
 * density's step (1 / sites of the bottom region, 1e-7 at the largest
 * boxes) and above the rounding of a mean of the same values in another
 * order (1e-15). */
#define FT_RHO_ROUNDING 1e-12
int ft_below_rho_inf(double rho, double rho_inf);

/* The windows of a point (A1), at most this many. */
#define FT_MAX_WINDOWS 127

/* Per-seed summaries of one point's traces (A1, A2, A5): any multiset of
 * its seeds is analysed from them without the traces (A6).  Owned by the
 * caller: ft_seed_summary_make fills it, ft_seed_summary_clear releases. */
typedef struct ft_seed_summary {
    size_t seeds, windows, taps;
    size_t start[FT_MAX_WINDOWS + 1]; /* A1's windows over the taps' indexes */
    double *window_t;                 /* windows: each window's mean t */
    double *w_rho, *w_mu;             /* seeds x windows: seed s's means, row s */
    double *late;                     /* 4 x seeds: A2's rho, R, phi, mu of seed s */
    double *m1, *m2;                  /* seeds: A5's half means */
    double *n_last;                   /* seeds: N at the last tap (NaN: not recorded) */
    unsigned char *constant;          /* seeds: rho(t) the same at every t (F8) */
} ft_seed_summary;

/* FT_ERR_RANGE (no seeds, traces of different lengths), FT_ERR_NOMEM. */
ft_error ft_seed_summary_make(const ft_trace *tr, size_t seeds, ft_seed_summary *s);
void ft_seed_summary_clear(ft_seed_summary *s);

/* A1, A2 and A5 of the multiset pick[0..n) of a summary's seeds.  The
 * window arrays are the caller's (s->windows values each). */
typedef struct ft_point_core {
    double *window_rho, *window_sigma, *window_mu, *window_mu_err;
    int weighted;
    double late[4], late_err[4]; /* rho, R, phi, mu */
    double drift, drift_err;
    int saturated, rule;
    double rho_inf, rho_inf_err;
    ft_fit_result f1; /* fitted when always_f1 or the rule needs it */
} ft_point_core;

/* Fills c (its arrays given) from the picks; scratch holds n doubles.
 * FT_OK or FT_ERR_NOMEM (from F1). */
ft_error ft_point_core_compute(const ft_seed_summary *s, const size_t *pick, size_t n,
                               int always_f1, double *scratch, ft_point_core *c);

/* ft_point_analyze from a point's summaries, or from its traces; laws = 0
 * leaves out F8 (pa->f8 and the comparison empty) and fits F1 only where
 * A5's rule needs it (pa->f1 empty for a saturated point): the resamples
 * of F6, which use the rho_inf alone. */
ft_error ft_point_analyze_summary(const ft_seed_summary *s, int laws, ft_point_analysis *pa);
ft_error ft_point_analyze_laws(const ft_trace *tr, size_t seeds, int laws, ft_point_analysis *pa);

/* A4's summary of value j of k per resample over `resamples` resamples
 * (values[r * k + j]; NaN: not computed); scratch holds resamples doubles. */
void ft_bootstrap_summarise(const double *values, size_t k, size_t resamples, size_t j,
                            double *scratch, ft_bootstrap_summary *out);

#endif /* FT_ANALYSIS_INTERNAL_H */
