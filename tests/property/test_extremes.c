/* test_extremes.c - numerical stability at the extremes (issue 6, section
 * 5): every threshold, share and bias at its edges, the smallest and the
 * largest boxes, empty, fully frozen and unfrozen piles, through both
 * engines and both schedules.
 *
 * Nothing may produce a NaN, an infinite or negative load, a load below 1,
 * a crash or a hang (ctest's timeout); conservation must hold within R10's
 * bound; and the closed behaviours must hold exactly: w_c <= 1 freezes
 * everything (R13), w_c = inf nothing, and the fast engine agrees with the
 * reference (R14). */
#include "support.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double wcs[] = {0.0, 1.0, 1.0 + 0x1p-52, 2.0, 2.0 - 0x1p-52, 1e300, INFINITY};
static const double qs[] = {0.0, 0x1p-1074, 0.5, 1.0 - 0x1p-53, 1.0};
static const double pups[] = {0.0, 0.5, 1.0};

/* Every load finite, >= 1 and not NaN, the totals finite and >= 0, and
 * conservation within R10's bound; returns a description or NULL. */
static const char *loads_sane(const ft_config *cfg, const ft_loads *ld)
{
    size_t n = ft_config_grain_count(cfg);
    for (size_t i = 0; i < n; i++) {
        ft_grain g = ft_config_grain(cfg, i);
        double v = ld->load[ft_config_site_index(cfg, g.x, g.y)];
        if (!(v >= 1.0) || !isfinite(v))
            return "a load below 1, infinite or NaN";
    }
    const ft_totals *t = &ld->totals;
    if (!(t->F >= 0 && t->WL >= 0 && t->WR >= 0 && t->U >= 0) ||
        !isfinite(t->F + t->WL + t->WR + t->U))
        return "a total negative, infinite or NaN";
    if (!(fabs(t->F + t->WL + t->WR + t->U - (double)n) <= ft_loads_conservation_bound(n)))
        return "conservation outside R10's bound";
    return NULL;
}

static const char *obs_sane(const ft_obs *o)
{
    if (!(o->rho >= 0 && o->rho <= 1) || !(o->mu >= 0 && o->mu <= 1) || !(o->R >= 0 && o->R <= 1) ||
        !(o->phi >= 0 && o->phi <= 1))
        return "an observable outside [0, 1] or NaN";
    return NULL;
}

START_TEST(extremes_every_threshold_share_and_bias)
{
    /* 7 thresholds x 5 shares x 3 biases x 2 schedules x 2 engines, on a
     * small rained box, 6 taps each, every tap checked; the engines
     * compared at every tap. */
    size_t runs = 0;
    for (size_t w = 0; w < 7; w++)
        for (size_t k = 0; k < 5; k++)
            for (size_t b = 0; b < 3; b++)
                for (int s = 0; s < 2; s++) {
                    ft_params sc;
                    ft_params_init(&sc);
                    sc.width = 7;
                    sc.height = 9;
                    sc.w_c = wcs[w];
                    sc.q = qs[k];
                    sc.p_up = pups[b];
                    sc.schedule = s ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
                    sc.seed = (uint32_t)(1 + w + 7 * k);
                    ft_params fs = sc;
                    fs.engine = FT_ENGINE_FAST;
                    ft_sim *ref = NULL, *fast = NULL;
                    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &ref), FT_OK);
                    ck_assert_int_eq(ft_sim_new(&fs, NULL, NULL, &fast), FT_OK);
                    char *start = ts_map_text(ft_sim_config(ref));
                    for (int t = 0; t <= 6; t++) {
                        if (t > 0) {
                            ft_sim_tap(ref);
                            ft_sim_tap(fast);
                        }
                        ft_obs a = *ft_sim_observe(ref), f = *ft_sim_observe(fast);
                        const char *why = obs_sane(&a);
                        if (why == NULL)
                            why = loads_sane(ft_sim_config(ref), ft_sim_loads(ref));
                        ck_assert_msg(why == NULL, "w_c %a q %a p_up %g schedule %d tap %d: %s",
                                      wcs[w], qs[k], pups[b], s, t, why);
                        ck_assert_msg(memcmp(&a.rho, &f.rho, sizeof a.rho) == 0 && a.N == f.N &&
                                          memcmp(&a.R, &f.R, sizeof a.R) == 0 &&
                                          memcmp(&a.phi, &f.phi, sizeof a.phi) == 0 &&
                                          memcmp(&a.mu, &f.mu, sizeof a.mu) == 0,
                                      "w_c %a q %a p_up %g schedule %d tap %d: engines differ",
                                      wcs[w], qs[k], pups[b], s, t);
                        /* R13: w_c <= 1 freezes everything, inf nothing */
                        if (a.N > 0 && wcs[w] <= 1.0)
                            ck_assert(a.phi == 1.0);
                        if (isinf(wcs[w]))
                            ck_assert(a.phi == 0.0 && a.R == 0.0);
                    }
                    if (wcs[w] <= 1.0) { /* all frozen: taps change nothing */
                        char *end = ts_map_text(ft_sim_config(ref));
                        ck_assert_str_eq(start, end);
                        free(end);
                    }
                    free(start);
                    ft_sim_free(ref);
                    ft_sim_free(fast);
                    runs++;
                }
    ck_assert_uint_eq(runs, 7 * 5 * 3 * 2);
}
END_TEST

