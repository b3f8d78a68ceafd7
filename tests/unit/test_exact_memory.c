/* test_exact_memory.c - spec/MODEL.md R15: the memory of exact arithmetic.
 *
 * ft_exact_memory_estimate (any relaxed configuration of a box) and
 * ft_exact_memory_estimate_config (one configuration as it stands) bound
 * what GMP holds, as counted by the memory functions that
 * ft_exact_set_out_of_memory installs, within a small factor; and an
 * allocation above the cap goes to the handler, which may end the process
 * or make room and have the allocation tried again: never GMP's abort. */
#include "support.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

static void never(size_t in_use, size_t request)
{
    (void)in_use, (void)request;
    ck_abort_msg("the handler was called");
}

/* The peak of GMP's bytes while the exact loads of cfg are computed. */
static size_t exact_peak(const ft_config *cfg, double w_c, double q)
{
    ft_exact_set_out_of_memory(never, 0);
    ft_loads loads;
    ck_assert_int_eq(ft_loads_init(&loads, cfg), FT_OK);
    ck_assert_int_eq(
        ft_loads_compute_in(cfg, w_c, q, FT_PRECISION_EXACT, ft_exact_backend(), &loads), FT_OK);
    ft_loads_clear(&loads);
    size_t in_use, peak;
    ft_exact_memory_use(&in_use, &peak);
    ck_assert_uint_eq(in_use, 0); /* every value released */
    ft_exact_set_out_of_memory(NULL, 0);
    return peak;
}

static uint64_t box_estimate(int32_t L, int32_t H, double w_c, double q)
{
    ft_params p;
    memset(&p, 0, sizeof p);
    p.width = L, p.height = H, p.w_c = w_c, p.q = q;
    return ft_exact_memory_estimate(&p);
}

START_TEST(R15_estimate_bounds_relaxed_piles_within_a_small_factor)
{
    static const struct {
        int32_t L, H;
        double w_c, q;
    } cases[] = {{40, 40, 12, 0.5},  {60, 60, 12, 0.3},  {80, 100, INFINITY, 0.1},
                 {100, 60, 4, 0.75}, {50, 50, 0.1, 0.3}, {30, 30, 1e300, 0.5},
                 {60, 60, 8, 0.0},   {60, 60, 8, 1.0},   {40, 40, 8, 0x1p-60}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        ft_config *cfg = ts_rain(cases[k].L, cases[k].H, 7 + (uint32_t)k);
        size_t peak = exact_peak(cfg, cases[k].w_c, cases[k].q);
        uint64_t one = 0, box = box_estimate(cases[k].L, cases[k].H, cases[k].w_c, cases[k].q);
        ck_assert_int_eq(ft_exact_memory_estimate_config(cfg, cases[k].w_c, cases[k].q, &one),
                         FT_OK);
        /* an upper bound, the configuration's tighter than the box's */
        ck_assert_msg(peak <= one && one <= box, "case %zu: peak %zu, config %llu, box %llu", k,
                      peak, (unsigned long long)one, (unsigned long long)box);
        /* within a small factor of GMP's bytes, once the per-site blocks
         * and the fixed 1 MiB are counted */
        uint64_t sites = ft_config_site_count(cfg);
        ck_assert_msg(box <= 3 * (uint64_t)peak + 160 * sites + (3u << 20),
                      "case %zu: box %llu against peak %zu", k, (unsigned long long)box, peak);
        ft_config_free(cfg);
    }
}
END_TEST

START_TEST(R15_estimate_of_a_configuration_bounds_unrelaxed_ones)
{
    /* maps as they stand: arches, same-row shares, grains with no support */
    ts_rand r = {11};
    for (int k = 0; k < 40; k++) {
        int32_t L = 2 + (int32_t)ts_below(&r, 30), H = 1 + (int32_t)ts_below(&r, 30);
        ft_config *cfg = ts_random_config(&r, L, H, 0.3 + 0.7 * ts_unit(&r));
        double q = k % 2 ? 0.3 : ldexp(1.0 + 2.0 * (double)ts_below(&r, 1000), -20);
        double w_c = k % 3 ? 1.0 + 10.0 * ts_unit(&r) : INFINITY;
        size_t peak = exact_peak(cfg, w_c, q);
        uint64_t one = 0;
        ck_assert_int_eq(ft_exact_memory_estimate_config(cfg, w_c, q, &one), FT_OK);
        ck_assert_msg(peak <= one, "case %d (%d x %d): peak %zu > estimate %llu", k, L, H, peak,
                      (unsigned long long)one);
        ft_config_free(cfg);
    }
}
END_TEST

