/* test_properties.c - the model's invariants over hundreds of random scenes
 * and configurations, including extreme ones.  Every case is generated from
 * a printed seed: a failure message names it, and `ts_rand r = {SEED}`
 * reproduces the case alone.
 *
 *  - no overlaps, list and map agree, R3: after every placement, fall,
 *    move, turn and sweep (R2, R3, R7, R11);
 *  - relaxed after every relaxation (R9, R11(d));
 *  - weight conservation within the bound of R10, U = 0 when relaxed;
 *  - the Tetris limit (R13);
 *  - w_c <= 1 freezes everything (R13);
 *  - mirror symmetry of the loads (R1, R10);
 *  - determinism, N constant, observables in [0, 1] (R12). */
#include "support.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double extreme_wc[] = {0.0, 1.0, 1.0 + 0x1p-52, 2.0,   2.0 - 0x1p-52,
                                    3.5, 8.0, 20.0,          1e300, INFINITY};
static const double extreme_q[] = {0.0, 0x1p-1074, 0.5, 1.0 - 0x1p-53, 1.0, 0.1, 0.7};

/* A random scene, often extreme: L = 2, H = 1, p_up in {0, 1}, q in {0, 1},
 * max_grains = 0, both schedules, rain, ground and map starts. */
static ft_params random_scene(ts_rand *r, ft_config **initial)
{
    ft_params sc;
    ft_params_init(&sc);
    sc.width = ts_below(r, 5) == 0 ? 2 : 2 + (int32_t)ts_below(r, 11);
    sc.height = ts_below(r, 5) == 0 ? 1 : 1 + (int32_t)ts_below(r, 12);
    sc.w_c = ts_below(r, 3) == 0 ? ts_unit(r) * 30.0 : extreme_wc[ts_below(r, 10)];
    sc.q = ts_below(r, 3) == 0 ? ts_unit(r) : extreme_q[ts_below(r, 7)];
    uint64_t pu = ts_below(r, 4);
    sc.p_up = pu == 0 ? 0.0 : pu == 1 ? 1.0 : ts_unit(r);
    sc.seed = (uint32_t)(1 + ts_below(r, 4294967295u));
    sc.taps = ts_below(r, 16);
    sc.schedule = ts_below(r, 2) ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
    if (ts_below(r, 8) == 0)
        sc.max_grains = ts_below(r, 4) == 0 ? 0 : ts_below(r, 40);
    *initial = NULL;
    uint64_t init = ts_below(r, 6);
    if (init == 0)
        sc.init = FT_INIT_GROUND;
    else if (init == 1) {
        sc.init = FT_INIT_MAP;
        *initial = ts_random_config(r, sc.width, sc.height, ts_unit(r));
    }
    return sc;
}

static void check_obs_ranges(const ft_obs *o, uint64_t seed)
{
    ck_assert_msg(o->rho >= 0 && o->rho <= 1 && o->mu >= 0 && o->mu <= 1 && o->R >= 0 &&
                      o->R <= 1 && o->phi >= 0 && o->phi <= 1,
                  "case seed %llu t %llu: observable out of [0,1]", (unsigned long long)seed,
                  (unsigned long long)o->t);
}

/* Conservation (R10) and the load invariants, for any configuration. */
static void check_loads(const ft_config *c, double w_c, double q, uint64_t seed)
{
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, c), FT_OK);
    ft_loads_compute(c, w_c, q, &ld);
    size_t n = ft_config_grain_count(c);
    double sum = ld.totals.F + ld.totals.WL + ld.totals.WR + ld.totals.U;
    ck_assert_msg(fabs(sum - (double)n) <= ft_loads_conservation_bound(n),
                  "case seed %llu: F+WL+WR+U = %.17g, N = %zu, bound %g (q %a, w_c %g)",
                  (unsigned long long)seed, sum, n, ft_loads_conservation_bound(n), q, w_c);
    if (ft_config_unstable_count(c) == 0)
        ck_assert_msg(ld.totals.U == 0.0, "case seed %llu: U = %g on a relaxed pile",
                      (unsigned long long)seed, ld.totals.U);
    size_t frozen = 0;
    for (size_t i = 0; i < n; i++) {
        ft_grain g = ft_config_grain(c, i);
        size_t s = ft_config_site_index(c, g.x, g.y);
        ck_assert_msg(ld.load[s] >= 1.0 && !isnan(ld.load[s]),
                      "case seed %llu: load %g < 1 at (%d,%d)", (unsigned long long)seed,
                      ld.load[s], g.x, g.y);
        ck_assert_int_eq(ld.frozen[s], ld.load[s] >= w_c);
        frozen += ld.frozen[s];
    }
    ck_assert_uint_eq(frozen, ld.totals.n_frozen);
    ck_assert(ld.totals.WL >= 0 && ld.totals.WR >= 0 && ld.totals.F >= 0 && ld.totals.U >= 0);
    ft_loads_clear(&ld);
}

