/* point.c - from one point's traces to the paper's quantities
 * (spec/ANALYSIS.md A1-A3, A5, F8).
 *
 * A point is one scene run with several seeds.  Its traces are first
 * reduced seed by seed (ft_seed_summary: each seed's window means, late
 * means and half means), and any multiset of its seeds is then analysed
 * from those summaries alone (ft_point_core_compute): the point itself
 * (every seed once) and each resample of A6's bootstrap go through the
 * same code.  Windows are log-spaced (10 a decade), so that every decade of
 * the compaction weighs the same in the fits and the errors come from the
 * spread of independent seeds, not from correlated successive taps. */
#include "analysis_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

const char *ft_rho_inf_rule_name(int rule)
{
    return rule == FT_RHO_INF_PLATEAU ? "plateau" : rule == FT_RHO_INF_F1 ? "F1" : "unresolved";
}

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

/* ------------------------------------------------ per-seed summaries */

void ft_seed_summary_clear(ft_seed_summary *s)
{
    if (s == NULL)
        return;
    free(s->window_t);
    free(s->w_rho);
    free(s->w_mu);
    free(s->late);
    free(s->m1);
    free(s->m2);
    free(s->n_last);
    free(s->constant);
    memset(s, 0, sizeof *s);
}

/* A5's half means of seed tr: m1 over T/2 < t <= 3T/4, m2 over 3T/4 < t
 * <= T (the trace's index is t); NaN when T < 8. */
static void half_means(const ft_trace *tr, double *m1, double *m2)
{
    size_t T = tr->n - 1;
    *m1 = *m2 = NAN;
    if (T < 8)
        return;
    size_t a = T / 2 + 1;       /* the least t with 2t > T */
    size_t b = (3 * T) / 4 + 1; /* the least t with 4t > 3T */
    *m1 = window_mean(tr->rho, a, b);
    *m2 = window_mean(tr->rho, b, T + 1);
}

int ft_below_rho_inf(double rho, double rho_inf)
{
    /* a window inside the plateau has the plateau's value, summed in
     * another order: it is not below it (ANALYSIS.md A3) */
    return rho_inf - rho > FT_RHO_ROUNDING;
}

ft_error ft_seed_summary_make(const ft_trace *tr, size_t seeds, ft_seed_summary *s)
{
    memset(s, 0, sizeof *s);
    if (seeds == 0 || tr[0].n < 2)
        return FT_ERR_RANGE;
    size_t n = tr[0].n;
    for (size_t k = 1; k < seeds; k++)
        if (tr[k].n != n)
            return FT_ERR_RANGE; /* the seeds of a point run the same taps */
    s->seeds = seeds;
    s->taps = n - 1;
    s->windows = ft_fit_log_windows(tr[0].t, n, 10, FT_MAX_WINDOWS, s->start);
    size_t w = s->windows;
    s->window_t = malloc((w ? w : 1) * sizeof(double));
    s->w_rho = malloc((w ? w : 1) * seeds * sizeof(double));
    s->w_mu = malloc((w ? w : 1) * seeds * sizeof(double));
    s->late = malloc(4 * seeds * sizeof(double));
    s->m1 = malloc(seeds * sizeof(double));
    s->m2 = malloc(seeds * sizeof(double));
    s->n_last = malloc(seeds * sizeof(double));
    s->constant = malloc(seeds);
    if (!s->window_t || !s->w_rho || !s->w_mu || !s->late || !s->m1 || !s->m2 || !s->n_last ||
        !s->constant) {
        ft_seed_summary_clear(s);
        return FT_ERR_NOMEM;
    }
    size_t from = n - (n - 1) / 10 - 1; /* A2: the last tenth of the taps */
    if (from < 1)
        from = 1;
    for (size_t k = 0; k < w; k++)
        s->window_t[k] = window_mean(tr[0].t, s->start[k], s->start[k + 1]);
    for (size_t q = 0; q < seeds; q++) {
        for (size_t k = 0; k < w; k++) {
            s->w_rho[q * w + k] = window_mean(tr[q].rho, s->start[k], s->start[k + 1]);
            s->w_mu[q * w + k] = window_mean(tr[q].mu, s->start[k], s->start[k + 1]);
        }
        const double *col[4] = {tr[q].rho, tr[q].R, tr[q].phi, tr[q].mu};
        for (size_t c = 0; c < 4; c++)
            s->late[c * seeds + q] = window_mean(col[c], from, n);
        half_means(&tr[q], &s->m1[q], &s->m2[q]);
        s->n_last[q] = tr[q].N != NULL ? tr[q].N[n - 1] : NAN;
        s->constant[q] = 1;
        for (size_t i = 1; i < n && s->constant[q]; i++)
            s->constant[q] = tr[q].rho[i] == tr[q].rho[0];
    }
    return FT_OK;
}

