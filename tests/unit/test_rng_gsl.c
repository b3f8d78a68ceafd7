/* test_rng_gsl.c - R6: the project's own MT19937 (src/model/rng.c) against
 * GSL's gsl_rng_mt19937 seeded by gsl_rng_set, the stream the spec names,
 * on millions of outputs; and the draw primitives U() and I(n) against
 * gsl_rng_uniform and gsl_rng_uniform_int.  The only test that links GSL:
 * the model does not (tests/layers.sh checks it).
 *
 * Provenance: GSL is the reference itself; the seeds cover 1, GSL's default
 * 4357 (which GSL also gives seed 0), Matsumoto and Nishimura's 5489, and the
 * largest, 2^32 - 1. */
#include "support.h"

#include <gsl/gsl_rng.h>

static const uint32_t seeds[] = {1, 2, 4357, 5489, 20261215u, 4294967295u};
#define N_SEEDS (sizeof seeds / sizeof seeds[0])

START_TEST(R6_raw_stream_is_gsl_mt19937)
{
    /* 6 seeds x 1,000,000 raw outputs: about 1600 twists of the state each */
    for (size_t s = 0; s < N_SEEDS; s++) {
        ft_rng *rng = NULL;
        ck_assert_int_eq(ft_rng_new(seeds[s], &rng), FT_OK);
        gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
        ck_assert_ptr_nonnull(g);
        gsl_rng_set(g, seeds[s]);
        for (long i = 0; i < 1000000; i++) {
            uint32_t a = ft_rng_raw(rng);
            unsigned long b = gsl_rng_get(g);
            if (a != b)
                ck_abort_msg("seed %u output %ld: frictris %u, GSL %lu", seeds[s], i, a, b);
        }
        ck_assert_uint_eq(ft_rng_count(rng), 1000000);
        gsl_rng_free(g);
        ft_rng_free(rng);
    }
}
END_TEST

START_TEST(R6_uniform_is_gsl_uniform)
{
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_rng_new(42, &rng), FT_OK);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 42);
    for (long i = 0; i < 1000000; i++) {
        double a = ft_rng_uniform(rng), b = gsl_rng_uniform(g);
        if (a != b || !(a >= 0.0 && a < 1.0))
            ck_abort_msg("seed 42 draw %ld: %a vs GSL %a", i, a, b);
    }
    gsl_rng_free(g);
    ft_rng_free(rng);
}
END_TEST

START_TEST(R6_index_is_gsl_uniform_int)
{
    /* n = 1, 2, 3, 7 and large ones, including n just above 2^31 where
     * scale = 1 and about half the raw values are rejected. */
    static const uint32_t ns[] = {1, 2, 3, 7, 40, 1000, 65537, 2147483649u, 4294967295u};
    for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
        ft_rng *rng = NULL;
        ck_assert_int_eq(ft_rng_new(9, &rng), FT_OK);
        gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(g, 9);
        for (long i = 0; i < 200000; i++) {
            uint32_t a = ft_rng_index(rng, ns[k]);
            unsigned long b = gsl_rng_uniform_int(g, ns[k]);
            if (a != b || a >= ns[k])
                ck_abort_msg("n = %u draw %ld: %u vs GSL %lu", ns[k], i, a, b);
        }
        /* The same raw consumption: the next raw outputs agree. */
        ck_assert_uint_eq(ft_rng_raw(rng), gsl_rng_get(g));
        gsl_rng_free(g);
        ft_rng_free(rng);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("rng against GSL (R6)");
    TCase *tc = tcase_create("R6");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, R6_raw_stream_is_gsl_mt19937);
    tcase_add_test(tc, R6_uniform_is_gsl_uniform);
    tcase_add_test(tc, R6_index_is_gsl_uniform_int);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
