/* rng_internal.h - the MT19937 of R6 and the layout of a stream (not
 * installed).  One generator, written once: the reference path draws
 * through rng.c's primitives (which count every raw output and show it to
 * an observer), the fast engine through the inline ones below (which count
 * but show nothing: it refuses observers). */
#ifndef FT_RNG_INTERNAL_H
#define FT_RNG_INTERNAL_H

#include "frictris/model.h"

#define FT_MT_N 624
#define FT_MT_M 397

/* MT19937's state: 624 words and the index of the next one to temper,
 * and the block of outputs the words give (t[k] = temper(s[k]), made for
 * all 624 at each twist, a loop the compiler vectorises): an output is then
 * one load.  s and i are the state (ft_rng_get_state); t follows from s. */
typedef struct ft_mt {
    uint32_t s[FT_MT_N];
    uint32_t i;
    uint32_t t[FT_MT_N];
} ft_mt;

/* R6's seeding (init_genrand). */
void ft_mt_seed(ft_mt *m, uint32_t seed);
/* R6: the next 624 words at once, and their outputs (t). */
void ft_mt_twist(ft_mt *m);
/* t from s, after the words were set from outside (ft_rng_set_state). */
void ft_mt_temper_all(ft_mt *m);

/* R6's tempering of one word. */
static inline uint32_t ft_mt_temper(uint32_t y)
{
    y ^= y >> 11;
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= y >> 18;
    return y;
}

/* R6: the next raw output. */
static inline uint32_t ft_mt_next(ft_mt *m)
{
    if (m->i >= FT_MT_N)
        ft_mt_twist(m);
    return m->t[m->i++];
}

struct ft_rng {
    ft_mt mt;
    uint64_t count; /* raw outputs consumed */
    ft_rng_observer observer;
    void *observer_ctx;
    ft_draw_purpose purpose;
};

/* R6's primitives on one raw output; rng.c's public functions, and so the
 * reference path and the vectors, use these very functions. */
static inline double ft_u_of(uint32_t raw) { return (double)raw / 4294967296.0; }
/* R6: I(n)'s scale, floor((2^32 - 1) / n), and its test: k = floor(raw /
 * scale) is taken when k < n, else drawn again.  Written once, for both
 * ft_index_of and the fast engine's ft_index_divisor. */
static inline uint64_t ft_index_scale(uint32_t n) { return UINT32_MAX / n; }
static inline int ft_index_accept(uint32_t *k, uint32_t n) { return *k < n; }
static inline int ft_index_of(uint32_t raw, uint32_t n, uint32_t *k)
{
    *k = (uint32_t)(raw / ft_index_scale(n));
    return ft_index_accept(k, n);
}
static inline int ft_coin_of(uint32_t raw) { return ft_u_of(raw) < 0.5; }

/* The primitives without an observer (the fast engine). */
static inline uint32_t ft_rng_next_quiet(ft_rng *r)
{
    r->count++;
    return ft_mt_next(&r->mt);
}
static inline double ft_rng_uniform_quiet(ft_rng *r) { return ft_u_of(ft_rng_next_quiet(r)); }
static inline int ft_rng_coin_quiet(ft_rng *r) { return ft_coin_of(ft_rng_next_quiet(r)); }
static inline uint32_t ft_rng_index_quiet(ft_rng *r, uint32_t n)
{
    uint32_t k;
    while (!ft_index_of(ft_rng_next_quiet(r), n, &k))
        ; /* rejected: draw again */
    return k;
}

/* I(n) for a fixed n without a division per draw (the fast engine's pick,
 * whose n is fixed for a tap): ft_index_of's k = floor(raw / scale) from
 * a product by 1/scale, corrected in integers.  The product's error is
 * below 2^-20 for raw < 2^32 (binary64 keeps 53 bits), so the estimate is
 * at most one below, and an integer test makes it exact: the same k as
 * ft_index_of for every raw (tests/unit/test_rng.c, R6_index_divisor). */
typedef struct ft_index_divisor {
    uint32_t n;
    uint64_t scale; /* ft_index_scale(n) */
    double inv;     /* 1 / scale */
} ft_index_divisor;

static inline ft_index_divisor ft_index_divisor_of(uint32_t n)
{
    uint64_t scale = ft_index_scale(n);
    return (ft_index_divisor){n, scale, 1.0 / (double)scale};
}
static inline int ft_index_of_divisor(uint32_t raw, const ft_index_divisor *d, uint32_t *k)
{
    /* the estimate is never above floor(raw / scale): to pass an integer m
     * the product's relative error (below 2^-52) would have to cover m -
     * raw / scale >= 1 / scale, which needs raw >= 2^52; it is one below
     * where the product of an exact multiple rounds down (for instance n =
     * 2099203, scale 2045, raw = 2097152 * 2045) */
    uint64_t q = (uint64_t)((double)raw * d->inv);
    if ((q + 1) * d->scale <= raw)
        q++;
    *k = (uint32_t)q;
    return ft_index_accept(k, d->n);
}
static inline uint32_t ft_rng_index_quiet_d(ft_rng *r, const ft_index_divisor *d)
{
    uint32_t k;
    while (!ft_index_of_divisor(ft_rng_next_quiet(r), d, &k))
        ; /* rejected: draw again */
    return k;
}

#endif /* FT_RNG_INTERNAL_H */
