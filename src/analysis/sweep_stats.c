/* sweep_stats.c - the statistics of a whole sweep (spec/ANALYSIS.md F2, the
 * rise, F3, F4, F7) as a function of its points' numbers, so that A6's
 * bootstrap redoes exactly the same analysis on every resample of the
 * seeds; and the bootstrap itself. */
#include "sweep_internal.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

ft_error ft_sweep_stats_alloc(const ft_sweep_analysis *a, sweep_stats *st)
{
    memset(st, 0, sizeof *st);
    st->box = calloc(a->n_boxes + 1, sizeof *st->box);
    return st->box ? FT_OK : FT_ERR_NOMEM;
}

void ft_sweep_stats_free(sweep_stats *st)
{
    free(st->box);
    memset(st, 0, sizeof *st);
}

/* A fit's error of parameter j scaled by its Birge ratio max(1,
 * sqrt(chi2/dof)) (A6). */
static double scaled_err(const ft_fit_result *r, size_t j)
{
    if (!r->converged)
        return NAN;
    double birge = r->chi2_dof > 1.0 ? sqrt(r->chi2_dof) : 1.0;
    return r->error[j] * birge;
}

double ft_sweep_reported_err(const ft_bootstrap_summary *q, double fit_err_scaled)
{
    double boot = q != NULL && q->fitted > 0 ? 0.5 * (q->hi - q->lo) : NAN;
    if (isnan(boot))
        return fit_err_scaled;
    if (isnan(fit_err_scaled))
        return boot;
    return fmax(boot, fit_err_scaled);
}

double ft_sweep_x(const ft_sweep_analysis *a, const sweep_stats *st, size_t p)
{
    size_t b = a->pt[p].box;
    return b == SIZE_MAX ? NAN : a->pt[p].w_c / st->box[b].wc_star;
}

/* F2 on box b: its points with a finite w_c > 0, a rho_inf, and not
 * duplicates (D). */
static ft_error box_f2(const ft_sweep_analysis *a, const sweep_in *in, size_t b,
                       sweep_box_stats *bs)
{
    double wc[FT_SWEEP_MAX_BOXES], ri[FT_SWEEP_MAX_BOXES], re[FT_SWEEP_MAX_BOXES];
    size_t n = 0;
    int with_err = 1;
    for (size_t p = 0; p < a->n_pts && n < FT_SWEEP_MAX_BOXES; p++) {
        const sweep_point *pt = &a->pt[p];
        if (pt->box != b || !(isfinite(pt->w_c) && pt->w_c > 0) || pt->duplicate ||
            !isfinite(in[p].rho_inf))
            continue;
        wc[n] = pt->w_c;
        ri[n] = in[p].rho_inf;
        re[n] = in[p].rho_inf_err;
        with_err &= re[n] > 0 && isfinite(re[n]);
        n++;
    }
    bs->points = n;
    bs->wc_star = bs->wc_err = NAN;
    memset(&bs->f2, 0, sizeof bs->f2);
    ft_error err = FT_OK;
    if (n > 4)
        err = ft_fit_tanh(wc, ri, with_err ? re : NULL, n, &bs->f2);
    else
        snprintf(bs->f2.message, sizeof bs->f2.message,
                 "%zu points with a finite w_c and a rho_inf: too few for F2", n);
    if (err == FT_ERR_NOMEM)
        return err;
    if (bs->f2.converged) {
        bs->wc_star = bs->f2.value[2];
        bs->wc_err = scaled_err(&bs->f2, 2);
    }
    return FT_OK;
}

/* The rise of box b: rho_inf(inf) / rho_inf(w_c_min) - 1 (its points
 * chosen on every seed, sweep_analysis.c). */
static void box_rise(const ft_sweep_analysis *a, const sweep_in *in, size_t b, sweep_box_stats *bs)
{
    size_t hi = a->boxes[b].inf_point, lo = a->boxes[b].low_point;
    bs->rise = bs->rise_err = NAN;
    if (hi == SIZE_MAX || lo == SIZE_MAX)
        return;
    double r1 = in[hi].rho_inf, e1 = in[hi].rho_inf_err, r0 = in[lo].rho_inf,
           e0 = in[lo].rho_inf_err;
    if (!(isfinite(r1) && isfinite(r0) && r0 > 0))
        return;
    bs->rise = r1 / r0 - 1.0;
    bs->rise_err = sqrt((e1 / r0) * (e1 / r0) + (r1 * e0 / (r0 * r0)) * (r1 * e0 / (r0 * r0)));
}

