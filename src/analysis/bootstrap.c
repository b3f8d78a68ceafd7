/* bootstrap.c - the percentile bootstrap over seeds (spec/ANALYSIS.md A4).
 *
 * Replicates (seeds) are the independent units of a point, so they are what
 * is resampled: successive taps of one run are correlated, and resampling
 * taps would understate every error.  The percentile interval needs no
 * normal law for the estimate (beta's is skewed on short ranges of rho). */
#include "analysis_internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>

/* GSL errors are statuses here (an allocation failure returns NULL). */
static void quiet(const char *reason, const char *file, int line, int gsl_errno)
{
    (void)reason, (void)file, (void)line, (void)gsl_errno;
}

/* Value j's finite values over the resamples, sorted, summarised. */
void ft_bootstrap_summarise(const double *values, size_t k, size_t resamples, size_t j,
                            double *scratch, ft_bootstrap_summary *out)
{
    size_t m = 0;
    for (size_t r = 0; r < resamples; r++)
        if (isfinite(values[r * k + j]))
            scratch[m++] = values[r * k + j];
    out->fitted = m;
    out->median = out->lo = out->hi = NAN;
    if (m == 0)
        return;
    gsl_sort(scratch, 1, m);
    out->median = gsl_stats_median_from_sorted_data(scratch, 1, m);
    out->lo = gsl_stats_quantile_from_sorted_data(scratch, 1, m, 0.16);
    out->hi = gsl_stats_quantile_from_sorted_data(scratch, 1, m, 0.84);
}

static ft_error resample_all(gsl_rng *rng, size_t n, size_t k, size_t resamples,
                             ft_bootstrap_statistic fn, void *ctx, size_t *pick, double *values)
{
    for (size_t r = 0; r < resamples; r++) {
        for (size_t i = 0; i < n; i++)
            pick[i] = (size_t)gsl_rng_uniform_int(rng, (unsigned long)n);
        ft_error err = fn(ctx, pick, n, values + r * k);
        if (err != FT_OK)
            return err;
    }
    return FT_OK;
}

ft_error ft_bootstrap(size_t n, size_t k, size_t resamples, unsigned long seed,
                      ft_bootstrap_statistic fn, void *ctx, ft_bootstrap_summary *out)
{
    if (fn == NULL || out == NULL)
        return FT_ERR_ARG;
    if (n == 0 || k == 0 || resamples < 2 || n > 0xffffffffu)
        return FT_ERR_RANGE;
    gsl_error_handler_t *host = gsl_set_error_handler(quiet);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_set_error_handler(host);
    size_t *pick = malloc(n * sizeof *pick);
    double *values = resamples <= SIZE_MAX / sizeof(double) / k
                         ? malloc(resamples * k * sizeof *values)
                         : NULL;
    double *scratch = malloc(resamples * sizeof *scratch);
    ft_error err = rng && pick && values && scratch ? FT_OK : FT_ERR_NOMEM;
    if (err == FT_OK) {
        gsl_rng_set(rng, seed);
        err = resample_all(rng, n, k, resamples, fn, ctx, pick, values);
    }
    for (size_t j = 0; err == FT_OK && j < k; j++)
        ft_bootstrap_summarise(values, k, resamples, j, scratch, &out[j]);
    gsl_rng_free(rng);
    free(pick);
    free(values);
    free(scratch);
    return err;
}
