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
 *  - the stream, U() and I(n) are compared with GSL's gsl_rng_mt19937,
 *    gsl_rng_uniform and gsl_rng_uniform_int in test_rng_gsl.c, the one test
 *    that links GSL. */
#include "model/rng_internal.h"
#include "support.h"

#include <string.h>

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
    ft_rng_set_purpose(rng, FT_PURPOSE_FALL, 3, 0, 17, 0);
    (void)ft_rng_coin(rng);
    (void)ft_rng_index(rng, 7);
    ck_assert_int_eq(s.n, (int)ft_rng_count(rng));
    ck_assert_uint_eq(s.d[0].raw, 3499211612u);
    ck_assert_uint_eq(s.d[0].index, 0);
    ck_assert_int_eq(s.d[0].primitive, FT_PRIMITIVE_U);
    ck_assert_int_eq(s.d[0].purpose.what, FT_PURPOSE_NONE); /* none set yet */
    ck_assert_uint_eq(s.d[1].raw, 581869302u);
    ck_assert_uint_eq(s.d[1].index, 1);
    ck_assert_int_eq(s.d[1].primitive, FT_PRIMITIVE_COIN);
    ck_assert_int_eq(s.d[1].purpose.what, FT_PURPOSE_FALL);
    ck_assert_int_eq(s.d[1].purpose.grain, 17);
    ck_assert_uint_eq(s.d[1].purpose.tap, 3);
    ck_assert_int_eq(s.d[2].primitive, FT_PRIMITIVE_I);
    ck_assert_uint_eq(s.d[2].n, 7);
    ck_assert_int_eq(ft_rng_purpose(rng)->what, FT_PURPOSE_FALL);
    ft_rng_free(rng);
}
END_TEST

START_TEST(R6_copy_continues_the_stream)
{
    /* ft_rng_copy: the copy draws what the original draws next, with its
     * count and purpose; the copy keeps its own observer.  Seed 5489 at
     * position 1000 and across a twist (624 outputs). */
    ft_rng *a = NULL, *b = NULL;
    ck_assert_int_eq(ft_rng_new(5489, &a), FT_OK);
    ck_assert_int_eq(ft_rng_new(7, &b), FT_OK);
    for (int i = 0; i < 1000; i++)
        (void)ft_rng_raw(a);
    ft_rng_set_purpose(a, FT_PURPOSE_FALL, 3, 0, 17, 0);
    seen s = {.n = 0};
    ft_rng_set_observer(b, record_raw, &s);
    ft_rng_copy(b, a);
    ck_assert_uint_eq(ft_rng_count(b), 1000);
    ck_assert_int_eq(ft_rng_purpose(b)->what, FT_PURPOSE_FALL);
    for (int i = 0; i < 700; i++)
        ck_assert_uint_eq(ft_rng_raw(a), ft_rng_raw(b));
    ck_assert_int_eq(s.n, 700); /* b's observer saw b's draws */
    ft_rng_free(a);
    ft_rng_free(b);
}
END_TEST

START_TEST(R6_names_of_purposes_and_primitives)
{
    /* The names draw logs print (spec/FORMATS.md section 7). */
    static const char *const purposes[] = {
        "", "rain-site", "rain-orientation", "fall", "pick", "u1", "u2", "u3"};
    for (int k = FT_PURPOSE_NONE; k <= FT_PURPOSE_U3; k++)
        ck_assert_str_eq(ft_purpose_name((ft_purpose)k), purposes[k]);
    ck_assert_str_eq(ft_purpose_name((ft_purpose)99), "");
    static const char *const primitives[] = {"raw", "U", "I", "coin"};
    for (int k = FT_PRIMITIVE_RAW; k <= FT_PRIMITIVE_COIN; k++)
        ck_assert_str_eq(ft_primitive_name((ft_primitive)k), primitives[k]);
    ck_assert_str_eq(ft_primitive_name((ft_primitive)99), "?");
}
END_TEST

