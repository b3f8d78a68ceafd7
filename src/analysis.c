/* analysis.c - from traces to the paper's quantities (spec/ANALYSIS.md).
 *
 * A point is one scene run with several seeds.  Its traces are averaged
 * over seeds in log-spaced windows of time (10 a decade), so that every
 * decade of the compaction weighs the same in the fits and the errors come
 * from the spread of independent seeds, not from correlated successive
 * taps. */
#include "ft_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ft_trace_release(ft_trace *tr)
{
    free(tr->t);
    free(tr->rho);
    free(tr->mu);
    free(tr->R);
    free(tr->phi);
    memset(tr, 0, sizeof *tr);
}

ft_error ft_trace_parse(const char *text, size_t len, const char *file, ft_trace *tr, ft_diag *diag)
{
    memset(tr, 0, sizeof *tr);
    ft_diag_clear(diag);
    const char *nl = memchr(text, '\n', len);
    if (nl == NULL || len == 0) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 1, "not a trace: expected a header line t,...");
        return FT_ERR_SYNTAX;
    }
    /* the header: which column is which */
    int col_of[5] = {-1, -1, -1, -1, -1}; /* rho mu R phi N */
    static const char *const names[5] = {"rho", "mu", "R", "phi", "N"};
    size_t hlen = (size_t)(nl - text);
    if (hlen < 1 || text[0] != 't' || (hlen > 1 && text[1] != ',')) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 1, "not a trace: the header must start with t");
        return FT_ERR_SYNTAX;
    }
    int ncols = 1;
    for (size_t p = 1; p < hlen;) {
        size_t q = p + 1;
        while (q < hlen && text[q] != ',')
            q++;
        int found = -1;
        for (int k = 0; k < 5; k++)
            if (strlen(names[k]) == q - p - 1 && strncmp(text + p + 1, names[k], q - p - 1) == 0)
                found = k;
        if (found < 0 || col_of[found] >= 0) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, p + 2, "unknown or repeated column in the header");
            return FT_ERR_SYNTAX;
        }
        col_of[found] = ncols++;
        p = q;
    }
    size_t lines = 0;
    for (size_t i = 0; i < len; i++)
        lines += text[i] == '\n';
    size_t cap = lines + 1;
    tr->t = malloc(cap * sizeof *tr->t);
    tr->rho = malloc(cap * sizeof *tr->rho);
    tr->mu = malloc(cap * sizeof *tr->mu);
    tr->R = malloc(cap * sizeof *tr->R);
    tr->phi = malloc(cap * sizeof *tr->phi);
    if (!tr->t || !tr->rho || !tr->mu || !tr->R || !tr->phi) {
        ft_trace_release(tr);
        return FT_ERR_NOMEM;
    }
    const char *p = nl + 1, *end = text + len;
    size_t line = 1;
    while (p < end) {
        line++;
        const char *e = memchr(p, '\n', (size_t)(end - p));
        if (e == NULL)
            e = end;
        if (e == p) { /* an empty last line */
            p = e + 1;
            continue;
        }
        double v[6] = {NAN, NAN, NAN, NAN, NAN, NAN};
        int k = 0;
        const char *q = p;
        while (q < e && k < 6) {
            char *stop;
            v[k++] = strtod(q, &stop);
            if (stop == q || (stop < e && *stop != ',')) {
                ft_diag_set(diag, FT_ERR_SYNTAX, file, line, (size_t)(q - p) + 1, "not a number");
                ft_trace_release(tr);
                return FT_ERR_SYNTAX;
            }
            q = stop < e ? stop + 1 : e;
        }
        if (k != ncols) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, line, 0, "%d values, the header has %d columns", k, ncols);
            ft_trace_release(tr);
            return FT_ERR_SYNTAX;
        }
        size_t i = tr->n++;
        tr->t[i] = v[0];
        tr->rho[i] = col_of[0] > 0 ? v[col_of[0]] : NAN;
        tr->mu[i] = col_of[1] > 0 ? v[col_of[1]] : NAN;
        tr->R[i] = col_of[2] > 0 ? v[col_of[2]] : NAN;
        tr->phi[i] = col_of[3] > 0 ? v[col_of[3]] : NAN;
        p = e + 1;
    }
    if (tr->n < 2) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, 0, "a trace needs t = 0 and at least one tap");
        ft_trace_release(tr);
        return FT_ERR_SYNTAX;
    }
    return FT_OK;
}

void ft_point_analysis_release(ft_point_analysis *pa)
{
    free(pa->window_t);
    free(pa->window_rho);
    free(pa->window_sigma);
    free(pa->mobility_rho);
    free(pa->mobility_mu);
    free(pa->mobility_sigma);
    memset(pa, 0, sizeof *pa);
}

/* Mean and standard error of the mean of k values. */
static void mean_err(const double *v, size_t k, double *mean, double *err)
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