/* F4 in the three units: the points with 1 <= x <= 3, not duplicates,
 * errors floored at the least positive one; a unit whose length a point
 * lacks (a sweep that does not list height or width) leaves it out of that
 * unit's fit only. */
static ft_error fit_f4(const ft_sweep_analysis *a, const sweep_in *in, sweep_stats *st)
{
    typedef double col[3][FT_SWEEP_MAX_F4];
    col *buf = malloc(4 * sizeof *buf); /* x, R, Re, h per unit */
    if (buf == NULL)
        return FT_ERR_NOMEM;
    double(*x)[FT_SWEEP_MAX_F4] = buf[0], (*R)[FT_SWEEP_MAX_F4] = buf[1],
    (*Re)[FT_SWEEP_MAX_F4] = buf[2], (*h)[FT_SWEEP_MAX_F4] = buf[3];
    size_t n[3] = {0, 0, 0};
    double floor_err = INFINITY;
    for (size_t p = 0; p < a->n_pts; p++) {
        const sweep_point *pt = &a->pt[p];
        double xx = ft_sweep_x(a, st, p);
        if (pt->duplicate || !(isfinite(xx) && xx >= 1.0 && xx <= 3.0) || !isfinite(in[p].R) ||
            !isfinite(in[p].h))
            continue;
        const double len[3] = {1.0, pt->height, pt->width};
        for (size_t u = 0; u < 3; u++)
            if (isfinite(len[u]) && n[u] < FT_SWEEP_MAX_F4) {
                x[u][n[u]] = xx * len[u];
                R[u][n[u]] = in[p].R;
                Re[u][n[u]] = in[p].R_err;
                h[u][n[u]] = in[p].h;
                n[u]++;
            }
        if (in[p].R_err > 0 && isfinite(in[p].R_err))
            floor_err = fmin(floor_err, in[p].R_err);
    }
    st->f4_points = n[0];
    st->f4_floored = 0;
    st->f4_weighted = isfinite(floor_err);
    for (size_t u = 0; u < 3; u++) {
        for (size_t i = 0; i < n[u] && st->f4_weighted; i++)
            if (!(Re[u][i] > 0 && isfinite(Re[u][i]))) {
                Re[u][i] = floor_err;
                st->f4_floored += u == 0;
            }
        memset(&st->f4[u], 0, sizeof st->f4[u]);
        if (n[u] < 3) {
            snprintf(st->f4[u].message, sizeof st->f4[u].message,
                     "%zu points with 1 <= w_c/w_c* <= 3 and their length: too few for F4", n[u]);
            continue;
        }
        ft_error err = ft_fit_janssen(x[u], R[u], st->f4_weighted ? Re[u] : NULL, n[u], h[u],
                                      &st->f4[u]);
        if (err == FT_ERR_NOMEM) {
            free(buf);
            return err;
        }
    }
    free(buf);
    return FT_OK;
}

/* F7 on every point above its box's threshold (1 <= x, finite) with R > 0,
 * not a duplicate (ft_fit_walls). */
static ft_error fit_f7(const ft_sweep_analysis *a, const sweep_in *in, sweep_stats *st)
{
    double x[FT_SWEEP_MAX_F4], R[FT_SWEEP_MAX_F4], Re[FT_SWEEP_MAX_F4], h[FT_SWEEP_MAX_F4];
    size_t n = 0;
    for (size_t p = 0; p < a->n_pts && n < FT_SWEEP_MAX_F4; p++) {
        double xx = ft_sweep_x(a, st, p);
        if (a->pt[p].duplicate || !(isfinite(xx) && xx >= 1.0 && in[p].R > 0 && isfinite(in[p].h)))
            continue;
        x[n] = xx;
        R[n] = in[p].R;
        Re[n] = in[p].R_err;
        h[n] = in[p].h;
        n++;
    }
    ft_error err = ft_fit_walls(x, R, Re, h, n, &st->f7_slope, &st->f7_chi0, &st->f7_birge);
    return err == FT_ERR_NOMEM ? err : FT_OK;
}

