/* precision.c - the loads of R10 in other arithmetics (spec/MODEL.md R15):
 * binary32 (float), the x87 80-bit format (long double) and exact
 * arithmetic, for measuring what binary64 costs in accuracy and what the
 * others cost in time.
 *
 * The geometry (who gives to whom, in which order) is R9/R10's, from
 * loads.c's ft_obstacle_of; only the arithmetic changes.  Every input of
 * the model is binary64 (q, w_c, the weight 1), so every exact value is a
 * dyadic rational m 2^e: the exact mode keeps values in that form (a GMP
 * integer and an exponent), which needs no gcd, unlike mpq_t. */
#include "ft_internal.h"

#include <float.h>
#include <gmp.h>
#include <math.h>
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

/* The grains in R10's evaluation order, with their two obstacles (a: the
 * axis direction), computed once for every arithmetic. */
typedef struct step {
    size_t site;
    ft_obstacle a, b;
} step;

static void plan(const ft_config *cfg, step *out)
{
    size_t k = 0;
    for (int32_t y = cfg->H - 1; y >= 0; y--) {
        int32_t first = y & 1, last = 2 * cfg->L - 2 - (y & 1);
        for (int pass = 0; pass < 2; pass++) /* A ascending, then B descending */
            for (int32_t i = 0; i <= (last - first) / 2; i++) {
                int32_t x = pass == 0 ? first + 2 * i : last - 2 * i;
                size_t s = ft_site_index(cfg->L, x, y);
                int32_t g = cfg->grain_at[s];
                ft_orient o = pass == 0 ? FT_A : FT_B;
                if (g < 0 || cfg->grains[g].o != o)
                    continue;
                out[k].site = s;
                out[k].a = ft_obstacle_of(cfg, x, y, o == FT_A ? FT_DL : FT_DR);
                out[k].b = ft_obstacle_of(cfg, x, y, o == FT_A ? FT_DR : FT_DL);
                k++;
            }
    }
}

static bool effective(ft_obstacle ob, bool frozen)
{
    return ob.kind == FT_OBS_GRAIN || ob.kind == FT_OBS_FLOOR ||
           ((ob.kind == FT_OBS_WALL_LEFT || ob.kind == FT_OBS_WALL_RIGHT) && frozen);
}

/* Where a share goes: a site's load, or one of the totals F, WL, WR (at
 * n_sites + 0, 1, 2) ; U is n_sites + 3. */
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

/* R10 in a floating type T: v has n_sites + 4 entries (loads, then F, WL,
 * WR, U).  Frozen is decided by comparing the load with w_c exactly, in W,
 * a type that holds both exactly. */
#define DEFINE_PASS(NAME, T, W)                                                                  \
    static void NAME(const ft_config *cfg, const step *st, double w_c, double q, T *v,          \
                     uint8_t *frozen, size_t *n_frozen)                                          \
    {                                                                                            \
        T qt = (T)q;                                                                             \
        for (size_t s = 0; s < cfg->n_sites + 4; s++)                                            \
            v[s] = (T)(s < cfg->n_sites && cfg->grain_at[s] >= 0 ? 1 : 0);                       \
        *n_frozen = 0;                                                                           \
        for (size_t k = 0; k < cfg->n; k++) {                                                    \
            T load = v[st[k].site];                                                              \
            bool fz = (W)load >= (W)w_c;                                                         \
            frozen[st[k].site] = fz;                                                             \
            *n_frozen += fz;                                                                     \
            bool ea = effective(st[k].a, fz), eb = effective(st[k].b, fz);                       \
            if (ea && eb) {                                                                      \
                T share = qt * load;                                                             \
                v[slot(cfg, st[k].a)] += share;                                                  \
                v[slot(cfg, st[k].b)] += load - share;                                           \
            } else if (ea) {                                                                     \
                v[slot(cfg, st[k].a)] += load;                                                   \
            } else if (eb) {                                                                     \
                v[slot(cfg, st[k].b)] += load;                                                   \
            } else {                                                                             \
                v[cfg->n_sites + 3] += load;                                                     \
            }                                                                                    \
        }                                                                                        \
    }
