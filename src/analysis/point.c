/* point.c - from one point's traces to the paper's quantities
 * (spec/ANALYSIS.md A1-A3).
 *
 * A point is one scene run with several seeds.  Its traces are averaged
 * over seeds in log-spaced windows of time (10 a decade), so that every
 * decade of the compaction weighs the same in the fits and the errors come
 * from the spread of independent seeds, not from correlated successive
 * taps. */
#include "analysis_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define MAX_WINDOWS 127

void ft_point_analysis_clear(ft_point_analysis *pa)
{
    if (pa == NULL)
        return;
    free(pa->window_t);
    free(pa->window_rho);
    free(pa->window_sigma);
    free(pa->mobility_rho);
    free(pa->mobility_mu);
    free(pa->mobility_sigma);
    memset(pa, 0, sizeof *pa);
}

void ft_mean_err(const double *v, size_t k, double *mean, double *err)
{
    double s = 0, s2 = 0;
    for (size_t i = 0; i < k; i++)
        s += v[i];
    *mean = s / (double)k;
    for (size_t i = 0; i < k; i++)
        s2 += (v[i] - *mean) * (v[i] - *mean);
    *err = k > 1 ? sqrt(s2 / (double)(k - 1) / (double)k) : NAN;
}

/* The mean of x[a..b) (NaN if any is NaN). */
static double window_mean(const double *x, size_t a, size_t b)
{
    double s = 0;
    for (size_t i = a; i < b; i++)
        s += x[i];
    return s / (double)(b - a);
}

const double *ft_trace_column_at(const ft_trace *tr, size_t column)
{
    const double *x;
    memcpy(&x, (const char *)tr + column, sizeof x);
    return x;
}

void ft_window_seed_means(const ft_trace *tr, size_t seeds, size_t column, const size_t *start,
                          size_t windows, double *per_seed, double *mean, double *err)
{
    for (size_t k = 0; k < windows; k++) {
        for (size_t s = 0; s < seeds; s++)
            per_seed[s] = window_mean(ft_trace_column_at(&tr[s], column), start[k], start[k + 1]);
        ft_mean_err(per_seed, seeds, &mean[k], &err[k]);
    }
}

/* Scratch space of one analysis: per seed, and mu's windows. */
typedef struct scratch {
    double *per_seed;    /* seeds */
    double *mu, *mu_err; /* windows */
} scratch;

static ft_error allocate(ft_point_analysis *pa, size_t w, size_t seeds, scratch *sc)
{
    pa->window_t = malloc(w * sizeof(double));
    pa->window_rho = malloc(w * sizeof(double));
    pa->window_sigma = malloc(w * sizeof(double));
    pa->mobility_rho = malloc(w * sizeof(double));
    pa->mobility_mu = malloc(w * sizeof(double));
    pa->mobility_sigma = malloc(w * sizeof(double));
    sc->per_seed = malloc(seeds * sizeof(double));
    sc->mu = malloc(w * sizeof(double));
    sc->mu_err = malloc(w * sizeof(double));
    return pa->window_t && pa->window_rho && pa->window_sigma && pa->mobility_rho &&
                   pa->mobility_mu && pa->mobility_sigma && sc->per_seed && sc->mu && sc->mu_err
               ? FT_OK
               : FT_ERR_NOMEM;
}

/* A1: the windows' seed means of rho and mu, with their errors. */
static void windows(const ft_trace *tr, size_t seeds, const size_t *start, ft_point_analysis *pa,
                    scratch *sc)
{
    for (size_t k = 0; k < pa->windows; k++)
        pa->window_t[k] = window_mean(tr[0].t, start[k], start[k + 1]);
    ft_window_seed_means(tr, seeds, offsetof(ft_trace, rho), start, pa->windows, sc->per_seed,
                         pa->window_rho, pa->window_sigma);
    ft_window_seed_means(tr, seeds, offsetof(ft_trace, mu), start, pa->windows, sc->per_seed,
                         sc->mu, sc->mu_err);
    int weighted = seeds > 1;
    for (size_t k = 0; k < pa->windows; k++)
        weighted &= pa->window_sigma[k] > 0;
    pa->weighted = weighted;
}

/* A2: the means over the last tenth of the taps, seed by seed. */
static void late_means(const ft_trace *tr, size_t seeds, ft_point_analysis *pa, scratch *sc)
{
    size_t n = tr[0].n;
    size_t from = n - (n - 1) / 10 - 1;
    if (from < 1)
        from = 1;
    double *late[4] = {&pa->rho_late, &pa->R_late, &pa->phi_late, &pa->mu_late};
    double *late_err[4] = {&pa->rho_late_err, &pa->R_late_err, &pa->phi_late_err, &pa->mu_late_err};
    for (int c = 0; c < 4; c++) {
        for (size_t s = 0; s < seeds; s++) {
            const double *x = c == 0 ? tr[s].rho : c == 1 ? tr[s].R : c == 2 ? tr[s].phi : tr[s].mu;
            sc->per_seed[s] = window_mean(x, from, n);
        }
        ft_mean_err(sc->per_seed, seeds, late[c], late_err[c]);
    }
}

