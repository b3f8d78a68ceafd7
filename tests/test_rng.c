/* test_rng.c - R6: the random stream and its draw primitives.
 *
 * Provenance of the expected values:
 *  - seed 5489, outputs 1-5 and 10000: Matsumoto & Nishimura's init_genrand
 *    sequence; the 10000th value 4123659995 is the one ISO C++ [rand.predef]
 *    requires of std::mt19937, and both were confirmed on this machine with
 *    g++'s std::mt19937 and with GSL before being written here.
 *  - the spec's pseudo-code (spec/MODEL.md R6) is implemented below from the
 *    text alone and compared with the library for several seeds, so that the
 *    spec, not only the code, is checked.
 *  - I(n) and U() are compared with GSL's gsl_rng_uniform_int and
 *    gsl_rng_uniform on parallel streams. */
#include "support.h"

#include <gsl/gsl_rng.h>

/* MT19937 exactly as spec/MODEL.md R6 spells it out. */
typedef struct spec_mt {
    uint32_t mt[624];
    int index;
} spec_mt;

static void spec_seed(spec_mt *m, uint32_t seed)
{
    m->mt[0] = seed;
    for (uint32_t i = 1; i < 624; i++)
        m->mt[i] = 1812433253u * (m->mt[i - 1] ^ (m->mt[i - 1] >> 30)) + i;
    m->index = 624;
}

static uint32_t spec_next(spec_mt *m)
{
    if (m->index == 624) {
        for (int k = 0; k < 624; k++) {
            uint32_t y = (m->mt[k] & 0x80000000u) | (m->mt[(k + 1) % 624] & 0x7fffffffu);
            m->mt[k] = m->mt[(k + 397) % 624] ^ (y >> 1) ^ ((y & 1u) ? 0x9908b0dfu : 0u);
        }
        m->index = 0;
    }
    uint32_t y = m->mt[m->index++];
    y ^= y >> 11;
    y ^= (y << 7) & 0x9d2c5680u;
    y ^= (y << 15) & 0xefc60000u;
    y ^= y >> 18;
    return y;
}

START_TEST(R6_known_answers_seed_5489)
{
    static const uint32_t first[5] = {3499211612u, 581869302u, 3890346734u, 3586334585u,
                                      545404204u};
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_rng_new(5489, &rng), FT_OK);
    for (int i = 0; i < 5; i++)
        ck_assert_uint_eq(ft_rng_raw(rng), first[i]);
    uint32_t v = 0;
    for (int i = 5; i < 10000; i++)
        v = ft_rng_raw(rng);
    ck_assert_uint_eq(v, 4123659995u);
    ck_assert_uint_eq(ft_rng_count(rng), 10000);
    ft_rng_free(rng);
}
END_TEST

START_TEST(R6_spec_pseudocode_matches_stream)
{
    static const uint32_t seeds[] = {1, 2, 7, 4357, 5489, 123456789u, 4294967295u};
    for (size_t s = 0; s < sizeof seeds / sizeof seeds[0]; s++) {
        spec_mt m;
        spec_seed(&m, seeds[s]);
        ft_rng *rng = NULL;
        ck_assert_int_eq(ft_rng_new(seeds[s], &rng), FT_OK);
        for (int i = 0; i < 2000; i++) { /* past the second twist at 1248 */
            uint32_t a = spec_next(&m), b = ft_rng_raw(rng);
            ck_assert_msg(a == b, "seed %u output %d: spec %u, library %u", seeds[s], i, a, b);
        }
        ft_rng_free(rng);
    }
}
END_TEST

START_TEST(R6_seed_zero_refused)
{
    ft_rng *rng = (ft_rng *)1;
    ck_assert_int_eq(ft_rng_new(0, &rng), FT_ERR_RANGE);
    ck_assert_ptr_null(rng);
}
END_TEST

START_TEST(R6_uniform_is_gsl_uniform)
{
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_rng_new(42, &rng), FT_OK);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 42);
    for (int i = 0; i < 5000; i++) {
        double a = ft_rng_uniform(rng), b = gsl_rng_uniform(g);
        ck_assert_msg(a == b, "draw %d: %a vs %a", i, a, b);
        ck_assert(a >= 0.0 && a < 1.0);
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
        for (int i = 0; i < 3000; i++) {
            uint32_t a = ft_rng_index(rng, ns[k]);
            unsigned long b = gsl_rng_uniform_int(g, ns[k]);
            ck_assert_msg(a == b, "n = %u draw %d: %u vs %lu", ns[k], i, a, b);
            ck_assert_uint_lt(a, ns[k]);
        }
        /* Same raw consumption: the next raw outputs agree. */
        ck_assert_uint_eq(ft_rng_raw(rng), gsl_rng_get(g));
        gsl_rng_free(g);
        ft_rng_free(rng);
    }
}
END_TEST

