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

#endif /* FT_ANALYSIS_INTERNAL_H */