DEFINE_PASS(pass_float, float, double)
DEFINE_PASS(pass_long_double, long double, long double)

/* ------------------------------------------------ exact dyadic numbers */

/* m 2^e, m >= 0 (every value of R10 is non-negative); 0 has m = 0. */
typedef struct dy {
    mpz_t m;
    long e;
} dy;

static void dy_init(dy *x) { mpz_init(x->m), x->e = 0; }
static void dy_clear(dy *x) { mpz_clear(x->m); }

/* The exact value of a finite double. */
static void dy_set_d(dy *x, double d)
{
    int e;
    double f = frexp(d, &e); /* d = f 2^e, 0.5 <= |f| < 1 */
    mpz_set_d(x->m, ldexp(f, 53)); /* an integer: exact */
    x->e = (long)e - 53;
}

static void dy_set_ld(dy *x, long double d)
{
    int e;
    long double f = frexpl(d, &e);
    /* 64 bits of mantissa, 32 at a time (mpz_set_d takes doubles) */
    long double hi = floorl(ldexpl(f, 32)), lo = ldexpl(f, 64) - ldexpl(hi, 32);
    mpz_set_d(x->m, (double)hi);
    mpz_mul_2exp(x->m, x->m, 32);
    mpz_t t;
    mpz_init_set_d(t, (double)lo);
    mpz_add(x->m, x->m, t);
    mpz_clear(t);
    x->e = (long)e - 64;
}

/* Brings a and b to a common exponent (the smaller) in place. */
static void dy_align(dy *a, dy *b)
{
    if (mpz_sgn(a->m) == 0)
        a->e = b->e;
    else if (mpz_sgn(b->m) == 0)
        b->e = a->e;
    else if (a->e > b->e) {
        mpz_mul_2exp(a->m, a->m, (mp_bitcnt_t)(a->e - b->e));
        a->e = b->e;
    } else if (b->e > a->e) {
        mpz_mul_2exp(b->m, b->m, (mp_bitcnt_t)(b->e - a->e));
        b->e = a->e;
    }
}

/* Strips trailing zero bits, keeping the numbers short. */
static void dy_norm(dy *x)
{
    if (mpz_sgn(x->m) == 0) {
        x->e = 0;
        return;
    }
    mp_bitcnt_t z = mpz_scan1(x->m, 0);
    if (z > 0) {
        mpz_fdiv_q_2exp(x->m, x->m, z);
        x->e += (long)z;
    }
}

/* r += a (r and a distinct; a is left aligned, same value). */
static void dy_add(dy *r, dy *a)
{
    dy_align(r, a);
    mpz_add(r->m, r->m, a->m);
    dy_norm(r);
    dy_norm(a);
}

/* Sign of a - b. */
static int dy_cmp(dy *a, dy *b)
{
    dy_align(a, b);
    int c = mpz_cmp(a->m, b->m);
    dy_norm(a);
    dy_norm(b);
    return c;
}

/* The double nearest to x (ties to even), subnormals included. */
static double dy_get_d(const dy *x)
{
    if (mpz_sgn(x->m) == 0)
        return 0.0;
    long bits = (long)mpz_sizeinbase(x->m, 2);
    long top = bits - 1 + x->e; /* x in [2^top, 2^(top+1)) */
    if (top > 1023)
        return HUGE_VAL;
    long prec = top >= -1022 ? 53 : top + 1075; /* bits a double keeps there */
    long drop = bits - prec;
    if (drop <= 0)
        return ldexp(mpz_get_d(x->m), (int)x->e); /* exact */
    mpz_t r;
    mpz_init(r);
    mpz_fdiv_q_2exp(r, x->m, (mp_bitcnt_t)drop);
    int half = mpz_tstbit(x->m, (mp_bitcnt_t)(drop - 1));
    int sticky = drop >= 2 && mpz_scan1(x->m, 0) < (mp_bitcnt_t)(drop - 1);
    if (half && (sticky || mpz_odd_p(r)))
        mpz_add_ui(r, r, 1);
    double d = ldexp(mpz_get_d(r), (int)(x->e + drop)); /* r < 2^54: exact, then exact scaling */
    mpz_clear(r);
    return d;
}