/* ----------------------------------------------- a multiset of seeds */

/* A1: the windows' means over the picks, and their errors. */
static void core_windows(const ft_seed_summary *s, const size_t *pick, size_t n, double *scratch,
                         ft_point_core *c)
{
    size_t w = s->windows;
    int weighted = n > 1;
    for (size_t k = 0; k < w; k++) {
        for (size_t i = 0; i < n; i++)
            scratch[i] = s->w_rho[pick[i] * w + k];
        ft_mean_err(scratch, n, &c->window_rho[k], &c->window_sigma[k]);
        weighted &= c->window_sigma[k] > 0;
        for (size_t i = 0; i < n; i++)
            scratch[i] = s->w_mu[pick[i] * w + k];
        ft_mean_err(scratch, n, &c->window_mu[k], &c->window_mu_err[k]);
    }
    c->weighted = weighted;
}

/* A5: saturated unless the mean drift over the last half is positive
 * beyond the one-sided 95% quantile of Student's t with S - 1 degrees of
 * freedom times its standard error (a pile still compacting); one seed:
 * unless it is > 0; T < 8: never. */
static void core_drift(const ft_seed_summary *s, const size_t *pick, size_t n, double *scratch,
                       ft_point_core *c)
{
    for (size_t i = 0; i < n; i++)
        scratch[i] = s->m2[pick[i]] - s->m1[pick[i]];
    ft_mean_err(scratch, n, &c->drift, &c->drift_err);
    if (!isfinite(c->drift))
        c->saturated = 0;
    else if (n == 1)
        c->saturated = c->drift <= 0.0;
    else
        c->saturated = c->drift <= ft_student_t95((double)(n - 1)) * c->drift_err;
}

/* F1 determines every parameter: each error below its value's size. */
static int f1_determined(const ft_fit_result *f1)
{
    int all = f1->converged;
    for (size_t j = 0; j < 4 && all; j++)
        all = f1->error[j] < fabs(f1->value[j]);
    return all;
}

/* A5's rules 2 and 3 for a point that has not saturated: F1's rho_inf
 * with its error scaled by F1's Birge ratio, when F1 determines every
 * parameter and rho_inf lies in [rho_late - 2 rho_late_err, 1] with an
 * error of at most (1 - rho_late)/2. */
static void core_f1_rule(ft_point_core *c)
{
    double birge = c->f1.chi2_dof > 1.0 ? sqrt(c->f1.chi2_dof) : 1.0;
    double lo = c->late[0], v = c->f1.value[0], e = c->f1.error[0] * birge;
    double slack = isfinite(c->late_err[0]) ? 2.0 * c->late_err[0] : 0.0;
    if (f1_determined(&c->f1) && v >= lo - slack && v <= 1.0 && e <= 0.5 * (1.0 - lo)) {
        c->rule = FT_RHO_INF_F1;
        c->rho_inf = v;
        c->rho_inf_err = e;
    } else {
        c->rule = FT_RHO_INF_UNRESOLVED;
        c->rho_inf = c->rho_inf_err = NAN;
    }
}