START_TEST(R6_primitives_of_one_raw_output)
{
    /* The boundary raw values of R6 (spec/vectors/rng.json's edges). */
    ck_assert(ft_rng_uniform_of(0) == 0.0);
    ck_assert(ft_rng_uniform_of(2147483648u) == 0.5);
    ck_assert(ft_rng_uniform_of(4294967295u) == 0x1.fffffffep-1);
    ck_assert_int_eq(ft_rng_coin_of(2147483647u), 1);
    ck_assert_int_eq(ft_rng_coin_of(2147483648u), 0);
    uint32_t k = 0;
    /* n = 1: scale = 2^32 - 1, only the raw value 2^32 - 1 is rejected */
    ck_assert_int_eq(ft_rng_index_of(4294967294u, 1, &k), 1);
    ck_assert_uint_eq(k, 0);
    ck_assert_int_eq(ft_rng_index_of(4294967295u, 1, &k), 0);
    /* n = 3: scale = 1431655765, k = 3 first at raw 4294967295 */
    ck_assert_int_eq(ft_rng_index_of(4294967294u, 3, &k), 1);
    ck_assert_uint_eq(k, 2);
    ck_assert_int_eq(ft_rng_index_of(4294967295u, 3, &k), 0);
    ck_assert_uint_eq(k, 3);
}
END_TEST

/* R6: a stream's whole state (checkpoints) saved at any position, every
 * index from 0 to 624 included, continues raw output for raw output in a
 * fresh stream; an index above 624 is refused and changes nothing. */
START_TEST(R6_state_saved_and_restored)
{
    ft_rng *a = NULL, *b = NULL;
    ck_assert_int_eq(ft_rng_new(4242, &a), FT_OK);
    ck_assert_int_eq(ft_rng_new(1, &b), FT_OK);
    ft_rng_state st;
    for (int pos = 0; pos < 2000; pos += pos < 630 ? 1 : 97) {
        while (ft_rng_count(a) < (uint64_t)pos)
            (void)ft_rng_raw(a);
        ft_rng_get_state(a, &st);
        ck_assert_uint_le(st.index, FT_RNG_WORDS);
        ck_assert_int_eq(ft_rng_set_state(b, &st), FT_OK);
        ck_assert_uint_eq(ft_rng_count(b), (uint64_t)pos);
        for (int k = 0; k < 700; k++)
            ck_assert_msg(ft_rng_raw(a) == ft_rng_raw(b), "position %d, output %d", pos, k);
        ft_rng_set_state(a, &st); /* back where it was */
    }
    ft_rng_get_state(b, &st);
    ft_rng_state bad = st;
    bad.index = FT_RNG_WORDS + 1;
    bad.words[0] ^= 1u;
    ck_assert_int_eq(ft_rng_set_state(b, &bad), FT_ERR_RANGE);
    ft_rng_state after;
    ft_rng_get_state(b, &after);
    ck_assert_int_eq(memcmp(after.words, st.words, sizeof st.words), 0);
    ck_assert_uint_eq(after.index, st.index);
    ck_assert_uint_eq(after.count, st.count);
    ft_rng_free(a);
    ft_rng_free(b);
}
END_TEST

/* The fast engine's I(n) without a division (rng_internal.h): the same k
 * and the same rejection as ft_index_of for every raw tried: the edges of
 * the range, both sides of the multiples of scale near 0, near n / 2 and at
 * the rejection boundary, and 2^16 random raws per n, for n from 1 to
 * UINT32_MAX; and every multiple of scale, each side of it too, for n where
 * the product of an exact multiple by 1/scale rounds below it, so that the
 * correction is needed (found by a search over scales: n = 2099203 ...
 * 2100228 have scale 2045, and raw = 2097152 * 2045 is one of them). */