/* Observer that records what it sees. */
typedef struct seen {
    ft_draw d[8];
    int n;
} seen;
static void record_raw(void *ctx, const ft_draw *d)
{
    seen *s = ctx;
    if (s->n < 8)
        s->d[s->n] = *d;
    s->n++;
}

START_TEST(R6_index_rejection_consumes_extra_raws)
{
    /* I(n) with n = 2^31 + 1: scale = 1, so k = raw and every raw >= n is
     * redrawn.  The number of raws consumed must equal 1 + the number of
     * rejected values, as counted on the raw stream itself. */
    const uint32_t n = 2147483649u;
    ft_rng *a = NULL, *b = NULL;
    ck_assert_int_eq(ft_rng_new(3, &a), FT_OK);
    ck_assert_int_eq(ft_rng_new(3, &b), FT_OK);
    int rejected_somewhere = 0;
    for (int i = 0; i < 200; i++) {
        uint64_t before = ft_rng_count(a);
        uint32_t k = ft_rng_index(a, n);
        uint64_t used = ft_rng_count(a) - before;
        uint32_t raw;
        uint64_t expect = 0;
        do {
            raw = ft_rng_raw(b);
            expect++;
        } while (raw >= n);
        ck_assert_uint_eq(k, raw);
        ck_assert_uint_eq(used, expect);
        rejected_somewhere |= expect > 1;
    }
    ck_assert(rejected_somewhere);
    ft_rng_free(a);
    ft_rng_free(b);
}
END_TEST

START_TEST(R6_coin_is_raw_below_2_31)
{
    ft_rng *a = NULL, *b = NULL;
    ck_assert_int_eq(ft_rng_new(17, &a), FT_OK);
    ck_assert_int_eq(ft_rng_new(17, &b), FT_OK);
    int heads = 0;
    for (int i = 0; i < 4000; i++) {
        int c = ft_rng_coin(a);
        uint32_t raw = ft_rng_raw(b);
        ck_assert_int_eq(c, raw < 2147483648u);
        heads += c;
    }
    /* 4000 fair coins: mean 2000, sigma = sqrt(4000)/2 = 31.6; 5 sigma. */
    ck_assert_int_gt(heads, 2000 - 158);
    ck_assert_int_lt(heads, 2000 + 158);
    ft_rng_free(a);
    ft_rng_free(b);
}
END_TEST

START_TEST(R6_observer_sees_every_raw)
{
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_rng_new(5489, &rng), FT_OK);
    seen s = {.n = 0};
    ft_rng_set_observer(rng, record_raw, &s);
    (void)ft_rng_uniform(rng);
    ft_rng_set_purpose(rng, "fall", 3, 0, 17, 0);
    (void)ft_rng_coin(rng);
    (void)ft_rng_index(rng, 7);
    ck_assert_int_eq(s.n, (int)ft_rng_count(rng));
    ck_assert_uint_eq(s.d[0].raw, 3499211612u);
    ck_assert_uint_eq(s.d[0].index, 0);
    ck_assert_str_eq(s.d[0].primitive, "U");
    ck_assert_str_eq(s.d[0].purpose.what, ""); /* none set yet */
    ck_assert_uint_eq(s.d[1].raw, 581869302u);
    ck_assert_uint_eq(s.d[1].index, 1);
    ck_assert_str_eq(s.d[1].primitive, "coin");
    ck_assert_str_eq(s.d[1].purpose.what, "fall");
    ck_assert_int_eq(s.d[1].purpose.grain, 17);
    ck_assert_uint_eq(s.d[1].purpose.tap, 3);
    ck_assert_str_eq(s.d[2].primitive, "I");
    ck_assert_uint_eq(s.d[2].n, 7);
    ft_rng_free(rng);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("rng (R6)");
    TCase *tc = tcase_create("R6");
    tcase_add_test(tc, R6_known_answers_seed_5489);
    tcase_add_test(tc, R6_spec_pseudocode_matches_stream);
    tcase_add_test(tc, R6_seed_zero_refused);
    tcase_add_test(tc, R6_uniform_is_gsl_uniform);
    tcase_add_test(tc, R6_index_is_gsl_uniform_int);
    tcase_add_test(tc, R6_index_rejection_consumes_extra_raws);
    tcase_add_test(tc, R6_coin_is_raw_below_2_31);
    tcase_add_test(tc, R6_observer_sees_every_raw);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