ft_error ft_sweep_stats_compute(const ft_sweep_analysis *a, const sweep_in *in, sweep_stats *st)
{
    for (size_t b = 0; b < a->n_boxes; b++) {
        ft_error err = box_f2(a, in, b, &st->box[b]);
        if (err != FT_OK)
            return err;
        box_rise(a, in, b, &st->box[b]);
    }
    ft_error err = fit_f4(a, in, st);
    return err == FT_OK ? fit_f7(a, in, st) : err;
}

/* ------------------------------------------------------------- F3 */

/* F2 of a box determines every parameter: each error below its value's
 * size (a threshold with an undetermined width s is no threshold). */
static bool f2_determined(const ft_fit_result *f2)
{
    bool all = f2->converged;
    for (size_t j = 0; j < 4 && all; j++)
        all = f2->error[j] < fabs(f2->value[j]);
    return all;
}

void ft_sweep_f3_choose(ft_sweep_analysis *a)
{
    a->n_f3 = 0;
    for (size_t b = 0; b < a->n_boxes && a->n_f3 < FT_SWEEP_MAX_BOXES; b++) {
        const sweep_box *bx = &a->boxes[b];
        const sweep_box_stats *bs = &a->st.box[b];
        bool square = isnan(bx->height) || bx->height == bx->width;
        if (!square || !isfinite(bx->width) || !f2_determined(&bs->f2) || !(bs->wc_err > 0))
            continue;
        a->f3_in[a->n_f3] = b;
        a->f3_sigma[a->n_f3] = bs->wc_err; /* F2's error, Birge-scaled */
        a->n_f3++;
    }
}

ft_error ft_sweep_f3(const ft_sweep_analysis *a, const double *wc, ft_fit_result *origin,
                     ft_fit_result *line)
{
    double L[FT_SWEEP_MAX_BOXES], y[FT_SWEEP_MAX_BOXES];
    size_t n = a->n_f3;
    memset(origin, 0, sizeof *origin);
    memset(line, 0, sizeof *line);
    for (size_t k = 0; k < n; k++) {
        L[k] = a->boxes[a->f3_in[k]].width;
        y[k] = wc[a->f3_in[k]];
    }
    ft_error e1 = FT_OK, e2 = FT_OK;
    if (n >= 2)
        e1 = ft_fit_line(L, y, a->f3_sigma, n, 1, origin);
    else
        snprintf(origin->message, sizeof origin->message, "%zu boxes with a w_c*: F3 needs 2", n);
    if (n >= 3)
        e2 = ft_fit_line(L, y, a->f3_sigma, n, 0, line);
    else
        snprintf(line->message, sizeof line->message, "%zu boxes with a w_c*: F3 needs 3", n);
    return e1 == FT_ERR_NOMEM || e2 == FT_ERR_NOMEM ? FT_ERR_NOMEM : FT_OK;
}

/* --------------------------------------------------- A6's bootstrap */

/* A resample's analysis of every point, reused for a multiset met again:
 * per point, the sorted picks seen and their inputs. */
typedef struct point_cache {
    size_t *keys; /* seen x seeds */
    sweep_in *in;
    size_t seen, room;
} point_cache;

typedef struct boot_run {
    ft_sweep_analysis *a;
    gsl_rng *rng;
    point_cache *cache;
    size_t *pick;    /* the largest number of seeds */
    double *scratch; /* 6 x windows + 2 x seeds */
    sweep_in *in;    /* n_pts */
    sweep_stats st;  /* a resample's */
    double *values;  /* resamples x k */
    size_t k;
} boot_run;

static void sort_picks(size_t *v, size_t n)
{
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && v[j - 1] > v[j]; j--) {
            size_t t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
}

/* Point p's inputs on the sorted picks (A1, A2, A5 redone, F1 where the
 * rule needs it). */