START_TEST(P_invariants_after_every_step_and_tap)
{
    ts_rand r = {1001};
    for (int k = 0; k < 1000; k++) {
        uint64_t seed = r.state;
        ft_config *initial = NULL;
        ft_params sc = random_scene(&r, &initial);
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, initial, NULL, &sim), FT_OK);
        const ft_config *c = ft_sim_config(sim);
        ck_assert_msg(ts_invariant_violation(c) == NULL, "case seed %llu: %s",
                      (unsigned long long)seed, ts_invariant_violation(c));
        ck_assert_msg(ft_config_unstable_count(c) == 0, "case seed %llu: initial packing unrelaxed",
                      (unsigned long long)seed);
        size_t n = ft_config_grain_count(c);
        ts_hook_state st = {.expected_n = n};
        ft_sim_set_hook(sim, ts_check_hook, &st);
        ft_obs o = *ft_sim_observe(sim);
        check_obs_ranges(&o, seed);
        for (uint64_t t = 1; t <= sc.taps; t++) {
            ft_sim_tap(sim);
            ck_assert_msg(st.failure == NULL, "case seed %llu tap %llu: %s",
                          (unsigned long long)seed, (unsigned long long)t, st.detail);
            ck_assert_msg(ft_config_unstable_count(c) == 0,
                          "case seed %llu tap %llu: not relaxed after relaxation",
                          (unsigned long long)seed, (unsigned long long)t);
            o = *ft_sim_observe(sim);
            ck_assert_uint_eq(o.N, n);
            ck_assert_uint_eq(o.t, t);
            check_obs_ranges(&o, seed);
        }
        check_loads(c, sc.w_c, sc.q, seed);
        ft_sim_free(sim);
        ft_config_free(initial);
    }
}
END_TEST

START_TEST(P_conservation_on_random_configurations)
{
    /* Relaxed and unrelaxed configurations, every extreme q and w_c, boxes
     * up to 30 x 30. */
    ts_rand r = {2002};
    for (int k = 0; k < 600; k++) {
        uint64_t seed = r.state;
        int32_t L = 2 + (int32_t)ts_below(&r, 29), H = 1 + (int32_t)ts_below(&r, 30);
        ft_config *c = ts_below(&r, 2) ? ts_random_relaxed(&r, L, H)
                                       : ts_random_config(&r, L, H, ts_unit(&r));
        double q = ts_below(&r, 3) == 0 ? ts_unit(&r) : extreme_q[ts_below(&r, 7)];
        double w_c = ts_below(&r, 3) == 0 ? ts_unit(&r) * 40 : extreme_wc[ts_below(&r, 10)];
        check_loads(c, w_c, q, seed);
        ft_config_free(c);
    }
}
END_TEST

