/* mobility.c - how much beta (F5) depends on the way it is measured
 * (spec/ANALYSIS.md F6), with bootstrap bands over seeds (A4).
 *
 * Each choice changes one thing against A3 (the report's F5): the earliest
 * taps that enter, the pairs (windows, bins in rho, raw taps), mu's region,
 * or rho_inf.  One resample of the seeds serves every choice, so that the
 * choices' bands differ by the choice and not by the draws. */
#include "analysis_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define MAX_WINDOWS 127
#define RHO_BINS 20

static const ft_mobility_choice CHOICES[] = {
    {"A3", 1.0, FT_MOBILITY_WINDOWS, 0, 0},
    {"t>=10", 10.0, FT_MOBILITY_WINDOWS, 0, 0},
    {"t>=30", 30.0, FT_MOBILITY_WINDOWS, 0, 0},
    {"t>=100", 100.0, FT_MOBILITY_WINDOWS, 0, 0},
    {"t>=300", 300.0, FT_MOBILITY_WINDOWS, 0, 0},
    {"rho-bins", 1.0, FT_MOBILITY_RHO_BINS, 0, 0},
    {"raw", 1.0, FT_MOBILITY_RAW, 0, 0},
    {"mu_pile", 1.0, FT_MOBILITY_WINDOWS, 1, 0},
    {"free-rho_inf", 1.0, FT_MOBILITY_WINDOWS, 0, 1},
};

size_t ft_mobility_choices(const ft_mobility_choice **choices)
{
    if (choices == NULL)
        return 0;
    *choices = CHOICES;
    return sizeof CHOICES / sizeof CHOICES[0];
}

/* The pairs of one choice, and room for them. */
typedef struct pairs {
    double *rho, *mu, *sigma;
    size_t n;
    int weighted;
} pairs;

/* Working space of a study: the resampled traces, the point's analysis
 * (A1's windows, F1), mu's windows and the pairs. */
typedef struct study {
    const ft_trace *tr;
    size_t seeds, taps;
    const ft_mobility_choice *ch;
    size_t n_choices;
    ft_trace *rs;
    size_t start[MAX_WINDOWS + 1], windows;
    double *per_seed, *wmu, *wmu_err;
    pairs pr;
    double *bin; /* RHO_BINS * 4: n, sum rho, sum mu, sum (mu - mean)^2 */
    /* the resamples seen, as sorted picks, and their values: a statistic
     * of the seeds' multiset, so a multiset drawn again (5 seeds make 126)
     * is not fitted again */
    size_t *seen, *sorted, n_seen, n_values;
    double *seen_values;
} study;

static size_t column_of(const ft_mobility_choice *ch)
{
    return ch->pile ? offsetof(ft_trace, mu_pile) : offsetof(ft_trace, mu);
}

/* Whether the traces carry the column (not NULL, not NaN throughout). */
static int recorded(const ft_trace *tr, size_t seeds, size_t column)
{
    for (size_t s = 0; s < seeds; s++) {
        const double *x = ft_trace_column_at(&tr[s], column);
        if (x == NULL || tr[s].n == 0 || !isfinite(x[tr[s].n - 1]))
            return 0;
    }
    return 1;
}

/* A pair enters when its t and rho are allowed: t >= t_min, and rho below
 * A5's rho_inf (F5's domain) unless rho_inf is free. */
static int admitted(const ft_mobility_choice *ch, double rho_inf, double t, double rho, double mu)
{
    return t >= ch->t_min && isfinite(rho) && isfinite(mu) &&
           (ch->free_rho_inf || ft_below_rho_inf(rho, rho_inf));
}