/* R10 exactly: v has n_sites + 4 entries as in DEFINE_PASS. */
static void pass_exact(const ft_config *cfg, const step *st, double w_c, double q, dy *v,
                       uint8_t *frozen, size_t *n_frozen)
{
    dy qx, wx, share, rest;
    dy_init(&qx), dy_init(&wx), dy_init(&share), dy_init(&rest);
    dy_set_d(&qx, q);
    dy_norm(&qx);
    bool finite = isfinite(w_c);
    if (finite) {
        dy_set_d(&wx, w_c);
        dy_norm(&wx);
    }
    for (size_t s = 0; s < cfg->n_sites + 4; s++) {
        mpz_set_ui(v[s].m, s < cfg->n_sites && cfg->grain_at[s] >= 0 ? 1u : 0u);
        v[s].e = 0;
    }
    *n_frozen = 0;
    for (size_t k = 0; k < cfg->n; k++) {
        dy *load = &v[st[k].site];
        bool fz = finite && dy_cmp(load, &wx) >= 0;
        frozen[st[k].site] = fz;
        *n_frozen += fz;
        bool ea = effective(st[k].a, fz), eb = effective(st[k].b, fz);
        if (ea && eb) {
            mpz_mul(share.m, qx.m, load->m);
            share.e = qx.e + load->e;
            dy_norm(&share);
            mpz_set(rest.m, load->m);
            rest.e = load->e;
            dy_align(&rest, &share);
            mpz_sub(rest.m, rest.m, share.m);
            dy_norm(&rest);
            dy_norm(&share);
            dy_add(&v[slot(cfg, st[k].a)], &share);
            dy_add(&v[slot(cfg, st[k].b)], &rest);
        } else if (ea || eb) {
            mpz_set(share.m, load->m);
            share.e = load->e;
            dy_add(&v[slot(cfg, ea ? st[k].a : st[k].b)], &share);
        } else {
            mpz_set(share.m, load->m);
            share.e = load->e;
            dy_add(&v[cfg->n_sites + 3], &share);
        }
    }
    dy_clear(&qx), dy_clear(&wx), dy_clear(&share), dy_clear(&rest);
}

static dy *dy_array(size_t n)
{
    dy *v = malloc(n * sizeof *v);
    if (v != NULL)
        for (size_t i = 0; i < n; i++)
            dy_init(&v[i]);
    return v;
}

static void dy_array_free(dy *v, size_t n)
{
    if (v == NULL)
        return;
    for (size_t i = 0; i < n; i++)
        dy_clear(&v[i]);
    free(v);
}

/* ------------------------------------------------------------- public */

/* The values of one mode, each exactly as a dyadic number: loads (n_sites)
 * then F, WL, WR, U; frozen flags by site. */
static ft_error compute_exactly(const ft_config *cfg, const step *st, double w_c, double q,
                                ft_precision p, dy *out, uint8_t *frozen, size_t *n_frozen)
{
    size_t n = cfg->n_sites + 4;
    switch (p) {
    case FT_PRECISION_EXACT: pass_exact(cfg, st, w_c, q, out, frozen, n_frozen); return FT_OK;
    case FT_PRECISION_DOUBLE: {
        ft_loads ld;
        ft_error err = ft_loads_init(&ld, cfg);
        if (err != FT_OK)
            return err;
        ft_loads_compute(cfg, w_c, q, &ld);
        for (size_t s = 0; s < cfg->n_sites; s++)
            dy_set_d(&out[s], ld.load[s]);
        dy_set_d(&out[n - 4], ld.totals.F);
        dy_set_d(&out[n - 3], ld.totals.WL);
        dy_set_d(&out[n - 2], ld.totals.WR);
        dy_set_d(&out[n - 1], ld.totals.U);
        memcpy(frozen, ld.frozen, cfg->n_sites);
        *n_frozen = ld.totals.n_frozen;
        ft_loads_release(&ld);
        break;
    }
    case FT_PRECISION_FLOAT: {
        float *v = malloc(n * sizeof *v);
        if (v == NULL)
            return FT_ERR_NOMEM;
        pass_float(cfg, st, w_c, q, v, frozen, n_frozen);
        for (size_t s = 0; s < n; s++)
            dy_set_d(&out[s], (double)v[s]);
        free(v);
        break;
    }
    case FT_PRECISION_LONG_DOUBLE: {
        long double *v = malloc(n * sizeof *v);
        if (v == NULL)
            return FT_ERR_NOMEM;
        pass_long_double(cfg, st, w_c, q, v, frozen, n_frozen);
        for (size_t s = 0; s < n; s++)
            dy_set_ld(&out[s], v[s]);
        free(v);
        break;
    }
    }
    for (size_t s = 0; s < n; s++)
        dy_norm(&out[s]);
    return FT_OK;
}