ft_error ft_point_core_compute(const ft_seed_summary *s, const size_t *pick, size_t n,
                               int always_f1, double *scratch, ft_point_core *c)
{
    memset(&c->f1, 0, sizeof c->f1);
    core_windows(s, pick, n, scratch, c);
    for (size_t col = 0; col < 4; col++) {
        for (size_t i = 0; i < n; i++)
            scratch[i] = s->late[col * s->seeds + pick[i]];
        ft_mean_err(scratch, n, &c->late[col], &c->late_err[col]);
    }
    core_drift(s, pick, n, scratch, c);
    ft_error fitted = FT_OK;
    if (always_f1 || !c->saturated)
        fitted = ft_fit_inverse_log(s->window_t, c->window_rho,
                                    c->weighted ? c->window_sigma : NULL, s->windows, &c->f1);
    if (fitted == FT_ERR_NOMEM)
        return fitted;
    if (c->saturated) { /* rule 1: the plateau, its error a 68.3% half-width */
        c->rule = FT_RHO_INF_PLATEAU;
        c->rho_inf = c->late[0];
        c->rho_inf_err = n > 1 ? c->late_err[0] * ft_student_t68((double)(n - 1)) : NAN;
    } else {
        core_f1_rule(c);
    }
    return FT_OK;
}

/* ------------------------------------------------- the point itself */

/* F8 (b): each seed's own windows, F1 against the stretched exponential by
 * AIC (equal k: n ln(RSS1 / RSS8)).  scratch: 2 x windows + seeds. */
static ft_error compare_laws(const ft_seed_summary *s, ft_point_analysis *pa, double *scratch)
{
    size_t w = s->windows, m = 0;
    double *daic = scratch + 2 * w;
    pa->laws_compared = pa->f8_better = pa->f1_better = pa->laws_neither = 0;
    for (size_t q = 0; q < s->seeds; q++) {
        const double *y = s->w_rho + q * w;
        if (s->constant[q])
            continue;
        ft_fit_result r1, r8;
        ft_error e1 = ft_fit_inverse_log(s->window_t, y, NULL, w, &r1);
        ft_error e8 = ft_fit_stretched_exp(s->window_t, y, NULL, w, &r8);
        if (e1 == FT_ERR_NOMEM || e8 == FT_ERR_NOMEM)
            return FT_ERR_NOMEM;
        if (e1 != FT_OK || e8 != FT_OK || !(r1.chi2 > 0) || !(r8.chi2 > 0))
            continue;
        double d = (double)w * log(r1.chi2 / r8.chi2); /* AIC(F1) - AIC(F8), k equal */
        daic[m++] = d;
        if (d > 2.0)
            pa->f8_better++;
        else if (d < -2.0)
            pa->f1_better++;
        else
            pa->laws_neither++;
    }
    pa->laws_compared = m;
    for (size_t i = 1; i < m; i++) /* insertion sort, for the median */
        for (size_t j = i; j > 0 && daic[j - 1] > daic[j]; j--) {
            double t = daic[j];
            daic[j] = daic[j - 1];
            daic[j - 1] = t;
        }
    pa->median_daic = m == 0 ? NAN : m % 2 ? daic[m / 2] : 0.5 * (daic[m / 2 - 1] + daic[m / 2]);
    return FT_OK;
}

/* A3: mobility: the windows from t = 1 on, below rho_inf, and F5 on them. */
static void mobility(ft_point_analysis *pa, const double *mu, const double *mu_err)
{
    size_t m = 0;
    int weighted = pa->seeds > 1;
    for (size_t k = 0; k < pa->windows && isfinite(pa->rho_inf); k++)
        if (pa->window_t[k] >= 1.0 && ft_below_rho_inf(pa->window_rho[k], pa->rho_inf) &&
            isfinite(mu[k])) {
            pa->mobility_rho[m] = pa->window_rho[k];
            pa->mobility_mu[m] = mu[k];
            pa->mobility_sigma[m] = mu_err[k];
            weighted &= mu_err[k] > 0;
            m++;
        }
    pa->mobility_points = m;
    if (!isfinite(pa->rho_inf))
        snprintf(pa->f5.message, sizeof pa->f5.message,
                 "rho_inf is unresolved (A5): no rho_inf to measure the mobility against");
    else if (m > 3)
        (void)ft_fit_mobility(pa->mobility_rho, pa->mobility_mu,
                              weighted ? pa->mobility_sigma : NULL, m, pa->rho_inf, &pa->f5);
    else
        snprintf(pa->f5.message, sizeof pa->f5.message,
                 "%zu windows from t = 1 below rho_inf with mu recorded; F5 needs 4", m);
}

