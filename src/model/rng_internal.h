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

/* MT19937's state: 624 words and the index of the next one to temper. */
typedef struct ft_mt {
    uint32_t s[FT_MT_N];
    uint32_t i;
} ft_mt;

/* R6's seeding (init_genrand). */
void ft_mt_seed(ft_mt *m, uint32_t seed);
/* R6: the next 624 words at once. */
void ft_mt_twist(ft_mt *m);

/* R6: the next raw output. */
static inline uint32_t ft_mt_next(ft_mt *m)
{
    if (m->i >= FT_MT_N)
        ft_mt_twist(m);
    uint32_t y = m->s[m->i++];
    y ^= y >> 11;
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= y >> 18;
    return y;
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
static inline int ft_index_of(uint32_t raw, uint32_t n, uint32_t *k)
{
    *k = raw / (UINT32_MAX / n);
    return *k < n;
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

#endif /* FT_RNG_INTERNAL_H */