ft_error ft_analyze_point(const ft_trace *tr, size_t seeds, ft_point_analysis *pa)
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
    size_t start[128];
    size_t w = ft_fit_log_windows(tr[0].t, n, 10, start, 127);
    pa->windows = w;
    pa->window_t = malloc(w * sizeof(double));
    pa->window_rho = malloc(w * sizeof(double));
    pa->window_sigma = malloc(w * sizeof(double));
    pa->mobility_rho = malloc(w * sizeof(double));
    pa->mobility_mu = malloc(w * sizeof(double));
    pa->mobility_sigma = malloc(w * sizeof(double));
    double *per_seed = malloc(seeds * sizeof(double));
    if (!pa->window_t || !pa->window_rho || !pa->window_sigma || !pa->mobility_rho ||
        !pa->mobility_mu || !pa->mobility_sigma || !per_seed) {
        free(per_seed);
        ft_point_analysis_release(pa);
        return FT_ERR_NOMEM;
    }
    /* windows: seed means of the window means */
    int weighted = seeds > 1;
    double *mu_w = malloc(w * sizeof(double)), *mu_e = malloc(w * sizeof(double));
    if (mu_w == NULL || mu_e == NULL) {
        free(per_seed);
        free(mu_w);
        free(mu_e);
        ft_point_analysis_release(pa);
        return FT_ERR_NOMEM;
    }
    for (size_t k = 0; k < w; k++) {
        pa->window_t[k] = window_mean(tr[0].t, start[k], start[k + 1]);
        for (size_t s = 0; s < seeds; s++)
            per_seed[s] = window_mean(tr[s].rho, start[k], start[k + 1]);
        mean_err(per_seed, seeds, &pa->window_rho[k], &pa->window_sigma[k]);
        weighted &= pa->window_sigma[k] > 0;
        for (size_t s = 0; s < seeds; s++)
            per_seed[s] = window_mean(tr[s].mu, start[k], start[k + 1]);
        mean_err(per_seed, seeds, &mu_w[k], &mu_e[k]);
    }
    pa->weighted = weighted;
    ft_error err = ft_fit_inverse_log(pa->window_t, pa->window_rho, weighted ? pa->window_sigma : NULL,
                                      w, &pa->f1);
    /* late averages: the last tenth of the taps, seed by seed */
    size_t from = n - (n - 1) / 10 - 1;
    if (from < 1)
        from = 1;
    double *late[4] = {&pa->rho_late, &pa->R_late, &pa->phi_late, &pa->mu_late};
    double *late_err[4] = {&pa->rho_late_err, &pa->R_late_err, &pa->phi_late_err, &pa->mu_late_err};
    for (int c = 0; c < 4; c++) {
        for (size_t s = 0; s < seeds; s++) {
            const double *x = c == 0 ? tr[s].rho : c == 1 ? tr[s].R : c == 2 ? tr[s].phi : tr[s].mu;
            per_seed[s] = window_mean(x, from, n);
        }
        mean_err(per_seed, seeds, late[c], late_err[c]);
    }
    /* A flat trace (a frozen pile): rho(t) has not moved, beyond two
     * standard errors, from its first window to its last tenth.  B and tau
     * are then not determined and their freedom inflates rho_inf's error;
     * the model is a constant there, and rho_inf is the late mean (A2). */
    double moved = fabs(pa->rho_late - pa->window_rho[0]);
    double noise = sqrt(pa->rho_late_err * pa->rho_late_err +
                        pa->window_sigma[0] * pa->window_sigma[0]);
    if (err == FT_OK && pa->f1.converged && isfinite(noise) && !(moved > 2.0 * noise)) {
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
     * mean; and no density exceeds the ground state's, 1 (MODEL.md R5).
     * When F1's estimate falls outside [rho_late, 1] (beyond two standard
     * errors of the late mean) or its error is wider than that interval,
     * the taps did not reach far enough to pin the asymptote: rho_inf is
     * then the interval's midpoint, with half its width as its error. */
    if (err == FT_OK && pa->f1.converged && !pa->flat && isfinite(pa->rho_late)) {
        double lo = pa->rho_late, hi = 1.0, v = pa->f1.value[0], e = pa->f1.error[0];
        double slack = isfinite(pa->rho_late_err) ? 2.0 * pa->rho_late_err : 0.0;
        if (lo < hi && (!(v <= hi) || !(v >= lo - slack) || !(e <= 0.5 * (hi - lo)))) {
            pa->bounded = 1;
            pa->f1.value[0] = 0.5 * (lo + hi);
            pa->f1.error[0] = 0.5 * (hi - lo);
            snprintf(pa->f1.message, sizeof pa->f1.message,
                     "bounded: F1 gave rho_inf = %.4g +- %.2g, outside or wider than [rho_late, 1]; "
                     "rho_inf is the interval's midpoint", v, e);
        }
    }
    /* mobility: windows from t = 1 on, below rho_inf */
    size_t m = 0;
    int mob_weighted = seeds > 1;
    if (err == FT_OK)
        for (size_t k = 0; k < w; k++)
            if (pa->window_t[k] >= 1.0 && pa->window_rho[k] < pa->f1.value[0] && isfinite(mu_w[k])) {
                pa->mobility_rho[m] = pa->window_rho[k];
                pa->mobility_mu[m] = mu_w[k];
                pa->mobility_sigma[m] = mu_e[k];
                mob_weighted &= mu_e[k] > 0;
                m++;
            }
    pa->mobility_points = m;
    if (err == FT_OK && m > 3)
        (void)ft_fit_mobility(pa->mobility_rho, pa->mobility_mu,
                              mob_weighted ? pa->mobility_sigma : NULL, m, pa->f1.value[0], &pa->f5);
    free(per_seed);
    free(mu_w);
    free(mu_e);
    return FT_OK;
}
