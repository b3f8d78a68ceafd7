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
#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>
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

/* ------------------------------------------------------------ memory */

/* The m of x = k 2^-m, k odd, for a binary64 x >= 0 (0 for 0, integers,
 * inf and NaN): R10's dyadic exponent of q, and of w_c. */
static uint64_t dyadic_exponent(double x)
{
    if (!(x > 0.0) || isinf(x))
        return 0;
    int e;
    uint64_t k = (uint64_t)ldexp(frexp(x, &e), 53); /* x = k 2^(e-53), exactly */
    long low = (long)e - 53;
    for (; (k & 1u) == 0; k >>= 1)
        low++;
    return low < 0 ? (uint64_t)-low : 0;
}

/* The bytes of a heap block of n bytes, allocator overhead included
 * (glibc: 8 bytes of header, 16-byte steps, at least 32). */
static uint64_t block_bytes(uint64_t n)
{
    uint64_t b = (n + 16 + 15) / 16 * 16;
    return b < 32 ? 32 : b;
}

/* The block of a value of at most `bits` bits: GMP asks for one limb more
 * than a result needs (mpz_add, mpz_mul_2exp), and never shrinks. */
static uint64_t value_bytes(uint64_t bits)
{
    uint64_t limbs = (bits + GMP_NUMB_BITS - 1) / GMP_NUMB_BITS + 1;
    return block_bytes(limbs * sizeof(mp_limb_t));
}

/* Bits of n (0 for 0). */
static unsigned bit_length(uint64_t n)
{
    unsigned b = 0;
    for (; n > 0; n >>= 1)
        b++;
    return b;
}

/* The values' blocks are counted one by one, and 1/8 more for the heap's
 * fragmentation as they grow (realloc), measured at 1-3%.  What does not
 * depend on the loads: exact_work and its arrays (a large
 * array is a mapping, rounded to pages), F, WL, WR, U (their exponent at
 * most e_tot) and pass_exact's scratch values (q; w_c aligned to a load,
 * up to 1024 bits more; a share and its rest), and 1 MiB for GMP's own
 * temporaries, its code as it is paged in and the allocator's pools
 * (measured at about 0.3 MiB in all on small boxes). */
static uint64_t fixed_bytes(uint64_t sites, uint64_t e_tot, uint64_t m, uint64_t w, unsigned b)
{
    uint64_t total = block_bytes(sizeof(exact_work));
    total += block_bytes(sites * sizeof(ft_loads_step)) + 4096;
    total += block_bytes((sites + 4) * sizeof(dy)) + 4096;
    uint64_t e = e_tot > w ? e_tot : w;
    total += 4 * value_bytes(e + b);
    total += 4 * value_bytes(e + m + b + 1100);
    return total + (1u << 20);
}

uint64_t ft_exact_memory_estimate(const ft_params *p)
{
    if (p == NULL)
        return 0;
    size_t sites = 0;
    if (ft_config_check_box(p->width, p->height, &sites) != FT_OK)
        return UINT64_MAX;
    uint64_t L = (uint64_t)p->width, H = (uint64_t)p->height;
    uint64_t m = dyadic_exponent(p->q), w = dyadic_exponent(p->w_c);
    unsigned b = bit_length(sites) + 1; /* a value is at most N <= sites */
    uint64_t total = 0;
    for (uint64_t y = 0; y < H; y++) {
        /* R10's theorem: a chain ending at row y has at most H - y grains
         * in a relaxed configuration, so the load is a multiple of
         * 2^-(m (H-1-y)); comparing it with w_c aligns it to w_c's
         * exponent if that is smaller */
        uint64_t e = m * (H - 1 - y);
        total += (y % 2 == 0 ? L : L - 1) * value_bytes((e > w ? e : w) + b);
    }
    return total + total / 8 + fixed_bytes(sites, m * H, m, w, b); /* + fragmentation */
}