START_TEST(extremes_loads_on_deep_and_unrelaxed_piles)
{
    /* R10 on configurations where the shares are at their extremes: the
     * ground state (the heaviest loads) of a deep narrow box and random
     * unrelaxed configurations (same-row shares, unsupported grains),
     * for every threshold and share; the subnormal share 2^-1074 must not
     * turn into a NaN or a negative rest. */
    ft_config *deep = NULL;
    ck_assert_int_eq(ft_config_new_ground(3, 2000, &deep), FT_OK);
    ts_rand r = {44};
    ft_config *cfgs[4] = {deep, ts_random_config(&r, 12, 12, 0.8), ts_random_config(&r, 2, 30, 1.0),
                          ts_random_config(&r, 40, 3, 0.5)};
    for (int c = 0; c < 4; c++) {
        ft_loads ld;
        ck_assert_int_eq(ft_loads_init(&ld, cfgs[c]), FT_OK);
        for (size_t w = 0; w < 7; w++)
            for (size_t k = 0; k < 5; k++) {
                ft_loads_compute(cfgs[c], wcs[w], qs[k], &ld);
                const char *why = loads_sane(cfgs[c], &ld);
                ck_assert_msg(why == NULL, "config %d w_c %a q %a: %s", c, wcs[w], qs[k], why);
                /* R10's tie rule at the edges: w_c = 1 freezes all (every
                 * load >= 1), 1 + 2^-52 only the grains that carry some */
                if (wcs[w] == 1.0)
                    ck_assert_uint_eq(ld.totals.n_frozen, ft_config_grain_count(cfgs[c]));
                /* the fast engine's pass, bit for bit */
                ft_loads lf;
                ck_assert_int_eq(ft_loads_init(&lf, cfgs[c]), FT_OK);
                ck_assert_int_eq(ts_loads_fast(cfgs[c], wcs[w], qs[k], &lf), FT_OK);
                ck_assert(memcmp(ld.load, lf.load, ld.n_sites * sizeof(double)) == 0);
                ck_assert(memcmp(ld.frozen, lf.frozen, ld.n_sites) == 0);
                ft_loads_clear(&lf);
            }
        ft_loads_clear(&ld);
        ft_config_free(cfgs[c]);
    }
}
END_TEST

