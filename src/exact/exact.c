/* exact.c - the loads of R10 in exact arithmetic (spec/MODEL.md R15), and
 * the measure of the other arithmetics against it (exact.h).
 *
 * Every input of the model is binary64 (q, w_c, the weight 1), so every
 * exact value is a dyadic rational m 2^e: values are kept in that form (a
 * GMP integer and an exponent), which needs no gcd, unlike mpq_t.  The
 * geometry and the order are the model's (ft_loads_plan), the rules its
 * (ft_loads_effective); only the arithmetic is this file's.  It uses the
 * model's interface only. */
#include "frictris/exact.h"

#include <gmp.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------ exact dyadic numbers */

/* m 2^e, m >= 0 (every value of R10 is non-negative); 0 has m = 0. */
typedef struct dy {
    mpz_t m;
    long e;
} dy;

static void dy_init(dy *x) { mpz_init(x->m), x->e = 0; }
static void dy_clear(dy *x) { mpz_clear(x->m); }

/* The exact value of a finite long double (every float and double too). */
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

/* The sign of a - b. */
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

/* ------------------------------------------------------- R10 exactly */

/* Scratch space for one box: the plan of R10 and the exact values (loads
 * by site, then F, WL, WR, U). */
typedef struct exact_work {
    size_t n_sites;
    ft_loads_step *st; /* capacity n_sites */
    dy *v;             /* n_sites + 4 */
} exact_work;

static void work_free(void *work)
{
    exact_work *w = work;
    if (w == NULL)
        return;
    free(w->st);
    dy_array_free(w->v, w->n_sites + 4);
    free(w);
}

static ft_error work_new(const ft_config *cfg, void **out)
{
    *out = NULL;
    exact_work *w = calloc(1, sizeof *w);
    if (w == NULL)
        return FT_ERR_NOMEM;
    w->n_sites = ft_config_site_count(cfg);
    w->st = malloc((w->n_sites ? w->n_sites : 1) * sizeof *w->st);
    w->v = dy_array(w->n_sites + 4);
    if (w->st == NULL || w->v == NULL) {
        work_free(w);
        return FT_ERR_NOMEM;
    }
    *out = w;
    return FT_OK;
}

/* Where a share goes: a site's load, or F, WL, WR (n_sites + 0, 1, 2). */
static size_t slot(const ft_config *cfg, size_t n_sites, ft_obstacle ob)
{
    switch (ob.kind) {
    case FT_OBS_FLOOR: return n_sites;
    case FT_OBS_WALL_LEFT: return n_sites + 1;
    case FT_OBS_WALL_RIGHT: return n_sites + 2;
    case FT_OBS_GRAIN: return ft_config_site_index(cfg, ob.x, ob.y);
    case FT_OBS_NONE: break;
    }
    return n_sites + 3;
}

/* *dst += *value exactly, through scratch (value is left as it is). */
static void add_to(dy *dst, const dy *value, dy *scratch)
{
    mpz_set(scratch->m, value->m);
    scratch->e = value->e;
    dy_add(dst, scratch);
}

/* R10 exactly on cfg with the plan st of its k grains: the values into v,
 * the frozen flags by site. */
static void pass_exact(const ft_config *cfg, const ft_loads_step *st, size_t k, double w_c,
                       double q, dy *v, uint8_t *frozen, size_t *n_frozen)
{
    size_t n_sites = ft_config_site_count(cfg);
    dy qx, wx, share, rest;
    dy_init(&qx), dy_init(&wx), dy_init(&share), dy_init(&rest);
    dy_set_ld(&qx, q);
    dy_norm(&qx);
    bool finite = isfinite(w_c);
    if (finite) {
        dy_set_ld(&wx, w_c);
        dy_norm(&wx);
    }
    for (size_t s = 0; s < n_sites + 4; s++) {
        mpz_set_ui(v[s].m, 0);
        v[s].e = 0;
    }
    for (size_t j = 0; j < k; j++)
        mpz_set_ui(v[st[j].site].m, 1u); /* w_b = 1 */
    *n_frozen = 0;
    for (size_t j = 0; j < k; j++) {
        dy *load = &v[st[j].site];
        bool fz = finite && dy_cmp(load, &wx) >= 0; /* a load equal to w_c is frozen */
        frozen[st[j].site] = fz;
        *n_frozen += fz;
        bool ea = ft_loads_effective(st[j].a.kind, fz), eb = ft_loads_effective(st[j].b.kind, fz);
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
            dy_add(&v[slot(cfg, n_sites, st[j].a)], &share);
            dy_add(&v[slot(cfg, n_sites, st[j].b)], &rest);
        } else if (ea || eb) {
            add_to(&v[slot(cfg, n_sites, ea ? st[j].a : st[j].b)], load, &share);
        } else {
            add_to(&v[n_sites + 3], load, &share);
        }
    }
    dy_clear(&qx), dy_clear(&wx), dy_clear(&share), dy_clear(&rest);
}