static ft_error allocate(ft_point_analysis *pa, size_t w)
{
    size_t room = w ? w : 1;
    pa->window_t = malloc(room * sizeof(double));
    pa->window_rho = malloc(room * sizeof(double));
    pa->window_sigma = malloc(room * sizeof(double));
    pa->mobility_rho = malloc(room * sizeof(double));
    pa->mobility_mu = malloc(room * sizeof(double));
    pa->mobility_sigma = malloc(room * sizeof(double));
    return pa->window_t && pa->window_rho && pa->window_sigma && pa->mobility_rho &&
                   pa->mobility_mu && pa->mobility_sigma
               ? FT_OK
               : FT_ERR_NOMEM;
}

/* The core's numbers into the point's analysis. */
static void take_core(ft_point_analysis *pa, const ft_point_core *c)
{
    pa->weighted = c->weighted;
    pa->f1 = c->f1;
    double *late[4] = {&pa->rho_late, &pa->R_late, &pa->phi_late, &pa->mu_late};
    double *late_err[4] = {&pa->rho_late_err, &pa->R_late_err, &pa->phi_late_err, &pa->mu_late_err};
    for (size_t k = 0; k < 4; k++) {
        *late[k] = c->late[k];
        *late_err[k] = c->late_err[k];
    }
    pa->drift = c->drift;
    pa->drift_err = c->drift_err;
    pa->saturated = c->saturated;
    pa->rule = c->rule;
    pa->rho_inf = c->rho_inf;
    pa->rho_inf_err = c->rho_inf_err;
}

ft_error ft_point_analyze_summary(const ft_seed_summary *s, int laws, ft_point_analysis *pa)
{
    memset(pa, 0, sizeof *pa);
    pa->seeds = s->seeds;
    pa->taps = s->taps;
    pa->windows = s->windows;
    size_t w = s->windows ? s->windows : 1;
    ft_error err = allocate(pa, w);
    double *buf = malloc((4 * w + 2 * s->seeds) * sizeof *buf);
    size_t *pick = malloc(s->seeds * sizeof *pick);
    if (buf == NULL || pick == NULL)
        err = FT_ERR_NOMEM;
    if (err == FT_OK) {
        memcpy(pa->window_t, s->window_t, s->windows * sizeof(double));
        for (size_t q = 0; q < s->seeds; q++)
            pick[q] = q;
        double *scratch = buf + 4 * w; /* 2 x seeds */
        ft_point_core c;
        memset(&c, 0, sizeof c);
        c.window_rho = pa->window_rho;
        c.window_sigma = pa->window_sigma;
        c.window_mu = buf;
        c.window_mu_err = buf + w;
        err = ft_point_core_compute(s, pick, s->seeds, laws, scratch, &c);
        if (err == FT_OK)
            take_core(pa, &c);
        if (err == FT_OK && laws) {
            ft_error e8 = ft_fit_stretched_exp(pa->window_t, pa->window_rho,
                                               pa->weighted ? pa->window_sigma : NULL, pa->windows,
                                               &pa->f8);
            err = e8 == FT_ERR_NOMEM ? e8 : FT_OK;
        }
        if (err == FT_OK)
            mobility(pa, buf, buf + w);
        if (err == FT_OK && laws) /* after mobility: it overwrites the first 2w + seeds */
            err = compare_laws(s, pa, buf);
    }
    free(buf);
    free(pick);
    if (err != FT_OK)
        ft_point_analysis_clear(pa);
    return err;
}

ft_error ft_point_analyze_laws(const ft_trace *tr, size_t seeds, int laws, ft_point_analysis *pa)
{
    memset(pa, 0, sizeof *pa);
    ft_seed_summary s;
    ft_error err = ft_seed_summary_make(tr, seeds, &s);
    if (err == FT_OK)
        err = ft_point_analyze_summary(&s, laws, pa);
    ft_seed_summary_clear(&s);
    return err;
}

ft_error ft_point_analyze(const ft_trace *tr, size_t seeds, ft_point_analysis *pa)
{
    if (tr == NULL || pa == NULL)
        return FT_ERR_ARG;
    return ft_point_analyze_laws(tr, seeds, 1, pa);
}