static void window_pairs(study *st, const ft_trace *tr, const ft_point_analysis *pa,
                         const ft_mobility_choice *ch)
{
    ft_window_seed_means(tr, st->seeds, column_of(ch), st->start, st->windows, st->per_seed,
                         st->wmu, st->wmu_err);
    pairs *p = &st->pr;
    p->weighted = st->seeds > 1;
    for (size_t k = 0; k < st->windows; k++)
        if (admitted(ch, pa->rho_inf, pa->window_t[k], pa->window_rho[k], st->wmu[k])) {
            p->rho[p->n] = pa->window_rho[k];
            p->mu[p->n] = st->wmu[k];
            p->sigma[p->n] = st->wmu_err[k];
            p->weighted &= st->wmu_err[k] > 0;
            p->n++;
        }
}

/* Every admitted tap of every seed: raw, or binned in rho (RHO_BINS equal
 * bins between the least and the largest rho; a bin's mean rho and mu, and
 * the standard error of its mu; bins with fewer than 2 taps are dropped). */
static void tap_pairs(study *st, const ft_trace *tr, double rho_inf, const ft_mobility_choice *ch)
{
    pairs *p = &st->pr;
    const double *mu;
    for (size_t s = 0; s < st->seeds; s++) {
        mu = ft_trace_column_at(&tr[s], column_of(ch));
        for (size_t i = 0; i < tr[s].n; i++)
            if (admitted(ch, rho_inf, tr[s].t[i], tr[s].rho[i], mu[i])) {
                p->rho[p->n] = tr[s].rho[i];
                p->mu[p->n] = mu[i];
                p->n++;
            }
    }
    p->weighted = 0;
    if (ch->data == FT_MOBILITY_RAW || p->n == 0)
        return;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < p->n; i++)
        lo = fmin(lo, p->rho[i]), hi = fmax(hi, p->rho[i]);
    memset(st->bin, 0, RHO_BINS * 4 * sizeof *st->bin);
    /* two passes: the sum of squares about the bin's mean, exactly 0 for a
     * bin of equal mu (sum mu^2 - n m^2 leaves rounding, > 0 a third of
     * the time, which would give that bin all the weight) */
    for (int pass = 0; pass < 2; pass++)
        for (size_t i = 0; i < p->n; i++) {
            size_t b = hi > lo ? (size_t)((p->rho[i] - lo) / (hi - lo) * RHO_BINS) : 0;
            double *c = st->bin + 4 * (b < RHO_BINS ? b : RHO_BINS - 1);
            if (pass == 0) {
                c[0] += 1, c[1] += p->rho[i], c[2] += p->mu[i];
            } else {
                double d = p->mu[i] - c[2] / c[0];
                c[3] += d * d;
            }
        }
    p->n = 0;
    p->weighted = 1;
    for (size_t b = 0; b < RHO_BINS; b++) {
        const double *c = st->bin + 4 * b;
        if (c[0] < 2)
            continue;
        double m = c[2] / c[0], var = c[3] / (c[0] - 1);
        p->rho[p->n] = c[1] / c[0];
        p->mu[p->n] = m;
        p->sigma[p->n] = sqrt(var / c[0]);
        p->weighted &= p->sigma[p->n] > 0;
        p->n++;
    }
}

/* One choice on the traces tr (st->seeds of them) whose point analysis is
 * pa: the fit and the rho_inf used.  FT_ERR_NOMEM only. */
static ft_error fit_pairs(study *st, const ft_trace *tr, const ft_point_analysis *pa,
                          const ft_mobility_choice *ch, ft_fit_result *fit, double *rho_inf)
{
    memset(fit, 0, sizeof *fit);
    *rho_inf = NAN;
    st->pr.n = 0;
    if (!recorded(tr, st->seeds, column_of(ch))) {
        snprintf(fit->message, sizeof fit->message, "the traces do not record %s",
                 ch->pile ? "mu_pile" : "mu");
        return FT_OK;
    }
    if (!ch->free_rho_inf && !isfinite(pa->rho_inf)) {
        snprintf(fit->message, sizeof fit->message, "rho_inf unresolved (A5): none to fit against");
        return FT_OK;
    }
    double f1_rho_inf = pa->rho_inf; /* A5's */
    if (ch->data == FT_MOBILITY_WINDOWS)
        window_pairs(st, tr, pa, ch);
    else
        tap_pairs(st, tr, f1_rho_inf, ch);
    const pairs *p = &st->pr;
    const double *sigma = p->weighted ? p->sigma : NULL;
    ft_error err;
    if (ch->free_rho_inf) {
        err = ft_fit_mobility_free(p->rho, p->mu, sigma, p->n, fit);
        *rho_inf = fit->converged ? fit->value[3] : NAN;
    } else {
        err = ft_fit_mobility(p->rho, p->mu, sigma, p->n, f1_rho_inf, fit);
        *rho_inf = f1_rho_inf;
    }
    return err == FT_ERR_NOMEM ? err : FT_OK;
}

