/* precision.c - the loads of R10 in other arithmetics (spec/MODEL.md R15):
 * binary32 (float) and the x87 80-bit format (long double) here, and the
 * exact arithmetic through the hook of a backend (frictris_exact), for
 * measuring what binary64 costs in accuracy and what the others cost in
 * time.
 *
 * The geometry (who gives to whom, in which order) is R9/R10's, from
 * ft_loads_plan; the rules are rules.h's; only the arithmetic changes. */
#include "precision.h"

#include "model_internal.h"
#include "rules.h"

#include <stdlib.h>
#include <string.h>

const char *ft_precision_name(ft_precision p)
{
    switch (p) {
    case FT_PRECISION_DOUBLE: return "double";
    case FT_PRECISION_FLOAT: return "float";
    case FT_PRECISION_LONG_DOUBLE: return "long_double";
    case FT_PRECISION_EXACT: return "exact";
    }
    return "?";
}

/* Where a share goes: a site's load, or one of the totals F, WL, WR (at
 * n_sites + 0, 1, 2); U is n_sites + 3. */
static size_t slot(const ft_config *cfg, ft_obstacle ob)
{
    switch (ob.kind) {
    case FT_OBS_FLOOR: return cfg->n_sites;
    case FT_OBS_WALL_LEFT: return cfg->n_sites + 1;
    case FT_OBS_WALL_RIGHT: return cfg->n_sites + 2;
    case FT_OBS_GRAIN: return ft_site_index(cfg->L, ob.x, ob.y);
    case FT_OBS_NONE: break;
    }
    return cfg->n_sites + 3;
}

FT_RULE_DEFINE_SHARES(shares_float, float)
FT_RULE_DEFINE_SHARES(shares_long_double, long double)

/* R10 in a floating type T: v has n_sites + 4 entries (loads, then F, WL,
 * WR, U).  Frozen is decided by comparing the load with w_c exactly, in W,
 * a type that holds both exactly. */
#define DEFINE_PASS(NAME, T, W, SHARES)                                                            \
    static void NAME(const ft_config *cfg, const ft_loads_step *st, double w_c, double q, T *v,    \
                     uint8_t *frozen, size_t *n_frozen)                                            \
    {                                                                                              \
        T qt = (T)q;                                                                               \
        for (size_t s = 0; s < cfg->n_sites + 4; s++)                                              \
            v[s] = (T)(s < cfg->n_sites && cfg->grain_at[s] >= 0 ? 1 : 0);                         \
        *n_frozen = 0;                                                                             \
        for (size_t k = 0; k < cfg->n; k++) {                                                      \
            T load = v[st[k].site], va, vb;                                                        \
            bool fz = (W)load >= (W)w_c;                                                           \
            frozen[st[k].site] = fz;                                                               \
            *n_frozen += fz;                                                                       \
            bool ea = ft_rule_effective(st[k].a.kind, fz);                                         \
            bool eb = ft_rule_effective(st[k].b.kind, fz);                                         \
            if (!SHARES(load, qt, ea, eb, &va, &vb)) {                                             \
                v[cfg->n_sites + 3] += load;                                                       \
                continue;                                                                          \
            }                                                                                      \
            if (ea)                                                                                \
                v[slot(cfg, st[k].a)] += va;                                                       \
            if (eb)                                                                                \
                v[slot(cfg, st[k].b)] += vb;                                                       \
        }                                                                                          \
    }
DEFINE_PASS(pass_float, float, double, shares_float)
DEFINE_PASS(pass_long_double, long double, long double, shares_long_double)

/* Scratch space for one box and one arithmetic, so that a run allocates
 * once. */
struct ft_precision_work {
    ft_precision p;
    size_t n_sites;
    ft_loads_step *st; /* capacity n_sites */
    float *vf;         /* n_sites + 4, float */
    long double *vl;   /* n_sites + 4, long double */
    const ft_loads_backend *exact;
    void *exact_work;
};

void ft_precision_work_free(ft_precision_work *w)
{
    if (w == NULL)
        return;
    if (w->exact_work != NULL)
        w->exact->work_free(w->exact_work);
    free(w->st);
    free(w->vf);
    free(w->vl);
    free(w);
}

ft_error ft_precision_work_new(const ft_config *cfg, ft_precision p, const ft_loads_backend *exact,
                               ft_precision_work **out)
{
    *out = NULL;
    if ((unsigned)p >= FT_PRECISION_COUNT)
        return FT_ERR_ARG;
    if (p == FT_PRECISION_EXACT && exact == NULL)
        return FT_ERR_UNSUPPORTED;
    ft_precision_work *w = calloc(1, sizeof *w);
    if (w == NULL)
        return FT_ERR_NOMEM;
    w->p = p;
    w->n_sites = cfg->n_sites;
    size_t n = cfg->n_sites + 4;
    ft_error err = FT_OK;
    if (p == FT_PRECISION_FLOAT || p == FT_PRECISION_LONG_DOUBLE) {
        w->st = malloc((cfg->n_sites ? cfg->n_sites : 1) * sizeof *w->st);
        if (w->st == NULL)
            err = FT_ERR_NOMEM;
    }
    if (err == FT_OK && p == FT_PRECISION_FLOAT && (w->vf = malloc(n * sizeof *w->vf)) == NULL)
        err = FT_ERR_NOMEM;
    if (err == FT_OK && p == FT_PRECISION_LONG_DOUBLE &&
        (w->vl = malloc(n * sizeof *w->vl)) == NULL)
        err = FT_ERR_NOMEM;
    if (err == FT_OK && p == FT_PRECISION_EXACT) {
        w->exact = exact;
        err = exact->work_new(cfg, &w->exact_work);
    }
    if (err != FT_OK) {
        ft_precision_work_free(w);
        return err;
    }
    *out = w;
    return FT_OK;
}