START_TEST(P_tetris_limit_inf_equals_large_finite)
{
    /* R13: w_c = inf, 1e18 and N + 1 give the same trace and final map,
     * draw for draw, with R = phi = 0; and with nothing frozen schedule =
     * move equals schedule = tap. */
    ts_rand r = {3003};
    for (int k = 0; k < 300; k++) {
        uint64_t seed = r.state;
        ft_config *initial = NULL;
        ft_params sc = random_scene(&r, &initial);
        sc.taps = 1 + ts_below(&r, 12);
        sc.w_c = INFINITY;
        sc.schedule = FT_SCHEDULE_TAP;
        char *map_inf = NULL, *map_big = NULL, *map_n1 = NULL, *map_mv = NULL;
        char *tr_inf = ts_run_scene(&sc, initial, &map_inf);
        ft_sim *probe = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, initial, NULL, &probe), FT_OK);
        size_t n = ft_config_grain_count(ft_sim_config(probe));
        ft_sim_free(probe);
        sc.w_c = 1e18;
        char *tr_big = ts_run_scene(&sc, initial, &map_big);
        sc.w_c = (double)n + 1.0;
        char *tr_n1 = ts_run_scene(&sc, initial, &map_n1);
        sc.w_c = INFINITY;
        sc.schedule = FT_SCHEDULE_MOVE;
        char *tr_mv = ts_run_scene(&sc, initial, &map_mv);
        ck_assert_msg(strcmp(tr_inf, tr_big) == 0 && strcmp(map_inf, map_big) == 0,
                      "case seed %llu: w_c = inf and 1e18 differ", (unsigned long long)seed);
        ck_assert_msg(strcmp(tr_inf, tr_n1) == 0 && strcmp(map_inf, map_n1) == 0,
                      "case seed %llu: w_c = inf and N+1 differ", (unsigned long long)seed);
        ck_assert_msg(strcmp(tr_inf, tr_mv) == 0 && strcmp(map_inf, map_mv) == 0,
                      "case seed %llu: schedule move and tap differ at w_c = inf",
                      (unsigned long long)seed);
        /* R and phi columns are all zero: every line ends ",0,0,N". */
        for (char *line = strchr(tr_inf, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
            char *comma = line;
            for (int f = 0; f < 3; f++)
                comma = strchr(comma, ',') + 1;
            ck_assert_msg(strncmp(comma, "0,0,", 4) == 0,
                          "case seed %llu: R or phi non-zero: %.40s", (unsigned long long)seed,
                          line);
        }
        free(tr_inf);
        free(tr_big);
        free(tr_n1);
        free(tr_mv);
        free(map_inf);
        free(map_big);
        free(map_n1);
        free(map_mv);
        ft_config_free(initial);
    }
}
END_TEST

START_TEST(P_wc_at_most_one_freezes_the_pile)
{
    ts_rand r = {4004};
    static const double wcs[] = {0.0, 0.5, 1.0};
    for (int k = 0; k < 150; k++) {
        uint64_t seed = r.state;
        ft_config *initial = NULL;
        ft_params sc = random_scene(&r, &initial);
        sc.w_c = wcs[ts_below(&r, 3)];
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, initial, NULL, &sim), FT_OK);
        ft_config *before = NULL;
        ck_assert_int_eq(ft_config_copy(ft_sim_config(sim), &before), FT_OK);
        for (int t = 0; t < 5; t++) {
            ft_sim_tap(sim);
            ck_assert_msg(ft_sim_observe(sim)->mu == 0.0, "case seed %llu: a grain moved",
                          (unsigned long long)seed);
            if (ft_sim_observe(sim)->N > 0)
                ck_assert(ft_sim_observe(sim)->phi == 1.0);
        }
        ck_assert_msg(ft_config_equal(before, ft_sim_config(sim)), "case seed %llu: pile changed",
                      (unsigned long long)seed);
        ft_config_free(before);
        ft_sim_free(sim);
        ft_config_free(initial);
    }
}
END_TEST