/* Scratch space for one box and one mode, so that a run allocates once. */
struct ft_precision_work {
    ft_precision p;
    size_t n_sites;
    step *st;       /* capacity n_sites */
    float *vf;      /* n_sites + 4, float */
    long double *vl; /* n_sites + 4, long double */
    dy *vx;         /* n_sites + 4, exact */
};

void ft_precision_work_free(ft_precision_work *w)
{
    if (w == NULL)
        return;
    free(w->st);
    free(w->vf);
    free(w->vl);
    dy_array_free(w->vx, w->n_sites + 4);
    free(w);
}

ft_error ft_precision_work_new(const ft_config *cfg, ft_precision p, ft_precision_work **out)
{
    *out = NULL;
    if (cfg->n_sites > FT_MAX_SITES) /* a box of ft_config_new: never */
        return FT_ERR_SIZE;
    ft_precision_work *w = calloc(1, sizeof *w);
    if (w == NULL)
        return FT_ERR_NOMEM;
    w->p = p;
    w->n_sites = cfg->n_sites;
    size_t n = cfg->n_sites + 4;
    w->st = malloc((cfg->n_sites ? cfg->n_sites : 1) * sizeof *w->st);
    bool ok = w->st != NULL;
    if (ok && p == FT_PRECISION_FLOAT)
        ok = (w->vf = malloc(n * sizeof *w->vf)) != NULL;
    if (ok && p == FT_PRECISION_LONG_DOUBLE)
        ok = (w->vl = malloc(n * sizeof *w->vl)) != NULL;
    if (ok && p == FT_PRECISION_EXACT)
        ok = (w->vx = dy_array(n)) != NULL;
    if (!ok) {
        ft_precision_work_free(w);
        return FT_ERR_NOMEM;
    }
    *out = w;
    return FT_OK;
}

void ft_loads_compute_work(ft_precision_work *w, const ft_config *cfg, double w_c, double q,
                           ft_loads *loads)
{
    if (w->p == FT_PRECISION_DOUBLE) { /* R10 itself */
        ft_loads_compute(cfg, w_c, q, loads);
        return;
    }
    plan(cfg, w->st);
    size_t n = cfg->n_sites + 4;
    memset(loads->frozen, 0, cfg->n_sites);
    size_t nf = 0;
    if (w->p == FT_PRECISION_EXACT) {
        dy *v = w->vx;
        pass_exact(cfg, w->st, w_c, q, v, loads->frozen, &nf);
        for (size_t s = 0; s < cfg->n_sites; s++)
            loads->load[s] = dy_get_d(&v[s]);
        loads->totals = (ft_totals){dy_get_d(&v[n - 4]), dy_get_d(&v[n - 3]), dy_get_d(&v[n - 2]),
                                    dy_get_d(&v[n - 1]), nf};
    } else if (w->p == FT_PRECISION_FLOAT) {
        float *v = w->vf;
        pass_float(cfg, w->st, w_c, q, v, loads->frozen, &nf);
        for (size_t s = 0; s < cfg->n_sites; s++)
            loads->load[s] = (double)v[s];
        loads->totals = (ft_totals){v[n - 4], v[n - 3], v[n - 2], v[n - 1], nf};
    } else {
        long double *v = w->vl;
        pass_long_double(cfg, w->st, w_c, q, v, loads->frozen, &nf);
        for (size_t s = 0; s < cfg->n_sites; s++)
            loads->load[s] = (double)v[s]; /* rounded to nearest */
        loads->totals = (ft_totals){(double)v[n - 4], (double)v[n - 3], (double)v[n - 2],
                                    (double)v[n - 1], nf};
    }
}

