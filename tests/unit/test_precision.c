/* test_precision.c - spec/MODEL.md R15: the loads in float, long double
 * and exact arithmetic, and R10's exactness theorem for binary64.
 *
 * Exact arithmetic (src/exact/exact.c, GMP) is the yardstick: binary64 must
 * equal it bit for bit wherever the theorem of R10 says it is exact, and
 * stay within the conservation bound everywhere; the other modes must
 * order as their unit roundoffs do. */
#include "support.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static ft_exact_error compare(const ft_config *cfg, double w_c, double q, ft_precision p)
{
    ft_exact_error e;
    ck_assert_int_eq(ft_exact_compare(cfg, w_c, q, p, &e), FT_OK);
    return e;
}

/* log2 of the theorem's left side, N 2^(m D) <= 2^53 (D <= H relaxed). */
static double theorem_bits(size_t n, int m, int32_t depth)
{
    return log2((double)n) + (double)m * depth;
}

START_TEST(R15_modes_parse_and_combine)
{
    static const char *const names[] = {"double", "float", "long_double", "exact"};
    for (int p = 0; p < 4; p++) {
        ck_assert_str_eq(ft_precision_name((ft_precision)p), names[p]);
        SCENE(sc);
        ft_scene_init(&sc);
        char set[64];
        snprintf(set, sizeof set, "precision=%s", names[p]);
        ft_diag d;
        ck_assert_int_eq(ft_scene_set(&sc, set, NULL, NULL, &d), FT_OK);
        ck_assert_int_eq((int)sc.params.precision, p);
        ck_assert_int_eq(ft_scene_check(&sc, &d), FT_OK);
        /* only binary64 with the fast engine */
        sc.params.engine = FT_ENGINE_FAST;
        ck_assert_int_eq(ft_scene_check(&sc, &d), p == 0 ? FT_OK : FT_ERR_RANGE);
    }
    ck_assert_str_eq(ft_precision_name((ft_precision)4), "?");
    SCENE(sc);
    ft_scene_init(&sc);
    ft_diag d;
    ck_assert_int_eq(ft_scene_set(&sc, "precision=quad", NULL, NULL, &d), FT_ERR_SYNTAX);
    ck_assert_ptr_nonnull(strstr(d.text, "expected double, float, long_double or exact"));
}
END_TEST

START_TEST(R15_exact_against_itself_and_double_mode_is_R10)
{
    /* The yardstick is consistent: exact against exact is zero everywhere,
     * and DOUBLE mode's loads are ft_loads_compute's, bit for bit. */
    ft_config *cfg = ts_rain(30, 40, 3);
    ft_exact_error e = compare(cfg, 9.0, 0.1, FT_PRECISION_EXACT);
    ck_assert(e.max_abs == 0 && e.totals_abs == 0 && e.conservation == 0 && e.frozen_differ == 0);
    ck_assert_uint_eq(e.grains, ft_config_grain_count(cfg));
    ft_loads a, b;
    ck_assert_int_eq(ft_loads_init(&a, cfg), FT_OK);
    ck_assert_int_eq(ft_loads_init(&b, cfg), FT_OK);
    ft_loads_compute(cfg, 9.0, 0.1, &a);
    ck_assert_int_eq(
        ft_loads_compute_in(cfg, 9.0, 0.1, FT_PRECISION_DOUBLE, ft_exact_backend(), &b), FT_OK);
    ck_assert(memcmp(a.load, b.load, a.n_sites * sizeof(double)) == 0);
    ck_assert(memcmp(a.frozen, b.frozen, a.n_sites) == 0);
    ft_loads_clear(&a);
    ft_loads_clear(&b);
    ft_config_free(cfg);
}
END_TEST