/* A flat trace (a frozen pile): rho(t) has not moved, beyond two standard
 * errors, from its first window to its last tenth.  B and tau are then not
 * determined and their freedom inflates rho_inf's error; the model is a
 * constant there, and rho_inf is the late mean (A2). */
static void flat_rule(ft_point_analysis *pa)
{
    double moved = fabs(pa->rho_late - pa->window_rho[0]);
    double noise = sqrt(pa->rho_late_err * pa->rho_late_err +
                        pa->window_sigma[0] * pa->window_sigma[0]);
    if (!pa->f1.converged || !isfinite(noise) || moved > 2.0 * noise)
        return;
    pa->f1.value[0] = pa->rho_late;
    pa->f1.error[0] = pa->rho_late_err;
    pa->f1.value[1] = 0.0;
    pa->f1.error[1] = 0.0;
    pa->f1.value[2] = pa->f1.error[2] = NAN;
    pa->f1.value[3] = pa->f1.error[3] = NAN;
    pa->flat = 1;
    snprintf(pa->f1.message, sizeof pa->f1.message,
             "flat: rho(t) did not change, rho_inf = the late mean");
}

/* What the data allow: the law rises to rho_inf, so rho_inf >= the late
 * mean; and no density exceeds the ground state's, 1 (MODEL.md R5).  When
 * F1's estimate falls outside [rho_late, 1] (beyond two standard errors of
 * the late mean) or its error is wider than that interval, the taps did not
 * reach far enough to pin the asymptote: rho_inf is then the interval's
 * midpoint, with half its width as its error. */
static void bounds_rule(ft_point_analysis *pa)
{
    if (!pa->f1.converged || pa->flat || !isfinite(pa->rho_late))
        return;
    double lo = pa->rho_late, hi = 1.0, v = pa->f1.value[0], e = pa->f1.error[0];
    double slack = isfinite(pa->rho_late_err) ? 2.0 * pa->rho_late_err : 0.0;
    if (!(lo < hi) || (v <= hi && v >= lo - slack && e <= 0.5 * (hi - lo)))
        return;
    pa->bounded = 1;
    pa->f1.value[0] = 0.5 * (lo + hi);
    pa->f1.error[0] = 0.5 * (hi - lo);
    snprintf(pa->f1.message, sizeof pa->f1.message,
             "bounded: F1 gave rho_inf = %.4g +- %.2g, outside or wider than [rho_late, 1]; "
             "rho_inf is the interval's midpoint",
             v, e);
}

/* A3: mobility: the windows from t = 1 on, below rho_inf, and F5 on them. */
static void mobility(ft_point_analysis *pa, size_t seeds, const scratch *sc)
{
    size_t m = 0;
    int weighted = seeds > 1;
    for (size_t k = 0; k < pa->windows; k++)
        if (pa->window_t[k] >= 1.0 && pa->window_rho[k] < pa->f1.value[0] && isfinite(sc->mu[k])) {
            pa->mobility_rho[m] = pa->window_rho[k];
            pa->mobility_mu[m] = sc->mu[k];
            pa->mobility_sigma[m] = sc->mu_err[k];
            weighted &= sc->mu_err[k] > 0;
            m++;
        }
    pa->mobility_points = m;
    if (m > 3)
        (void)ft_fit_mobility(pa->mobility_rho, pa->mobility_mu,
                              weighted ? pa->mobility_sigma : NULL, m, pa->f1.value[0], &pa->f5);
    else
        snprintf(pa->f5.message, sizeof pa->f5.message,
                 "%zu windows from t = 1 below rho_inf with mu recorded; F5 needs 4", m);
}

ft_error ft_point_analyze(const ft_trace *tr, size_t seeds, ft_point_analysis *pa)
{
    memset(pa, 0, sizeof *pa);
    if (seeds == 0)
        return FT_ERR_RANGE;
    size_t n = tr[0].n;
    for (size_t s = 1; s < seeds; s++)
        if (tr[s].n != n)
            return FT_ERR_RANGE; /* the seeds of a point run the same taps */
    pa->seeds = seeds;
    pa->taps = n - 1;
    size_t start[MAX_WINDOWS + 1];
    pa->windows = ft_fit_log_windows(tr[0].t, n, 10, MAX_WINDOWS, start);
    scratch sc = {NULL, NULL, NULL};
    ft_error err = allocate(pa, pa->windows, seeds, &sc);
    if (err == FT_OK) {
        windows(tr, seeds, start, pa, &sc);
        ft_error fitted = ft_fit_inverse_log(pa->window_t, pa->window_rho,
                                             pa->weighted ? pa->window_sigma : NULL, pa->windows,
                                             &pa->f1);
        late_means(tr, seeds, pa, &sc);
        if (fitted == FT_OK) {
            flat_rule(pa);
            bounds_rule(pa);
            mobility(pa, seeds, &sc);
        } else {
            snprintf(pa->f5.message, sizeof pa->f5.message,
                     "F1 not fitted, so no rho_inf to measure the mobility against");
        }
        if (fitted == FT_ERR_NOMEM)
            err = fitted;
    }
    free(sc.per_seed);
    free(sc.mu);
    free(sc.mu_err);
    if (err != FT_OK)
        ft_point_analysis_clear(pa);
    return err;
}