START_TEST(R15_estimate_grows_with_the_box_and_q_s_exponent)
{
    /* about L H^2 m / 16 bytes: doubling H quadruples it, m scales it */
    uint64_t a = box_estimate(200, 200, 12, 0.3), b = box_estimate(200, 400, 12, 0.3);
    uint64_t c = box_estimate(400, 200, 12, 0.3), d = box_estimate(200, 200, 12, 0x1p-108);
    ck_assert(b > 3 * a && b < 5 * a);
    ck_assert(c > a + a / 2 && c < 3 * a);
    ck_assert(d > a + a / 2 && d < 3 * a);
    /* q = 0 and q = 1 split into integers: no denominator at all */
    ck_assert_uint_eq(box_estimate(200, 200, 12, 0.0), box_estimate(200, 200, 12, 1.0));
    ck_assert(box_estimate(200, 200, 12, 1.0) < box_estimate(200, 200, 12, 0.5));
    /* 1000 x 1000 at q = 0.3: 2.6 GB measured (spec/MODEL.md R15) */
    uint64_t big = box_estimate(1000, 1000, 12, 0.3);
    ck_assert(big > 2600000000u && big < 3 * 2600000000ull);
    /* boxes that ft_params_check refuses: no bound */
    ck_assert_uint_eq(box_estimate(1, 10, 12, 0.5), UINT64_MAX);
    ck_assert_uint_eq(box_estimate(FT_MAX_WIDTH, FT_MAX_HEIGHT, 12, 0.5), UINT64_MAX);
}
END_TEST

/* A handler that makes room: raises the cap and returns, so that the
 * allocation is tried again. */
static int raised = 0;
static void raise_cap(size_t in_use, size_t request)
{
    (void)in_use, (void)request;
    raised++;
    ft_exact_set_out_of_memory(raise_cap, 0);
}

START_TEST(R15_handler_that_returns_has_the_allocation_tried_again)
{
    ft_config *cfg = ts_rain(60, 60, 3);
    ft_loads a, b;
    ck_assert_int_eq(ft_loads_init(&a, cfg), FT_OK);
    ck_assert_int_eq(ft_loads_init(&b, cfg), FT_OK);
    ck_assert_int_eq(ft_loads_compute_in(cfg, 9, 0.3, FT_PRECISION_EXACT, ft_exact_backend(), &a),
                     FT_OK);
    ft_exact_set_out_of_memory(raise_cap, 4096);
    ck_assert_int_eq(ft_loads_compute_in(cfg, 9, 0.3, FT_PRECISION_EXACT, ft_exact_backend(), &b),
                     FT_OK);
    ck_assert_int_eq(raised, 1);
    for (size_t s = 0; s < a.n_sites; s++)
        ck_assert(a.load[s] == b.load[s] && a.frozen[s] == b.frozen[s]);
    ft_exact_set_out_of_memory(NULL, 0);
    ft_loads_clear(&a);
    ft_loads_clear(&b);
    ft_config_free(cfg);
}
END_TEST

static void leave(size_t in_use, size_t request)
{
    (void)request;
    _exit(in_use <= 65536 ? 7 : 8);
}

START_TEST(R15_cap_ends_in_the_handler_not_in_an_abort)
{
    ft_config *cfg = ts_rain(60, 60, 3);
    fflush(NULL);
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        ft_exact_set_out_of_memory(leave, 65536);
        ft_loads loads;
        if (ft_loads_init(&loads, cfg) == FT_OK)
            (void)ft_loads_compute_in(cfg, 9, 0.3, FT_PRECISION_EXACT, ft_exact_backend(), &loads);
        _exit(0);
    }
    int st = 0;
    ck_assert_int_eq(waitpid(pid, &st, 0), pid);
    ck_assert_msg(WIFEXITED(st) && WEXITSTATUS(st) == 7, "status %#x", st);
    ft_config_free(cfg);
    /* no handler: GMP's own functions, nothing counted */
    size_t in_use = 1, peak = 1;
    ft_exact_set_out_of_memory(NULL, 0);
    ft_exact_memory_use(&in_use, &peak);
    ck_assert_uint_eq(in_use, 0);
    ck_assert_uint_eq(peak, 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("exact arithmetic's memory (R15)");
    TCase *tc = tcase_create("memory");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, R15_estimate_bounds_relaxed_piles_within_a_small_factor);
    tcase_add_test(tc, R15_estimate_of_a_configuration_bounds_unrelaxed_ones);
    tcase_add_test(tc, R15_estimate_grows_with_the_box_and_q_s_exponent);
    tcase_add_test(tc, R15_handler_that_returns_has_the_allocation_tried_again);
    tcase_add_test(tc, R15_cap_ends_in_the_handler_not_in_an_abort);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