ft_error ft_loads_compute_in(const ft_config *cfg, double w_c, double q, ft_precision p,
                             ft_loads *loads)
{
    ft_precision_work *w = NULL;
    ft_error err = ft_precision_work_new(cfg, p, &w);
    if (err != FT_OK)
        return err;
    ft_loads_compute_work(w, cfg, w_c, q, loads);
    ft_precision_work_free(w);
    return FT_OK;
}

/* |a - b| and |a - b| / |b|, rounded to nearest (b > 0 for the relative). */
static void difference(dy *a, dy *b, double *abs_err, double *rel_err)
{
    dy d;
    dy_init(&d);
    dy_align(a, b);
    mpz_sub(d.m, a->m, b->m);
    mpz_abs(d.m, d.m);
    d.e = a->e;
    dy_norm(a);
    dy_norm(b);
    dy_norm(&d);
    *abs_err = dy_get_d(&d);
    if (rel_err != NULL) {
        /* the quotient need not be exact: a relative error is reported to
         * a few digits */
        double bd = dy_get_d(b);
        *rel_err = bd > 0 ? *abs_err / bd : 0.0;
    }
    dy_clear(&d);
}

ft_error ft_precision_compare(const ft_config *cfg, double w_c, double q, ft_precision p,
                              ft_precision_error *out)
{
    memset(out, 0, sizeof *out);
    out->grains = cfg->n;
    if (cfg->n_sites > FT_MAX_SITES) /* a box of ft_config_new: never */
        return FT_ERR_SIZE;
    step *st = malloc((cfg->n_sites ? cfg->n_sites : 1) * sizeof *st);
    if (st == NULL)
        return FT_ERR_NOMEM;
    plan(cfg, st);
    ft_error err = FT_OK;
    size_t n = cfg->n_sites + 4;
    dy *ex = dy_array(n), *md = dy_array(n);
    uint8_t *fz_ex = calloc(n, 1), *fz_md = calloc(n, 1);
    size_t nf_ex = 0, nf_md = 0;
    if (ex == NULL || md == NULL || fz_ex == NULL || fz_md == NULL)
        err = FT_ERR_NOMEM;
    if (err == FT_OK) {
        pass_exact(cfg, st, w_c, q, ex, fz_ex, &nf_ex);
        err = compute_exactly(cfg, st, w_c, q, p, md, fz_md, &nf_md);
    }
    if (err == FT_OK) {
        for (size_t s = 0; s < cfg->n_sites; s++) {
            if (cfg->grain_at[s] < 0)
                continue;
            double a, r;
            difference(&md[s], &ex[s], &a, &r);
            out->max_abs = a > out->max_abs ? a : out->max_abs;
            out->max_rel = r > out->max_rel ? r : out->max_rel;
            out->frozen_differ += fz_ex[s] != fz_md[s];
        }
        for (size_t t = n - 4; t < n; t++) {
            double a;
            difference(&md[t], &ex[t], &a, NULL);
            out->totals_abs = a > out->totals_abs ? a : out->totals_abs;
        }
        /* |F + WL + WR + U - N| of the mode's totals, exactly */
        dy sum, nn;
        dy_init(&sum), dy_init(&nn);
        for (size_t t = n - 4; t < n; t++)
            dy_add(&sum, &md[t]);
        mpz_set_ui(nn.m, (unsigned long)cfg->n);
        nn.e = 0;
        double c;
        difference(&sum, &nn, &c, NULL);
        out->conservation = c;
        dy_clear(&sum), dy_clear(&nn);
    }
    dy_array_free(ex, n);
    dy_array_free(md, n);
    free(fz_ex);
    free(fz_md);
    free(st);
    return err;
}