void ft_precision_work_compute(ft_precision_work *w, const ft_config *cfg, double w_c, double q,
                               ft_loads *loads)
{
    size_t n = cfg->n_sites + 4, nf = 0;
    switch (w->p) {
    case FT_PRECISION_DOUBLE: (void)ft_loads_compute(cfg, w_c, q, loads); return; /* R10 itself */
    case FT_PRECISION_EXACT: w->exact->compute(w->exact_work, cfg, w_c, q, loads); return;
    case FT_PRECISION_FLOAT:
        (void)ft_loads_plan(cfg, w->st);
        memset(loads->frozen, 0, cfg->n_sites);
        pass_float(cfg, w->st, w_c, q, w->vf, loads->frozen, &nf);
        for (size_t s = 0; s < cfg->n_sites; s++)
            loads->load[s] = (double)w->vf[s];
        loads->totals = (ft_totals){w->vf[n - 4], w->vf[n - 3], w->vf[n - 2], w->vf[n - 1], nf};
        return;
    case FT_PRECISION_LONG_DOUBLE:
        (void)ft_loads_plan(cfg, w->st);
        memset(loads->frozen, 0, cfg->n_sites);
        pass_long_double(cfg, w->st, w_c, q, w->vl, loads->frozen, &nf);
        for (size_t s = 0; s < cfg->n_sites; s++)
            loads->load[s] = (double)w->vl[s]; /* rounded to nearest */
        loads->totals = (ft_totals){(double)w->vl[n - 4], (double)w->vl[n - 3],
                                    (double)w->vl[n - 2], (double)w->vl[n - 1], nf};
        return;
    }
}

ft_error ft_loads_compute_in(const ft_config *cfg, double w_c, double q, ft_precision p,
                             const ft_loads_backend *exact, ft_loads *loads)
{
    if (cfg == NULL || loads == NULL)
        return FT_ERR_ARG;
    if (loads->n_sites != cfg->n_sites)
        return FT_ERR_STATE;
    if (!ft_rule_loads_domain(w_c, q))
        return FT_ERR_RANGE;
    ft_precision_work *w = NULL;
    ft_error err = ft_precision_work_new(cfg, p, exact, &w);
    if (err != FT_OK)
        return err;
    ft_precision_work_compute(w, cfg, w_c, q, loads);
    ft_precision_work_free(w);
    return FT_OK;
}

/* The values of one mode, widened exactly to long double. */
static void widen(const ft_config *cfg, const ft_precision_work *w, const ft_loads *ld,
                  long double *values)
{
    size_t n = cfg->n_sites + 4;
    if (w->p == FT_PRECISION_FLOAT) {
        for (size_t s = 0; s < n; s++)
            values[s] = w->vf[s];
        return;
    }
    for (size_t s = 0; s < cfg->n_sites; s++)
        values[s] = ld->load[s];
    values[n - 4] = ld->totals.F;
    values[n - 3] = ld->totals.WL;
    values[n - 2] = ld->totals.WR;
    values[n - 1] = ld->totals.U;
}

ft_error ft_loads_compute_wide(const ft_config *cfg, double w_c, double q, ft_precision p,
                               long double *values, uint8_t *frozen, size_t *n_frozen)
{
    if (cfg == NULL || values == NULL || frozen == NULL || n_frozen == NULL)
        return FT_ERR_ARG;
    if (p == FT_PRECISION_EXACT || (unsigned)p >= FT_PRECISION_COUNT)
        return FT_ERR_UNSUPPORTED;
    ft_precision_work *w = NULL;
    ft_error err = ft_precision_work_new(cfg, p, NULL, &w);
    if (err != FT_OK)
        return err;
    if (p == FT_PRECISION_LONG_DOUBLE) { /* the mode's own values, unrounded */
        (void)ft_loads_plan(cfg, w->st);
        memset(frozen, 0, cfg->n_sites);
        pass_long_double(cfg, w->st, w_c, q, values, frozen, n_frozen);
        ft_precision_work_free(w);
        return FT_OK;
    }
    ft_loads ld;
    err = ft_loads_init(&ld, cfg);
    if (err == FT_OK) {
        ft_precision_work_compute(w, cfg, w_c, q, &ld);
        widen(cfg, w, &ld, values);
        memcpy(frozen, ld.frozen, cfg->n_sites);
        *n_frozen = ld.totals.n_frozen;
    }
    ft_loads_clear(&ld);
    ft_precision_work_free(w);
    return err;
}