static ft_error point_inputs(boot_run *br, size_t p, const size_t *pick, size_t n, sweep_in *out)
{
    const sweep_point *pt = &br->a->pt[p];
    point_cache *c = &br->cache[p];
    for (size_t r = 0; r < c->seen; r++)
        if (memcmp(c->keys + r * n, pick, n * sizeof *pick) == 0) {
            *out = c->in[r];
            return FT_OK;
        }
    size_t w = pt->sum.windows ? pt->sum.windows : 1;
    ft_point_core core;
    memset(&core, 0, sizeof core);
    core.window_rho = br->scratch;
    core.window_sigma = br->scratch + w;
    core.window_mu = br->scratch + 2 * w;
    core.window_mu_err = br->scratch + 3 * w;
    ft_error err = ft_point_core_compute(&pt->sum, pick, n, 0, br->scratch + 4 * w, &core);
    if (err != FT_OK)
        return err;
    double nsum = 0;
    for (size_t i = 0; i < n; i++)
        nsum += pt->sum.n_last[pick[i]] / (double)n;
    double h = nsum / (core.late[0] * pt->width);
    *out = (sweep_in){core.rho_inf, core.rho_inf_err, core.late[1], core.late_err[1],
                      isfinite(h) && h > 0 ? h : pt->height};
    if (c->seen == c->room) {
        size_t room = c->room ? 2 * c->room : 16;
        size_t *keys = realloc(c->keys, room * n * sizeof *keys);
        if (keys == NULL)
            return FT_ERR_NOMEM;
        c->keys = keys;
        sweep_in *in = realloc(c->in, room * sizeof *in);
        if (in == NULL)
            return FT_ERR_NOMEM;
        c->in = in;
        c->room = room;
    }
    memcpy(c->keys + c->seen * n, pick, n * sizeof *pick);
    c->in[c->seen++] = *out;
    return FT_OK;
}

/* Resample r: the picks of every point in order, the sweep's statistics
 * on them, and their values into br->values (F3 later). */
static ft_error one_resample(boot_run *br, size_t r)
{
    ft_sweep_analysis *a = br->a;
    double *v = br->values + r * br->k;
    for (size_t p = 0; p < a->n_pts; p++) {
        size_t n = a->pt[p].loaded;
        for (size_t i = 0; i < n; i++)
            br->pick[i] = (size_t)gsl_rng_uniform_int(br->rng, (unsigned long)n);
        sort_picks(br->pick, n);
        ft_error err = point_inputs(br, p, br->pick, n, &br->in[p]);
        if (err != FT_OK)
            return err;
        v[Q_AT(a, Q_GLOBAL) + p] = br->in[p].rho_inf;
    }
    ft_error err = ft_sweep_stats_compute(a, br->in, &br->st);
    if (err != FT_OK)
        return err;
    for (size_t b = 0; b < a->n_boxes; b++) {
        v[Q_BOX_WC(b)] = br->st.box[b].wc_star;
        v[Q_BOX_RISE(b)] = br->st.box[b].rise;
    }
    for (size_t u = 0; u < 3; u++)
        v[Q_AT(a, Q_F4_ROWS + u)] = br->st.f4[u].converged ? br->st.f4[u].value[0] : NAN;
    v[Q_AT(a, Q_F7_SLOPE)] = br->st.f7_slope.converged ? br->st.f7_slope.value[1] : NAN;
    return FT_OK;
}

/* F3 on every resample's w_c* (the weights of the full data), when every
 * box F3 takes has one there. */
static ft_error resampled_f3(boot_run *br)
{
    ft_sweep_analysis *a = br->a;
    double *wc = malloc((a->n_boxes + 1) * sizeof *wc);
    if (wc == NULL)
        return FT_ERR_NOMEM;
    ft_error err = FT_OK;
    for (size_t r = 0; r < a->resamples && err == FT_OK; r++) {
        double *v = br->values + r * br->k;
        bool all = true;
        for (size_t b = 0; b < a->n_boxes; b++)
            wc[b] = v[Q_BOX_WC(b)];
        for (size_t k = 0; k < a->n_f3; k++)
            all &= isfinite(wc[a->f3_in[k]]);
        ft_fit_result o, l;
        if (all)
            err = ft_sweep_f3(a, wc, &o, &l);
        v[Q_AT(a, Q_F3_ORIGIN)] = all && o.converged ? o.value[0] : NAN;
        v[Q_AT(a, Q_F3_INTERCEPT)] = all && l.converged ? l.value[0] : NAN;
        v[Q_AT(a, Q_F3_SLOPE)] = all && l.converged ? l.value[1] : NAN;
    }
    free(wc);
    return err;
}

static void quiet(const char *reason, const char *file, int line, int gsl_errno)
{
    (void)reason, (void)file, (void)line, (void)gsl_errno;
}