static void compute(void *work, const ft_config *cfg, double w_c, double q, ft_loads *loads)
{
    exact_work *w = work;
    size_t n = w->n_sites + 4, nf = 0;
    size_t k = ft_loads_plan(cfg, w->st);
    memset(loads->frozen, 0, w->n_sites);
    pass_exact(cfg, w->st, k, w_c, q, w->v, loads->frozen, &nf);
    for (size_t s = 0; s < w->n_sites; s++)
        loads->load[s] = dy_get_d(&w->v[s]);
    loads->totals = (ft_totals){dy_get_d(&w->v[n - 4]), dy_get_d(&w->v[n - 3]),
                                dy_get_d(&w->v[n - 2]), dy_get_d(&w->v[n - 1]), nf};
}

const ft_loads_backend *ft_exact_backend(void)
{
    static const ft_loads_backend backend = {"exact", work_new, work_free, compute};
    return &backend;
}

/* ------------------------------------------------------- measurement */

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

/* The mode p's values (by site, then F, WL, WR, U), each exactly. */
static ft_error mode_values(const ft_config *cfg, const ft_loads_step *st, size_t k, double w_c,
                            double q, ft_precision p, dy *out, uint8_t *frozen, size_t *n_frozen)
{
    size_t n = ft_config_site_count(cfg) + 4;
    if (p == FT_PRECISION_EXACT) {
        pass_exact(cfg, st, k, w_c, q, out, frozen, n_frozen);
        return FT_OK;
    }
    long double *v = malloc(n * sizeof *v);
    if (v == NULL)
        return FT_ERR_NOMEM;
    ft_error err = ft_loads_compute_wide(cfg, w_c, q, p, v, frozen, n_frozen);
    for (size_t s = 0; err == FT_OK && s < n; s++) {
        dy_set_ld(&out[s], v[s]);
        dy_norm(&out[s]);
    }
    free(v);
    return err;
}

/* The errors of md against ex, grain by grain and total by total. */
static void measure(const ft_config *cfg, const ft_loads_step *st, size_t k, dy *md, dy *ex,
                    const uint8_t *fz_md, const uint8_t *fz_ex, ft_exact_error *out)
{
    size_t n = ft_config_site_count(cfg) + 4;
    for (size_t j = 0; j < k; j++) {
        size_t s = st[j].site;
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
    mpz_set_ui(nn.m, (unsigned long)k);
    nn.e = 0;
    difference(&sum, &nn, &out->conservation, NULL);
    dy_clear(&sum), dy_clear(&nn);
}

ft_error ft_exact_compare(const ft_config *cfg, double w_c, double q, ft_precision p,
                          ft_exact_error *out)
{
    memset(out, 0, sizeof *out);
    size_t sites = ft_config_site_count(cfg), n = sites + 4;
    ft_loads_step *st = malloc((sites ? sites : 1) * sizeof *st);
    dy *ex = dy_array(n), *md = dy_array(n);
    uint8_t *fz_ex = calloc(n, 1), *fz_md = calloc(n, 1);
    ft_error err = FT_OK;
    if (st == NULL || ex == NULL || md == NULL || fz_ex == NULL || fz_md == NULL)
        err = FT_ERR_NOMEM;
    size_t nf_ex = 0, nf_md = 0, k = 0;
    if (err == FT_OK) {
        k = ft_loads_plan(cfg, st);
        pass_exact(cfg, st, k, w_c, q, ex, fz_ex, &nf_ex);
        err = mode_values(cfg, st, k, w_c, q, p, md, fz_md, &nf_md);
    }
    if (err == FT_OK) {
        out->grains = k;
        measure(cfg, st, k, md, ex, fz_md, fz_ex, out);
    }
    dy_array_free(ex, n);
    dy_array_free(md, n);
    free(fz_ex);
    free(fz_md);
    free(st);
    if (err != FT_OK)
        memset(out, 0, sizeof *out);
    return err;
}