START_TEST(R10_binary64_is_exact_within_the_theorem)
{
    /* R10's theorem: with q = k / 2^m (k odd), every value is a multiple of
     * 2^-(m D) no larger than N, so binary64 is exact when N 2^(m D) <=
     * 2^53, D the most grains on a chain of givers (at most H when relaxed).
     * Checked against exact arithmetic: not one bit, flag or total differs,
     * and F + WL + WR + U = N exactly. */
    static const struct {
        int32_t L, H;
        double q;
        int m;
    } cases[] = {
        {10, 20, 0.5, 1}, {20, 30, 0.5, 1},  {40, 36, 0.5, 1}, {8, 44, 0.5, 1},
        {8, 20, 0.75, 2}, {6, 15, 0.375, 3}, {60, 60, 0.0, 0}, {60, 60, 1.0, 0},
    };
    static const double wcs[] = {2.0, 5.0, 12.0, INFINITY};
    size_t checked = 0;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        for (uint32_t s = 1; s <= 3; s++) {
            ft_config *cfg = ts_rain(cases[k].L, cases[k].H, s);
            size_t n = ft_config_grain_count(cfg);
            ck_assert_msg(theorem_bits(n, cases[k].m, cases[k].H) <= 53.0,
                          "case %zu outside the theorem", k);
            for (size_t w = 0; w < 4; w++) {
                ft_exact_error e = compare(cfg, wcs[w], cases[k].q, FT_PRECISION_DOUBLE);
                ck_assert_msg(
                    e.max_abs == 0 && e.totals_abs == 0 && e.conservation == 0 &&
                        e.frozen_differ == 0,
                    "case %zu seed %u w_c %g: abs %g totals %g conservation %g frozen %zu", k,
                    (unsigned)s, wcs[w], e.max_abs, e.totals_abs, e.conservation, e.frozen_differ);
                checked++;
            }
            ft_config_free(cfg);
        }
    }
    /* q in {0, 1} (m = 0) on unrelaxed configurations too, where shares
     * also go along a row and chains are long: still integers <= N */
    ts_rand r = {15};
    for (int i = 0; i < 60; i++) {
        int32_t L = (int32_t)(2 + ts_below(&r, 30)), H = (int32_t)(1 + ts_below(&r, 30));
        ft_config *cfg = ts_random_config(&r, L, H, ts_unit(&r));
        for (int qi = 0; qi < 2; qi++) {
            ft_exact_error e = compare(cfg, 1.0 + 10.0 * ts_unit(&r), (double)qi,
                                       FT_PRECISION_DOUBLE);
            ck_assert_msg(e.max_abs == 0 && e.conservation == 0 && e.frozen_differ == 0,
                          "random %d q %d: abs %g", i, qi, e.max_abs);
            checked++;
        }
        ft_config_free(cfg);
    }
    ck_assert_uint_eq(checked, 8 * 3 * 4 + 120);
}
END_TEST

START_TEST(R10_binary64_rounds_beyond_the_theorem_within_the_bound)
{
    /* Outside the theorem binary64 does round (so the comparison above
     * could fail): q = 0.1 (m = 55) on a pile of 120 rows.  Every error, of
     * a load or of the sum of the totals, stays within R10's rigorous bound
     * 3 N^2 u / (1 - 3 N u): rounding errors are moved, split and added
     * but never amplified, so none exceeds their total. */
    ft_config *cfg = ts_rain(20, 120, 4);
    size_t n = ft_config_grain_count(cfg);
    ft_exact_error e = compare(cfg, INFINITY, 0.1, FT_PRECISION_DOUBLE);
    ck_assert_msg(e.max_abs > 0, "binary64 exact at q = 0.1?");
    double bound = ft_loads_conservation_bound(n);
    ck_assert_msg(e.max_abs <= bound && e.totals_abs <= bound && e.conservation <= bound,
                  "abs %g totals %g conservation %g, bound %g", e.max_abs, e.totals_abs,
                  e.conservation, bound);
    ft_config_free(cfg);
}
END_TEST

START_TEST(R15_modes_order_as_their_roundoffs)
{
    /* A deep pile at q = 0.1 and 0.7: the largest relative load error of
     * float (u = 2^-24), double (2^-53) and long double (2^-64) against
     * exact.  Each is at most a few hundred roundoffs (the loads of a
     * 300-row pile gather a few hundred rounded shares along their longest
     * chains: 2000 u is a generous ceiling), and they order strictly. */
    ft_config *cfg = ts_rain(16, 300, 8);
    for (int k = 0; k < 2; k++) {
        double q = k ? 0.7 : 0.1;
        ft_exact_error f = compare(cfg, INFINITY, q, FT_PRECISION_FLOAT);
        ft_exact_error d = compare(cfg, INFINITY, q, FT_PRECISION_DOUBLE);
        ft_exact_error l = compare(cfg, INFINITY, q, FT_PRECISION_LONG_DOUBLE);
        ck_assert_msg(f.max_rel > d.max_rel && d.max_rel > l.max_rel,
                      "q %g: float %g double %g long %g", q, f.max_rel, d.max_rel, l.max_rel);
        ck_assert_msg(f.max_rel <= 2000 * 0x1p-24 && d.max_rel <= 2000 * 0x1p-53 &&
                          l.max_rel <= 2000 * 0x1p-64,
                      "q %g: float %g double %g long %g", q, f.max_rel, d.max_rel, l.max_rel);
    }
    ft_config_free(cfg);
}
END_TEST