/* Raw taps are thousands of pairs: their fit starts from the windows' fit
 * of the same taps (the same law on their means), and from F5's grid only
 * when that fails. */
static ft_error raw_choice(study *st, const ft_trace *tr, const ft_point_analysis *pa,
                           const ft_mobility_choice *ch, ft_fit_result *fit, double *rho_inf)
{
    ft_mobility_choice windows = *ch;
    windows.data = FT_MOBILITY_WINDOWS;
    ft_error err = fit_pairs(st, tr, pa, &windows, fit, rho_inf);
    if (err != FT_OK)
        return err;
    if (!fit->converged || ch->free_rho_inf)
        return fit_pairs(st, tr, pa, ch, fit, rho_inf);
    double start[3] = {fit->value[0], fit->value[1], fit->value[2]};
    st->pr.n = 0;
    tap_pairs(st, tr, *rho_inf, ch);
    err = ft_fit_mobility_from(st->pr.rho, st->pr.mu, NULL, st->pr.n, *rho_inf, start, fit);
    if (err == FT_ERR_CONVERGE)
        err = ft_fit_mobility(st->pr.rho, st->pr.mu, NULL, st->pr.n, *rho_inf, fit);
    return err == FT_ERR_NOMEM ? err : FT_OK;
}

static ft_error one_choice(study *st, const ft_trace *tr, const ft_point_analysis *pa,
                           const ft_mobility_choice *ch, ft_fit_result *fit, double *rho_inf)
{
    return ch->data == FT_MOBILITY_RAW ? raw_choice(st, tr, pa, ch, fit, rho_inf)
                                       : fit_pairs(st, tr, pa, ch, fit, rho_inf);
}

/* Every choice on the traces tr: values[4 c + j] = mu_0, c, beta, rho_inf
 * (NaN when not fitted); fits and points into est when est != NULL. */
static ft_error all_choices(study *st, const ft_trace *tr, double *values,
                            ft_mobility_estimate *est)
{
    ft_point_analysis pa;
    ft_error err = ft_point_analyze_laws(tr, st->seeds, 0, &pa);
    for (size_t c = 0; err == FT_OK && c < st->n_choices; c++) {
        ft_fit_result fit;
        double rho_inf;
        err = one_choice(st, tr, &pa, &st->ch[c], &fit, &rho_inf);
        double *v = values + 4 * c;
        for (size_t j = 0; j < 3; j++)
            v[j] = fit.converged ? fit.value[j] : NAN;
        v[3] = fit.converged ? rho_inf : NAN;
        if (est != NULL) {
            est[c].fit = fit;
            est[c].rho_inf = rho_inf;
            est[c].points = st->pr.n;
        }
    }
    ft_point_analysis_clear(&pa);
    return err;
}

static ft_error resampled(void *ctx, const size_t *pick, size_t n, double *value)
{
    study *st = ctx;
    size_t *key = st->sorted;
    for (size_t i = 0; i < n; i++) { /* insertion sort: the seeds in order */
        size_t j = i, v = pick[i];
        for (; j > 0 && key[j - 1] > v; j--)
            key[j] = key[j - 1];
        key[j] = v;
    }
    for (size_t r = 0; r < st->n_seen; r++)
        if (memcmp(st->seen + r * n, key, n * sizeof *key) == 0) {
            memcpy(value, st->seen_values + r * st->n_values, st->n_values * sizeof *value);
            return FT_OK;
        }
    for (size_t i = 0; i < n; i++)
        st->rs[i] = st->tr[key[i]];
    ft_error err = all_choices(st, st->rs, value, NULL);
    if (err == FT_OK && st->seen != NULL) {
        memcpy(st->seen + st->n_seen * n, key, n * sizeof *key);
        memcpy(st->seen_values + st->n_seen * st->n_values, value, st->n_values * sizeof *value);
        st->n_seen++;
    }
    return err;
}