ft_error ft_exact_memory_estimate_config(const ft_config *cfg, double w_c, double q,
                                         uint64_t *bytes)
{
    if (cfg == NULL || bytes == NULL)
        return FT_ERR_ARG;
    *bytes = 0;
    size_t sites = ft_config_site_count(cfg);
    ft_loads_step *st = malloc((sites ? sites : 1) * sizeof *st);
    uint64_t *den = calloc(sites + 4, sizeof *den); /* by slot: its exponent at most */
    if (st == NULL || den == NULL) {
        free(st);
        free(den);
        return FT_ERR_NOMEM;
    }
    uint64_t m = dyadic_exponent(q), w = dyadic_exponent(w_c);
    size_t k = ft_loads_plan(cfg, st);
    /* R10's order: every giver before its receivers; a share of a load
     * that is a multiple of 2^-e is a multiple of 2^-(e+m) when the load
     * is split (both obstacles may be effective), else the whole load */
    for (size_t j = 0; j < k; j++) {
        uint64_t e = den[st[j].site];
        bool split = st[j].a.kind != FT_OBS_NONE && st[j].b.kind != FT_OBS_NONE;
        const ft_obstacle ob[2] = {st[j].a, st[j].b};
        for (int i = 0; i < 2; i++) {
            size_t s = slot(cfg, sites, ob[i]);
            uint64_t es = e + (split ? m : 0);
            if (s < sites + 3 && den[s] < es)
                den[s] = es;
        }
        if (den[sites + 3] < e) /* U, for a grain with no obstacle */
            den[sites + 3] = e;
    }
    unsigned b = bit_length(k) + 1;
    uint64_t total = 0, e_tot = 0;
    for (size_t s = 0; s < sites; s++)
        total += value_bytes(0); /* every site's value holds a limb */
    for (size_t j = 0; j < k; j++) {
        uint64_t e = den[st[j].site];
        total += value_bytes((e > w ? e : w) + b) - value_bytes(0);
        e_tot = e > e_tot ? e : e_tot;
    }
    for (size_t t = sites; t < sites + 4; t++)
        e_tot = den[t] > e_tot ? den[t] : e_tot;
    *bytes = total + total / 8 + fixed_bytes(sites, e_tot, m, w, b); /* + fragmentation */
    free(st);
    free(den);
    return FT_OK;
}

/* GMP's memory through a handler (ft_exact_set_out_of_memory): the bytes
 * held are counted, so that a cap can bound them. */
static ft_exact_oom_handler oom_handler;
static size_t oom_cap;
static atomic_size_t held, held_peak;

/* Counts n more bytes held, unless that would pass the cap. */
static bool reserve(size_t n)
{
    size_t now = atomic_load(&held);
    do {
        if (oom_cap != 0 && (n > oom_cap || now > oom_cap - n))
            return false;
    } while (!atomic_compare_exchange_weak(&held, &now, now + n));
    size_t peak = atomic_load(&held_peak);
    while (now + n > peak && !atomic_compare_exchange_weak(&held_peak, &peak, now + n))
        ;
    return true;
}

static void release(size_t n)
{
    size_t now = atomic_load(&held);
    while (!atomic_compare_exchange_weak(&held, &now, now > n ? now - n : 0))
        ;
}

/* No return without memory: the handler ends the process or frees some,
 * and the allocation is tried again. */
static void *gmp_alloc(size_t n)
{
    for (;;) {
        if (reserve(n)) {
            void *p = malloc(n);
            if (p != NULL)
                return p;
            release(n);
        }
        oom_handler(atomic_load(&held), n);
    }
}

static void *gmp_realloc(void *old, size_t old_n, size_t n)
{
    for (;;) {
        if (n <= old_n || reserve(n - old_n)) {
            void *p = realloc(old, n);
            if (p != NULL) {
                if (n < old_n)
                    release(old_n - n);
                return p;
            }
            if (n > old_n)
                release(n - old_n);
        }
        oom_handler(atomic_load(&held), n > old_n ? n - old_n : n);
    }
}

static void gmp_free(void *p, size_t n)
{
    free(p);
    release(n);
}

void ft_exact_set_out_of_memory(ft_exact_oom_handler handler, size_t cap)
{
    oom_handler = handler;
    oom_cap = cap;
    atomic_store(&held_peak, atomic_load(&held));
    if (handler != NULL)
        mp_set_memory_functions(gmp_alloc, gmp_realloc, gmp_free);
    else
        mp_set_memory_functions(NULL, NULL, NULL); /* GMP's own */
}

void ft_exact_memory_use(size_t *in_use, size_t *peak)
{
    if (in_use == NULL || peak == NULL)
        return;
    bool ours = oom_handler != NULL;
    *in_use = ours ? atomic_load(&held) : 0;
    *peak = ours ? atomic_load(&held_peak) : 0;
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
    if (cfg == NULL)
        return FT_ERR_ARG;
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