static ft_error boot_alloc(boot_run *br, size_t most_seeds, size_t most_windows)
{
    ft_sweep_analysis *a = br->a;
    br->k = Q_AT(a, Q_GLOBAL) + a->n_pts;
    gsl_error_handler_t *host = gsl_set_error_handler(quiet);
    br->rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_set_error_handler(host);
    br->cache = calloc(a->n_pts + 1, sizeof *br->cache);
    br->pick = malloc((most_seeds + 1) * sizeof *br->pick);
    br->scratch = malloc((6 * most_windows + 2 * most_seeds + 2) * sizeof *br->scratch);
    br->in = calloc(a->n_pts + 1, sizeof *br->in);
    br->values = a->resamples <= SIZE_MAX / sizeof(double) / br->k
                     ? malloc(a->resamples * br->k * sizeof *br->values)
                     : NULL;
    a->q = calloc(br->k, sizeof *a->q);
    if (!br->rng || !br->cache || !br->pick || !br->scratch || !br->in || !br->values || !a->q)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < a->resamples * br->k; i++)
        br->values[i] = NAN; /* F3's, until resampled_f3 */
    return ft_sweep_stats_alloc(a, &br->st);
}

static void boot_free(boot_run *br)
{
    for (size_t p = 0; br->cache != NULL && p < br->a->n_pts; p++) {
        free(br->cache[p].keys);
        free(br->cache[p].in);
    }
    free(br->cache);
    gsl_rng_free(br->rng);
    free(br->pick);
    free(br->scratch);
    free(br->in);
    free(br->values);
    ft_sweep_stats_free(&br->st);
}

/* Every quantity's summary over the resamples. */
static ft_error summarise_all(boot_run *br)
{
    ft_sweep_analysis *a = br->a;
    double *scratch = malloc((a->resamples + 1) * sizeof *scratch);
    if (scratch == NULL)
        return FT_ERR_NOMEM;
    for (size_t j = 0; j < br->k; j++)
        ft_bootstrap_summarise(br->values, br->k, a->resamples, j, scratch, &a->q[j]);
    for (size_t p = 0; p < a->n_pts; p++)
        a->pt[p].boot_rho_inf = a->q[Q_AT(a, Q_GLOBAL) + p];
    free(scratch);
    return FT_OK;
}

static ft_error run_bootstrap(boot_run *br, unsigned long seed)
{
    ft_sweep_analysis *a = br->a;
    gsl_rng_set(br->rng, seed);
    ft_error err = FT_OK;
    for (size_t r = 0; r < a->resamples && err == FT_OK; r++)
        err = one_resample(br, r);
    if (err == FT_OK)
        err = resampled_f3(br);
    if (err == FT_OK)
        err = summarise_all(br);
    if (err == FT_OK)
        a->boot = true;
    return err;
}

ft_error ft_sweep_analysis_bootstrap(ft_sweep_analysis *a, size_t resamples, unsigned long seed,
                                     ft_diag *diag)
{
    if (a == NULL)
        return FT_ERR_ARG;
    ft_diag_clear(diag);
    if (!a->ran || a->boot) {
        ft_diag_set(diag, FT_ERR_STATE, "", 0, 0,
                    a->ran ? "the sweep has been bootstrapped already"
                           : "the sweep analysis has not run");
        return FT_ERR_STATE;
    }
    if (resamples < 2 || resamples > 100000 || seed == 0 || seed > 0xffffffffUL) {
        ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0,
                    "the bootstrap takes 2 to 100000 resamples and a seed from 1 to 4294967295");
        return FT_ERR_RANGE;
    }
    size_t most_seeds = 1, most_windows = 1;
    for (size_t p = 0; p < a->n_pts; p++) {
        most_seeds = a->pt[p].loaded > most_seeds ? a->pt[p].loaded : most_seeds;
        most_windows = a->pt[p].sum.windows > most_windows ? a->pt[p].sum.windows : most_windows;
    }
    a->resamples = resamples;
    boot_run br;
    memset(&br, 0, sizeof br);
    br.a = a;
    ft_error err = boot_alloc(&br, most_seeds, most_windows);
    if (err == FT_OK)
        err = run_bootstrap(&br, seed);
    boot_free(&br);
    if (err != FT_OK) {
        free(a->q);
        a->q = NULL;
        a->boot = false;
        a->resamples = 0;
        ft_diag_set(diag, err, "", 0, 0, "%s", ft_error_message(err));
    }
    return err;
}
