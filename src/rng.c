/* rng.c - the one random stream of R6.
 *
 * The raw outputs come from GSL's gsl_rng_mt19937 seeded by gsl_rng_set().
 * The derived draws U(), I(n) and coin() are written out here from raw
 * outputs, exactly as GSL's gsl_rng_uniform and gsl_rng_uniform_int compute
 * them (tests/test_rng.c checks both against GSL), so that every raw output
 * passes through one place: the draw count and the optional observer used
 * by draw logs see all of them, and I(n) can never reach GSL's error
 * handler (which aborts on n = 0). */
#include "ft_internal.h"

#include <gsl/gsl_rng.h>
#include <stdlib.h>

struct ft_rng {
    gsl_rng *gsl;
    uint64_t count;
    ft_rng_observer observer;
    void *observer_ctx;
    ft_draw_purpose purpose;
};

ft_error ft_rng_new(uint32_t seed, ft_rng **out)
{
    *out = NULL;
    /* R6: seed 0 is refused; gsl_rng_set would silently replace it by 4357. */
    if (seed == 0)
        return FT_ERR_RANGE;
    ft_rng *rng = calloc(1, sizeof *rng);
    if (rng == NULL)
        return FT_ERR_NOMEM;
    rng->gsl = gsl_rng_alloc(gsl_rng_mt19937);
    if (rng->gsl == NULL) {
        free(rng);
        return FT_ERR_NOMEM;
    }
    gsl_rng_set(rng->gsl, seed);
    *out = rng;
    return FT_OK;
}

void ft_rng_free(ft_rng *rng)
{
    if (rng == NULL)
        return;
    gsl_rng_free(rng->gsl);
    free(rng);
}

void ft_rng_set_observer(ft_rng *rng, ft_rng_observer fn, void *ctx)
{
    rng->observer = fn;
    rng->observer_ctx = ctx;
}

uint64_t ft_rng_count(const ft_rng *rng) { return rng->count; }

void ft_rng_set_purpose(ft_rng *rng, const char *what, uint64_t tap, uint64_t step,
                        int64_t grain, int frozen)
{
    rng->purpose = (ft_draw_purpose){what, tap, step, grain, frozen};
}

ft_draw_purpose ft_rng_purpose(const ft_rng *rng) { return rng->purpose; }

static uint32_t next_raw(ft_rng *rng, const char *primitive, uint32_t n)
{
    /* mt19937 yields 32 bits (min 0, max 2^32 - 1) in an unsigned long. */
    uint32_t raw = (uint32_t)gsl_rng_get(rng->gsl);
    if (rng->observer != NULL) {
        ft_draw d = {rng->count, raw, primitive, n, rng->purpose};
        if (d.purpose.what == NULL)
            d.purpose.what = "";
        rng->observer(rng->observer_ctx, &d);
    }
    rng->count++;
    return raw;
}

uint32_t ft_rng_raw(ft_rng *rng) { return next_raw(rng, "raw", 0); }

/* The primitives as functions of one raw output (ft_internal.h); the
 * vectors' edge tables use these very functions.  R6: U() = raw / 2^32,
 * exact in binary64 (gsl_rng_uniform); I(n) as gsl_rng_uniform_int: scale =
 * floor((2^32 - 1) / n), k = floor(raw / scale), redrawn while k >= n;
 * coin() = (U() < 0.5), which is raw < 2^31. */
double ft_rng_uniform_of(uint32_t raw) { return ft_u_of(raw); }
int ft_rng_index_of(uint32_t raw, uint32_t n, uint32_t *k) { return ft_index_of(raw, n, k); }
int ft_rng_coin_of(uint32_t raw) { return ft_coin_of(raw); }

double ft_rng_uniform(ft_rng *rng) { return ft_rng_uniform_of(next_raw(rng, "U", 0)); }

uint32_t ft_rng_index(ft_rng *rng, uint32_t n)
{
    uint32_t k;
    while (!ft_rng_index_of(next_raw(rng, "I", n), n, &k))
        ; /* rejected: draw again */
    return k;
}

int ft_rng_coin(ft_rng *rng) { return ft_rng_coin_of(next_raw(rng, "coin", 0)); }