START_TEST(extremes_smallest_boxes_and_empty_piles)
{
    /* L = 2, H = 1 (one row of two sites), max_grains = 0
     * (nothing to tap, nothing drawn in the taps), and the ground state
     * (density 1, nowhere to move), in both engines. */
    static const struct {
        int32_t L, H;
        uint64_t cap;
        ft_init init;
    } cases[] = {{2, 1, FT_NO_CAP, FT_INIT_RAIN},   {2, 2, FT_NO_CAP, FT_INIT_RAIN},
                 {2, 1, 0, FT_INIT_RAIN},           {30, 30, 0, FT_INIT_RAIN},
                 {2, 1, FT_NO_CAP, FT_INIT_GROUND}, {9, 9, FT_NO_CAP, FT_INIT_GROUND}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++)
        for (int e = 0; e < 2; e++) {
            ft_params sc;
            ft_params_init(&sc);
            sc.width = cases[c].L;
            sc.height = cases[c].H;
            sc.max_grains = cases[c].cap;
            sc.init = cases[c].init;
            sc.engine = (ft_engine)e;
            sc.w_c = 3;
            ft_sim *sim = NULL;
            ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
            for (int t = 0; t < 5; t++)
                ft_sim_tap(sim);
            ft_obs o = *ft_sim_observe(sim);
            ck_assert_msg(obs_sane(&o) == NULL, "case %zu engine %d", c, e);
            if (cases[c].cap == 0) {
                ck_assert(o.N == 0 && o.rho == 0 && o.mu == 0 && o.R == 0 && o.phi == 0);
                ck_assert(ft_sim_loads(sim)->totals.F == 0 && ft_sim_loads(sim)->totals.U == 0);
            }
            if (cases[c].init == FT_INIT_GROUND) /* every site full: no move, no fall (a
                                                    corner grain may turn, which mu counts) */
                ck_assert(o.rho == 1.0 && o.N == ft_config_site_count(ft_sim_config(sim)));
            ft_sim_free(sim);
        }
}
END_TEST

START_TEST(extremes_boxes_at_the_caps)
{
    /* The widest box (L = 2^20, H = 1: 2^20 sites) and the tallest (L = 2,
     * H = 2^20: 1.5 x 2^20 sites), both engines.  The rain's stopping test
     * is O(1) per drop in both (R8), so the wide rain takes about 2 L ln L
     * draws; in the tall box every grain falls through about H rows, so
     * its rain is capped at 20 grains (20 x 2^20 fall steps).  One tap each
     * (a sweep of the tall box visits 1.5 x 2^20 sites). */
    static const struct {
        int32_t L, H;
        uint64_t cap;
    } cases[] = {{FT_MAX_WIDTH, 1, FT_NO_CAP}, {2, FT_MAX_HEIGHT, 20}};
    for (size_t c = 0; c < 2; c++) {
        char *maps[2];
        ft_obs obs[2];
        for (int e = 0; e < 2; e++) {
            ft_params sc;
            ft_params_init(&sc);
            sc.width = cases[c].L;
            sc.height = cases[c].H;
            sc.max_grains = cases[c].cap;
            sc.engine = (ft_engine)e;
            sc.w_c = 5;
            ft_sim *sim = NULL;
            ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
            ft_sim_tap(sim);
            obs[e] = *ft_sim_observe(sim);
            ck_assert_msg(obs_sane(&obs[e]) == NULL, "case %zu engine %d", c, e);
            ck_assert_msg(loads_sane(ft_sim_config(sim), ft_sim_loads(sim)) == NULL,
                          "case %zu engine %d", c, e);
            ck_assert(ft_config_unstable_count(ft_sim_config(sim)) == 0);
            maps[e] = ts_map_text(ft_sim_config(sim));
            ft_sim_free(sim);
        }
        ck_assert_msg(strcmp(maps[0], maps[1]) == 0, "case %zu: engines differ", c);
        ck_assert(obs[0].N == obs[1].N && obs[0].rho == obs[1].rho);
        if (c == 0) /* a row of 2^20 sites after the rain: about 3/4 full */
            ck_assert_msg(obs[0].N > FT_MAX_WIDTH / 2, "N = %zu", obs[0].N);
        else
            ck_assert_uint_eq(obs[0].N, 20);
        free(maps[0]);
        free(maps[1]);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("extremes");
    TCase *tc = tcase_create("extremes");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, extremes_every_threshold_share_and_bias);
    tcase_add_test(tc, extremes_loads_on_deep_and_unrelaxed_piles);
    tcase_add_test(tc, extremes_smallest_boxes_and_empty_piles);
    tcase_add_test(tc, extremes_boxes_at_the_caps);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