START_TEST(P_mirror_symmetry_of_loads)
{
    /* Loads of the mirror image (x -> 2L-2-x, A <-> B) are the mirrored
     * loads.  Exactly for q = 1/2 on relaxed piles of at most 16 rows and
     * 2^9 grains (dyadic loads of at most 25 bits: no rounding; R10).
     * Otherwise rounding may differ, because the mirror changes which giver
     * of a row is added first; then the loads agree within the bound of R10
     * (each is within it of the exact value), and frozen flags agree unless
     * a load lies within that bound of w_c. */
    ts_rand r = {5005};
    for (int k = 0; k < 400; k++) {
        uint64_t seed = r.state;
        int exact = k % 2 == 0;
        int32_t L = 2 + (int32_t)ts_below(&r, 15), H = 1 + (int32_t)ts_below(&r, 16);
        ft_config *c = exact || ts_below(&r, 2) ? ts_random_relaxed(&r, L, H)
                                                : ts_random_config(&r, L, H, ts_unit(&r));
        double q = exact ? 0.5 : extreme_q[ts_below(&r, 7)];
        double w_c = extreme_wc[ts_below(&r, 10)];
        ft_config *m = NULL;
        ck_assert_int_eq(ft_config_mirror(c, &m), FT_OK);
        ft_loads a, b;
        ck_assert_int_eq(ft_loads_init(&a, c), FT_OK);
        ck_assert_int_eq(ft_loads_init(&b, m), FT_OK);
        ft_loads_compute(c, w_c, q, &a);
        ft_loads_compute(m, w_c, q, &b);
        size_t n = ft_config_grain_count(c);
        double tol = exact ? 0.0 : 2 * ft_loads_conservation_bound(n);
        int near_tie = 0;
        for (size_t i = 0; i < n; i++) {
            ft_grain g = ft_config_grain(c, i);
            double la = a.load[ft_config_site_index(c, g.x, g.y)];
            near_tie |= !exact && fabs(la - w_c) <= tol; /* exact: ties agree too */
        }
        if (!near_tie) {
            for (size_t i = 0; i < n; i++) {
                ft_grain g = ft_config_grain(c, i);
                size_t sa = ft_config_site_index(c, g.x, g.y);
                size_t sb = ft_config_site_index(m, 2 * L - 2 - g.x, g.y);
                ck_assert_msg(fabs(a.load[sa] - b.load[sb]) <= tol,
                              "case seed %llu: load at (%d,%d) %a, mirrored %a (q %a)",
                              (unsigned long long)seed, g.x, g.y, a.load[sa], b.load[sb], q);
                ck_assert_int_eq(a.frozen[sa], b.frozen[sb]);
            }
            ck_assert_msg(
                fabs(a.totals.WL - b.totals.WR) <= tol && fabs(a.totals.WR - b.totals.WL) <= tol &&
                    fabs(a.totals.F - b.totals.F) <= tol && fabs(a.totals.U - b.totals.U) <= tol,
                "case seed %llu: totals not mirrored", (unsigned long long)seed);
        } else {
            ck_assert(!exact);
        }
        ft_loads_clear(&a);
        ft_loads_clear(&b);
        ft_config_free(m);
        ft_config_free(c);
    }
}
END_TEST

START_TEST(P_determinism_same_scene_same_bytes)
{
    ts_rand r = {6006};
    for (int k = 0; k < 80; k++) {
        uint64_t seed = r.state;
        ft_config *initial = NULL;
        ft_params sc = random_scene(&r, &initial);
        char *m1 = NULL, *m2 = NULL;
        char *t1 = ts_run_scene(&sc, initial, &m1), *t2 = ts_run_scene(&sc, initial, &m2);
        ck_assert_msg(strcmp(t1, t2) == 0 && strcmp(m1, m2) == 0, "case seed %llu: two runs differ",
                      (unsigned long long)seed);
        free(t1);
        free(t2);
        free(m1);
        free(m2);
        ft_config_free(initial);
    }
}
END_TEST

START_TEST(P_realistic_pile_stays_valid)
{
    /* One realistic scene (the defaults, L = H = 40, 60 taps) checked step by
     * step: thousands of moves, turns and falls. */
    ft_params sc;
    ft_params_init(&sc);
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
    size_t n = ft_config_grain_count(ft_sim_config(sim));
    ts_hook_state st = {.expected_n = n};
    ft_sim_set_hook(sim, ts_check_hook, &st);
    for (int t = 0; t < 60; t++) {
        ft_sim_tap(sim);
        ck_assert_msg(st.failure == NULL, "tap %d: %s", t + 1, st.detail);
        ck_assert_uint_eq(ft_config_unstable_count(ft_sim_config(sim)), 0);
    }
    ck_assert_uint_gt(st.moves, 1000);
    ck_assert_uint_gt(st.turns, 10);
    ck_assert_uint_gt(st.falls, 1000);
    check_loads(ft_sim_config(sim), sc.w_c, sc.q, 0);
    ft_sim_free(sim);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("properties");
    TCase *tc = tcase_create("properties");
    tcase_set_timeout(tc, 240);
    tcase_add_test(tc, P_invariants_after_every_step_and_tap);
    tcase_add_test(tc, P_conservation_on_random_configurations);
    tcase_add_test(tc, P_tetris_limit_inf_equals_large_finite);
    tcase_add_test(tc, P_wc_at_most_one_freezes_the_pile);
    tcase_add_test(tc, P_mirror_symmetry_of_loads);
    tcase_add_test(tc, P_determinism_same_scene_same_bytes);
    tcase_add_test(tc, P_realistic_pile_stays_valid);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