static ft_error study_alloc(study *st, size_t resamples)
{
    st->n_values = 4 * st->n_choices;
    st->sorted = malloc(st->seeds * sizeof *st->sorted);
    /* the cache only where multisets repeat: few seeds */
    if (st->seeds <= 12) {
        st->seen = malloc(resamples * st->seeds * sizeof *st->seen);
        st->seen_values = malloc(resamples * st->n_values * sizeof *st->seen_values);
        if (st->seen == NULL || st->seen_values == NULL)
            return FT_ERR_NOMEM;
    }
    size_t taps = st->seeds * st->tr[0].n;
    size_t room = taps > MAX_WINDOWS ? taps : MAX_WINDOWS;
    st->rs = malloc(st->seeds * sizeof *st->rs);
    st->per_seed = malloc(st->seeds * sizeof(double));
    st->wmu = malloc(MAX_WINDOWS * sizeof(double));
    st->wmu_err = malloc(MAX_WINDOWS * sizeof(double));
    st->pr.rho = malloc(room * sizeof(double));
    st->pr.mu = malloc(room * sizeof(double));
    st->pr.sigma = malloc(room * sizeof(double));
    st->bin = malloc(RHO_BINS * 4 * sizeof(double));
    return st->sorted && st->rs && st->per_seed && st->wmu && st->wmu_err && st->pr.rho &&
                   st->pr.mu && st->pr.sigma && st->bin
               ? FT_OK
               : FT_ERR_NOMEM;
}

static void study_free(study *st)
{
    free(st->sorted);
    free(st->seen);
    free(st->seen_values);
    free(st->rs);
    free(st->per_seed);
    free(st->wmu);
    free(st->wmu_err);
    free(st->pr.rho);
    free(st->pr.mu);
    free(st->pr.sigma);
    free(st->bin);
}

ft_error ft_mobility_study(const ft_trace *tr, size_t seeds, const ft_mobility_choice *ch,
                           size_t n_choices, size_t resamples, unsigned long seed,
                           ft_mobility_estimate *est)
{
    if (tr == NULL || ch == NULL || est == NULL)
        return FT_ERR_ARG;
    memset(est, 0, n_choices * sizeof *est);
    if (seeds == 0 || n_choices == 0)
        return FT_ERR_RANGE;
    for (size_t s = 1; s < seeds; s++)
        if (tr[s].n != tr[0].n)
            return FT_ERR_RANGE;
    study st;
    memset(&st, 0, sizeof st);
    st.tr = tr;
    st.seeds = seeds;
    st.ch = ch;
    st.n_choices = n_choices;
    st.windows = ft_fit_log_windows(tr[0].t, tr[0].n, 10, MAX_WINDOWS, st.start);
    double *values = malloc(4 * n_choices * sizeof *values);
    ft_bootstrap_summary *sum = malloc(4 * n_choices * sizeof *sum);
    ft_error err = values && sum ? study_alloc(&st, resamples) : FT_ERR_NOMEM;
    if (err == FT_OK)
        err = all_choices(&st, tr, values, est);
    if (err == FT_OK)
        err = ft_bootstrap(seeds, 4 * n_choices, resamples, seed, resampled, &st, sum);
    for (size_t c = 0; err == FT_OK && c < n_choices; c++)
        memcpy(est[c].param, sum + 4 * c, 4 * sizeof *sum);
    study_free(&st);
    free(values);
    free(sum);
    return err;
}