START_TEST(R6_index_divisor)
{
    static const uint32_t ns[] = {1u,          2u,          3u,          7u,         1000u,
                                  7499u,       65536u,      1u << 20,    123456789u, 2147483647u,
                                  2147483648u, 2147483649u, 4294967294u, 4294967295u};
    enum { N_FIXED = sizeof ns / sizeof ns[0], N_RANDOM = 20, RAWS = 1 << 16 };
    ts_rand r = {2026};
    size_t checked = 0, bad = 0;
    for (size_t a = 0; a < N_FIXED + N_RANDOM; a++) {
        uint32_t n = a < N_FIXED ? ns[a] : (uint32_t)(1 + ts_below(&r, UINT32_MAX));
        ft_index_divisor d = ft_index_divisor_of(n);
        uint64_t scale = UINT32_MAX / n;
        uint64_t around[] = {0, 1, 2, (uint64_t)n - 1, n, (uint64_t)n + 1, n / 2};
        static uint64_t raws[21 + RAWS + 2];
        size_t m = 0;
        for (int e = 0; e < 7; e++) /* both sides of k scale, k near 0, n / 2 and n */
            for (int off = -1; off <= 1; off++) {
                uint64_t v = around[e] * scale + (uint64_t)(int64_t)off;
                raws[m++] = v > UINT32_MAX ? (off < 0 ? UINT32_MAX : v & UINT32_MAX) : v;
            }
        for (int k = 0; k < RAWS; k++)
            raws[m++] = ts_below(&r, (uint64_t)UINT32_MAX + 1);
        raws[m++] = UINT32_MAX;
        raws[m++] = 0;
        for (size_t k = 0; k < m; k++) {
            uint32_t raw = (uint32_t)raws[k], k1 = 0, k2 = 0;
            int ok1 = ft_rng_index_of(raw, n, &k1), ok2 = ft_index_of_divisor(raw, &d, &k2);
            if (ok1 != ok2 || k1 != k2) {
                if (bad++ == 0)
                    fprintf(stderr, "n %u raw %u: %d %u against %d %u\n", (unsigned)n,
                            (unsigned)raw, ok1, (unsigned)k1, ok2, (unsigned)k2);
            }
            checked++;
        }
    }
    ck_assert_uint_eq(bad, 0);
    ck_assert_uint_gt(checked, (N_FIXED + N_RANDOM) * (size_t)RAWS);
    /* every multiple k scale (k <= n, so past the rejection boundary) */
    static const uint32_t exact[] = {2099203u, 2100228u, 1000u, 65536u};
    size_t corrected = 0;
    for (size_t a = 0; a < sizeof exact / sizeof exact[0]; a++) {
        uint32_t n = exact[a];
        ft_index_divisor d = ft_index_divisor_of(n);
        uint64_t scale = UINT32_MAX / n;
        for (uint64_t k = 0; k <= n && k * scale <= UINT32_MAX; k++)
            for (int off = -1; off <= 1; off++) {
                uint64_t v = k * scale + (uint64_t)(int64_t)off;
                if (v > UINT32_MAX)
                    continue;
                uint32_t raw = (uint32_t)v, k1 = 0, k2 = 0;
                int ok1 = ft_rng_index_of(raw, n, &k1), ok2 = ft_index_of_divisor(raw, &d, &k2);
                bad += ok1 != ok2 || k1 != k2;
                corrected += (uint32_t)((double)raw * d.inv) != k1; /* the estimate alone */
            }
    }
    ck_assert_msg(bad == 0, "%zu multiples of scale differ", bad);
    ck_assert_uint_gt(corrected, 0); /* the correction was needed, and made */
    /* as a stream: the same indices, the same raws consumed (rejections) */
    ft_rng *a = NULL, *b = NULL;
    ck_assert_int_eq(ft_rng_new(99, &a), FT_OK);
    ck_assert_int_eq(ft_rng_new(99, &b), FT_OK);
    ft_index_divisor d = ft_index_divisor_of(3000000000u); /* a third of the raws rejected */
    for (int k = 0; k < 100000; k++) {
        uint32_t x = ft_rng_index(a, 3000000000u), y = ft_rng_index_quiet_d(b, &d);
        ck_assert_msg(x == y, "draw %d: %u against %u", k, (unsigned)x, (unsigned)y);
    }
    ck_assert_uint_eq(ft_rng_count(a), ft_rng_count(b));
    ft_rng_free(a);
    ft_rng_free(b);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("rng (R6)");
    TCase *tc = tcase_create("R6");
    tcase_add_test(tc, R6_known_answers_seed_5489);
    tcase_add_test(tc, R6_spec_pseudocode_matches_stream);
    tcase_add_test(tc, R6_seed_zero_refused);
    tcase_add_test(tc, R6_index_rejection_consumes_extra_raws);
    tcase_add_test(tc, R6_coin_is_raw_below_2_31);
    tcase_add_test(tc, R6_observer_sees_every_raw);
    tcase_add_test(tc, R6_copy_continues_the_stream);
    tcase_add_test(tc, R6_names_of_purposes_and_primitives);
    tcase_add_test(tc, R6_primitives_of_one_raw_output);
    tcase_add_test(tc, R6_state_saved_and_restored);
    tcase_add_test(tc, R6_index_divisor);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