START_TEST(R15_exact_ties_freeze)
{
    /* R10's tie rule (load = w_c is frozen) in exact arithmetic: with q =
     * 1/2 on a small pile every load is exact in binary64 too, so w_c set
     * to a grain's load freezes that grain in every mode alike. */
    ft_config *cfg = ts_rain(6, 8, 2);
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, cfg), FT_OK);
    ck_assert_int_eq(
        ft_loads_compute_in(cfg, INFINITY, 0.5, FT_PRECISION_EXACT, ft_exact_backend(), &ld),
        FT_OK);
    double top = 0;
    size_t at = 0;
    for (size_t s = 0; s < ld.n_sites; s++)
        if (ld.load[s] > top && ld.load[s] != floor(ld.load[s])) {
            top = ld.load[s];
            at = s;
        }
    ck_assert_msg(top > 1, "no fractional load");
    for (int p = 0; p < 4; p++) {
        ck_assert_int_eq(
            ft_loads_compute_in(cfg, top, 0.5, (ft_precision)p, ft_exact_backend(), &ld), FT_OK);
        ck_assert_msg(ld.frozen[at] == 1, "%s: a load equal to w_c = %.17g not frozen",
                      ft_precision_name((ft_precision)p), top);
        ft_exact_error e = compare(cfg, top, 0.5, (ft_precision)p);
        ck_assert_uint_eq(e.frozen_differ, 0);
    }
    ft_loads_clear(&ld);
    ft_config_free(cfg);
}
END_TEST

START_TEST(R15_runs_in_every_mode)
{
    /* A run with each precision: no NaN, loads >= 1, and, inside the
     * theorem (q = 1/2, 12 rows, at most 114 grains: N 2^H < 2^19, within
     * even float's 24 bits), the same trace and map as binary64. */
    ft_params sc;
    ft_params_init(&sc);
    sc.width = 10;
    sc.height = 12;
    sc.w_c = 4;
    sc.taps = 30;
    char *map0 = NULL;
    char *tr0 = ts_run_scene(&sc, NULL, &map0);
    for (int p = 1; p < 4; p++) {
        sc.precision = (ft_precision)p;
        char *map = NULL;
        char *tr = ts_run_scene(&sc, NULL, &map);
        ck_assert_msg(strstr(tr, "nan") == NULL, "%s: NaN in the trace",
                      ft_precision_name(sc.precision));
        ck_assert_msg(strcmp(tr, tr0) == 0 && strcmp(map, map0) == 0, "%s differs from double",
                      ft_precision_name(sc.precision));
        free(tr);
        free(map);
    }
    /* schedule = move in exact arithmetic, and its loads */
    sc.schedule = FT_SCHEDULE_MOVE;
    sc.precision = FT_PRECISION_EXACT;
    sc.taps = 3;
    ft_sim *sim = NULL;
    ft_sim_options opt = {NULL, NULL, NULL, NULL, ft_exact_backend()};
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_ERR_UNSUPPORTED); /* no exact: refused */
    ck_assert_int_eq(ft_sim_new(&sc, NULL, &opt, &sim), FT_OK);
    for (int t = 0; t < 3; t++)
        ft_sim_tap(sim);
    const ft_loads *ld = ft_sim_loads(sim);
    const ft_config *cfg = ft_sim_config(sim);
    for (size_t i = 0; i < ft_config_grain_count(cfg); i++) {
        ft_grain g = ft_config_grain(cfg, i);
        ck_assert(ld->load[ft_config_site_index(cfg, g.x, g.y)] >= 1.0);
    }
    ck_assert(fabs(ld->totals.F + ld->totals.WL + ld->totals.WR + ld->totals.U -
                   (double)ft_config_grain_count(cfg)) == 0.0);
    ft_sim_free(sim);
    free(tr0);
    free(map0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("precision modes (R15, R10)");
    TCase *tc = tcase_create("precision");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, R15_modes_parse_and_combine);
    tcase_add_test(tc, R15_exact_against_itself_and_double_mode_is_R10);
    tcase_add_test(tc, R10_binary64_is_exact_within_the_theorem);
    tcase_add_test(tc, R10_binary64_rounds_beyond_the_theorem_within_the_bound);
    tcase_add_test(tc, R15_modes_order_as_their_roundoffs);
    tcase_add_test(tc, R15_exact_ties_freeze);
    tcase_add_test(tc, R15_runs_in_every_mode);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
