/* test_fast.c - spec/MODEL.md R14: the fast engine computes
 * the model byte for byte as the reference engine does
 * (src/model/engine_fast.c, fast_loads.c against engine_ref.c).
 *
 * Property tests on random scenes (every init kind, both schedules, every
 * record set, thresholds from 0 to inf, q and p_up at their ends): the two
 * engines' observables at every tap, final maps and loads are compared bit
 * for bit.  The incremental loads of schedule = move are compared with a
 * full R10 pass after every changing excitation step.  The vectors and the
 * independent reference files are replayed with engine = fast by ctest
 * (label `fast`: tests/verify.sh, tests/reference.cmake). */
#include "support.h"

#include "model/engine_fast.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A random small scene; *initial receives a random (generally unrelaxed)
 * configuration for init = map. */
static void random_scene(ts_rand *r, ft_params *sc, ft_config **initial)
{
    static const double wcs[] = {0.0, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 10.0, INFINITY};
    static const double ends[] = {0.0, 0.5, 1.0};
    ft_params_init(sc);
    sc->width = (int32_t)(2 + ts_below(r, 23));
    sc->height = (int32_t)(1 + ts_below(r, 24));
    sc->w_c = ts_below(r, 3) ? wcs[ts_below(r, 9)] : 20.0 * ts_unit(r);
    sc->q = ts_below(r, 2) ? ends[ts_below(r, 3)] : ts_unit(r);
    sc->p_up = ts_below(r, 2) ? ends[ts_below(r, 3)] : ts_unit(r);
    sc->seed = (uint32_t)(1 + ts_below(r, UINT32_MAX));
    sc->taps = ts_below(r, 26);
    sc->schedule = ts_below(r, 2) ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
    sc->record = (unsigned)ts_below(r, FT_REC_KNOWN + 1); /* mu_pile too (R12) */
    if (ts_below(r, 4) == 0)
        sc->max_grains = ts_below(r, 80);
    *initial = NULL;
    uint64_t k = ts_below(r, 8);
    if (k == 0)
        sc->init = FT_INIT_GROUND;
    else if (k <= 2) {
        sc->init = FT_INIT_MAP;
        *initial = ts_random_config(r, sc->width, sc->height, ts_unit(r));
    }
    sc->rain_stop = (ft_rain_stop)ts_below(r, FT_RAIN_STOP_COUNT); /* R8's two readings */
}

/* Bitwise equality of two observations. */
static int same_obs(const ft_obs *a, const ft_obs *b)
{
    return a->t == b->t && a->N == b->N && memcmp(&a->rho, &b->rho, sizeof a->rho) == 0 &&
           memcmp(&a->mu, &b->mu, sizeof a->mu) == 0 && memcmp(&a->R, &b->R, sizeof a->R) == 0 &&
           memcmp(&a->phi, &b->phi, sizeof a->phi) == 0 &&
           memcmp(&a->mu_pile, &b->mu_pile, sizeof a->mu_pile) == 0;
}

/* Loads and totals equal bit for bit; returns the first differing site or
 * -1 (-2 for the totals). */
static long loads_differ(const ft_loads *a, const ft_loads *b)
{
    for (size_t s = 0; s < a->n_sites; s++)
        if (memcmp(&a->load[s], &b->load[s], sizeof(double)) != 0 || a->frozen[s] != b->frozen[s])
            return (long)s;
    const ft_totals *x = &a->totals, *y = &b->totals;
    if (memcmp(&x->F, &y->F, sizeof x->F) != 0 || memcmp(&x->WL, &y->WL, sizeof x->WL) != 0 ||
        memcmp(&x->WR, &y->WR, sizeof x->WR) != 0 || memcmp(&x->U, &y->U, sizeof x->U) != 0 ||
        x->n_frozen != y->n_frozen)
        return -2;
    return -1;
}

START_TEST(R14_fast_equals_ref_on_random_scenes)
{
    /* 600 scenes; in every other one the loads are also compared after every
     * tap (which makes the fast engine take its loads from a full pass more
     * often: the others leave it its own schedule of passes). */
    static const uint64_t seeds[] = {1, 20261212};
    size_t taps_compared = 0, moves_schedule = 0, maps = 0, frozen_seen = 0, first_reject = 0;
    size_t pile_moves = 0;
    for (size_t s = 0; s < 2; s++) {
        ts_rand r = {seeds[s]};
        for (int i = 0; i < 300; i++) {
            ft_params sc, fs;
            ft_config *initial;
            random_scene(&r, &sc, &initial);
            fs = sc;
            fs.engine = FT_ENGINE_FAST;
            ft_sim *ref = NULL, *fast = NULL;
            ck_assert_int_eq(ft_sim_new(&sc, initial, NULL, &ref), FT_OK);
            ck_assert_int_eq(ft_sim_new(&fs, initial, NULL, &fast), FT_OK);
            bool every_tap = i % 2 == 1;
            for (uint64_t t = 0;; t++) {
                ft_obs a = *ft_sim_observe(ref), b = *ft_sim_observe(fast);
                ck_assert_msg(same_obs(&a, &b),
                              "seed %llu case %d tap %llu: rho %.17g/%.17g mu %.17g/%.17g R "
                              "%.17g/%.17g phi %.17g/%.17g N %zu/%zu mu_pile %.17g/%.17g",
                              (unsigned long long)seeds[s], i, (unsigned long long)t, a.rho, b.rho,
                              a.mu, b.mu, a.R, b.R, a.phi, b.phi, a.N, b.N, a.mu_pile, b.mu_pile);
                taps_compared++;
                pile_moves += a.mu_pile > 0.0; /* R12: mu_pile recorded and not 0 */
                if (every_tap || t == sc.taps) {
                    long d = loads_differ(ft_sim_loads(ref), ft_sim_loads(fast));
                    ck_assert_msg(d == -1, "seed %llu case %d tap %llu: loads differ at %ld",
                                  (unsigned long long)seeds[s], i, (unsigned long long)t, d);
                    frozen_seen += ft_sim_loads(ref)->totals.n_frozen > 0;
                }
                if (t == sc.taps)
                    break;
                ft_sim_tap(ref);
                ft_sim_tap(fast);
            }
            char *ma = ts_map_text(ft_sim_config(ref)), *mb = ts_map_text(ft_sim_config(fast));
            ck_assert_msg(strcmp(ma, mb) == 0, "seed %llu case %d: final maps differ\n%s\n%s",
                          (unsigned long long)seeds[s], i, ma, mb);
            /* the fast engine's configuration numbers the grains in site
             * order, as the reference does */
            const ft_config *ca = ft_sim_config(ref), *cb = ft_sim_config(fast);
            ck_assert_uint_eq(ft_config_grain_count(ca), ft_config_grain_count(cb));
            ck_assert_msg(ts_invariant_violation(cb) == NULL, "seed %llu case %d: %s",
                          (unsigned long long)seeds[s], i, ts_invariant_violation(cb));
            free(ma);
            free(mb);
            moves_schedule += sc.schedule == FT_SCHEDULE_MOVE;
            maps += sc.init == FT_INIT_MAP;
            first_reject += sc.init == FT_INIT_RAIN && sc.rain_stop == FT_RAIN_FIRST_REJECT;
            ft_sim_free(ref);
            ft_sim_free(fast);
            ft_config_free(initial);
        }
    }
    /* the generator reached what it is meant to reach */
    ck_assert_uint_gt(taps_compared, 6000);
    ck_assert_uint_gt(moves_schedule, 200);
    ck_assert_uint_gt(maps, 100);
    ck_assert_uint_gt(frozen_seen, 100);
    ck_assert_uint_gt(first_reject, 150); /* R8's rain_stop = first_reject rains */
    ck_assert_uint_gt(pile_moves, 1000);  /* R12's mu_pile compared where it is not 0 */
}
END_TEST

START_TEST(R14_fast_equals_ref_on_larger_boxes)
{
    /* A few larger piles with more taps, near and far from w_c* (about
     * 0.45 L), both schedules. */
    static const struct {
        int32_t L, H;
        double w_c, q;
        ft_schedule schedule;
        uint64_t taps;
    } cases[] = {
        {60, 60, 12.0, 0.5, FT_SCHEDULE_TAP, 200}, {60, 60, 27.0, 0.5, FT_SCHEDULE_TAP, 200},
        {40, 80, 8.0, 0.3, FT_SCHEDULE_TAP, 200},  {30, 30, 6.0, 0.5, FT_SCHEDULE_MOVE, 20},
        {30, 30, 13.0, 0.7, FT_SCHEDULE_MOVE, 20}, {100, 20, INFINITY, 0.5, FT_SCHEDULE_TAP, 100},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        ft_params sc;
        ft_params_init(&sc);
        sc.width = cases[k].L;
        sc.height = cases[k].H;
        sc.w_c = cases[k].w_c;
        sc.q = cases[k].q;
        sc.schedule = cases[k].schedule;
        sc.taps = cases[k].taps;
        sc.seed = (uint32_t)(k + 1);
        char *map_ref = NULL, *map_fast = NULL;
        char *tr_ref = ts_run_scene(&sc, NULL, &map_ref);
        sc.engine = FT_ENGINE_FAST;
        char *tr_fast = ts_run_scene(&sc, NULL, &map_fast);
        ck_assert_msg(strcmp(tr_ref, tr_fast) == 0, "case %zu: traces differ", k);
        ck_assert_msg(strcmp(map_ref, map_fast) == 0, "case %zu: maps differ", k);
        free(tr_ref);
        free(tr_fast);
        free(map_ref);
        free(map_fast);
    }
}
END_TEST

/* The incremental loads against a full pass on the grid, after every
 * excitation step that moved or turned a grain. */
typedef struct checker {
    double w_c, q;
    size_t checks, bad, first_bad_check;
} checker;

static void compare_now(checker *c, ft_fast *f)
{
    size_t bad = ts_fast_compare_loads(f, c->w_c, c->q);
    ck_assert_msg(bad != SIZE_MAX, "out of memory");
    if (bad > 0 && c->bad == 0)
        c->first_bad_check = c->checks;
    c->bad += bad;
    c->checks++;
}

/* One tap in steps (R11(a)-(d)), checking after every changing step. */
static void checked_tap(ft_fast *f, const ft_fast_params *p, checker *c)
{
    size_t steps = ft_fast_tap_begin(f, p);
    for (size_t k = 0; k < steps; k++)
        if (ft_fast_tap_step(f))
            compare_now(c, f);
    size_t in_region = 0, moved = 0;
    ft_fast_tap_end(f, &in_region, &moved);
}

START_TEST(R14_incremental_loads_equal_the_full_pass)
{
    /* schedule = move: after every excitation step that moved or turned a
     * grain, the loads brought up to date incrementally equal, bit for bit
     * and frozen flag for frozen flag, those of a full R10 pass.  Relaxed
     * piles (rain) and unrelaxed random configurations; q at its ends and
     * in between (q = 0.1 and 0.7 round at every split); thresholds that
     * freeze part of the pile, so that flags flip as loads change. */
    static const double wcs[] = {1.0, 1.5, 2.0, 3.0, 4.5, 8.0, 20.0};
    static const double qs[] = {0.5, 0.1, 0.7, 0.0, 1.0, 0.3};
    ts_rand r = {77};
    size_t checks = 0, flips = 0;
    for (int i = 0; i < 400; i++) {
        int32_t L = (int32_t)(2 + ts_below(&r, 20)), H = (int32_t)(1 + ts_below(&r, 24));
        uint32_t seed = (uint32_t)(1 + ts_below(&r, UINT32_MAX));
        checker c = {wcs[ts_below(&r, 7)], qs[ts_below(&r, 6)], 0, 0, 0};
        ft_fast *f = NULL;
        ck_assert_int_eq(ft_fast_new(L, H, seed, &f), FT_OK);
        ck_assert_int_eq(ft_fast_keep_links(f), FT_OK);
        if (i % 3 == 2) {
            ft_config *cfg = ts_random_config(&r, L, H, 0.3 + 0.6 * ts_unit(&r));
            ck_assert_int_eq(ft_fast_from_config(f, cfg), FT_OK);
            ft_config_free(cfg);
        } else {
            ck_assert_int_eq(ft_fast_rain(f, ts_below(&r, 3) ? FT_NO_CAP : ts_below(&r, 200),
                                          (ft_rain_stop)ts_below(&r, 2)),
                             FT_OK);
        }
        ft_fast_clear_candidates(f);
        ft_fast_params p = {c.w_c, c.q, ts_below(&r, 2) ? 0.5 : ts_unit(&r), true, true, false};
        for (int t = 0; t < 10; t++) {
            size_t before = 0;
            ft_fast_compute_loads(f, c.w_c, c.q);
            before = ft_fast_totals(f)->n_frozen;
            checked_tap(f, &p, &c);
            ft_fast_compute_loads(f, c.w_c, c.q);
            flips += ft_fast_totals(f)->n_frozen != before;
        }
        ck_assert_msg(
            c.bad == 0,
            "case %d (L %d H %d seed %u w_c %g q %g): %zu loads differ, first at check %zu", i,
            (int)L, (int)H, (unsigned)seed, c.w_c, c.q, c.bad, c.first_bad_check);
        checks += c.checks;
        ft_fast_free(f);
    }
    /* deeper piles, where a change's cone of loads is wide and long */
    static const struct {
        double w_c, q;
    } deep[] = {{10.0, 0.5}, {22.0, 0.5}, {16.0, 0.3}, {30.0, 0.7}};
    for (size_t k = 0; k < sizeof deep / sizeof deep[0]; k++) {
        checker c = {deep[k].w_c, deep[k].q, 0, 0, 0};
        ft_fast *f = NULL;
        ck_assert_int_eq(ft_fast_new(50, 50, (uint32_t)(k + 9), &f), FT_OK);
        ck_assert_int_eq(ft_fast_keep_links(f), FT_OK);
        ck_assert_int_eq(ft_fast_rain(f, FT_NO_CAP, FT_RAIN_FULL), FT_OK);
        ft_fast_clear_candidates(f);
        ft_fast_params p = {c.w_c, c.q, 0.5, true, true, false};
        for (int t = 0; t < 3; t++)
            checked_tap(f, &p, &c);
        ck_assert_msg(c.bad == 0, "deep case %zu: %zu loads differ, first at check %zu", k, c.bad,
                      c.first_bad_check);
        checks += c.checks;
        ft_fast_free(f);
    }
    ck_assert_uint_gt(checks, 20000); /* the hook was called: the test can fail */
    ck_assert_uint_gt(flips, 100);    /* and frozen flags did change */
}
END_TEST

START_TEST(R14_compare_loads_can_fail)
{
    /* The checker of the test above sees a difference when there is one:
     * loads computed for w_c = 2 compared with a pass for w_c = inf differ
     * in their frozen flags. */
    ft_fast *f = NULL;
    ck_assert_int_eq(ft_fast_new(10, 10, 5, &f), FT_OK);
    ck_assert_int_eq(ft_fast_rain(f, FT_NO_CAP, FT_RAIN_FULL), FT_OK);
    ft_fast_compute_loads(f, 2.0, 0.5);
    ck_assert_uint_eq(ts_fast_compare_loads(f, 2.0, 0.5), 0);
    ck_assert_uint_gt(ts_fast_compare_loads(f, INFINITY, 0.5), 10);
    ck_assert_uint_gt(ts_fast_compare_loads(f, 2.0, 0.25), 10); /* other shares */
    ft_fast_free(f);
}
END_TEST

START_TEST(R14_fast_rain_equals_ref_rain)
{
    /* R8 on wide, narrow and shallow boxes, with and without caps, with
     * either rain_stop. */
    static const struct {
        int32_t L, H;
        uint64_t cap;
    } cases[] = {{2, 1, FT_NO_CAP}, {2, 50, FT_NO_CAP}, {3, 1, 1},           {500, 3, FT_NO_CAP},
                 {17, 9, 0},        {17, 9, 40},        {80, 80, FT_NO_CAP}, {5, 200, 300}};
    for (size_t k = 0; k < 2 * (sizeof cases / sizeof cases[0]); k++) {
        ft_params sc;
        ft_params_init(&sc);
        sc.width = cases[k / 2].L;
        sc.height = cases[k / 2].H;
        sc.max_grains = cases[k / 2].cap;
        sc.taps = 0;
        sc.seed = (uint32_t)(100 + k / 2);
        sc.rain_stop = (ft_rain_stop)(k % 2);
        char *a = NULL, *b = NULL;
        free(ts_run_scene(&sc, NULL, &a));
        sc.engine = FT_ENGINE_FAST;
        free(ts_run_scene(&sc, NULL, &b));
        ck_assert_msg(strcmp(a, b) == 0, "case %zu, rain_stop = %s: rain differs", k / 2,
                      ft_rain_stop_name(sc.rain_stop));
        free(a);
        free(b);
    }
}
END_TEST

START_TEST(R14_move_without_links_equals_move_with_links)
{
    /* schedule = move on a grid that keeps no links (ft_fast_keep_links not
     * called) makes a full pass where the other updates: the same grid and
     * the same draws tap after tap, so every pick read the same frozen
     * flag. */
    size_t updates = 0, passes = 0;
    for (uint32_t seed = 1; seed <= 6; seed++) {
        int32_t L = (int32_t)(8 + 2 * seed);
        ft_fast *a = NULL, *b = NULL;
        ck_assert_int_eq(ft_fast_new(L, L, seed, &a), FT_OK);
        ck_assert_int_eq(ft_fast_new(L, L, seed, &b), FT_OK);
        ck_assert_int_eq(ft_fast_keep_links(a), FT_OK);
        ck_assert_int_eq(ft_fast_keep_links(a), FT_OK); /* twice is once */
        ck_assert_int_eq(ft_fast_rain(a, FT_NO_CAP, FT_RAIN_FULL), FT_OK);
        ck_assert_int_eq(ft_fast_rain(b, FT_NO_CAP, FT_RAIN_FULL), FT_OK);
        ft_fast_clear_candidates(a);
        ft_fast_clear_candidates(b);
        ft_fast_params p = {0.3 * L, seed % 2 ? 0.5 : 0.3, 0.5, true, true, false};
        for (int t = 0; t < 4; t++) {
            size_t ra = 0, ma = 0, rb = 0, mb = 0;
            ft_fast_tap(a, &p, &ra, &ma);
            ft_fast_tap(b, &p, &rb, &mb);
            ck_assert_msg(memcmp(a->cell, b->cell, a->cells) == 0 && ma == mb &&
                              ft_rng_count(a->rng) == ft_rng_count(b->rng),
                          "seed %u tap %d: the grids differ", (unsigned)seed, t);
        }
        updates += ft_fast_get_stats(a).load_updates;
        passes += ft_fast_load_passes(b) - ft_fast_load_passes(a);
        ft_fast_free(a);
        ft_fast_free(b);
    }
    ck_assert_uint_gt(updates, 100); /* the one updated, */
    ck_assert_uint_gt(passes, 100);  /* the other made full passes */
    /* a run of schedule = move with the fast engine keeps its links: after
     * the first pass of a tap it updates, so it makes a few full passes a
     * tap (after a relaxation that moved grains, and for the observables),
     * not one a change */
    ft_params sc;
    ft_params_init(&sc);
    sc.width = sc.height = 30;
    sc.w_c = 12;
    sc.engine = FT_ENGINE_FAST;
    sc.schedule = FT_SCHEDULE_MOVE;
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
    uint64_t before = ft_sim_load_passes(sim);
    for (int t = 0; t < 5; t++)
        ft_sim_tap(sim);
    ck_assert_uint_le(ft_sim_load_passes(sim) - before, 3 * 5);
    ft_sim_free(sim);
}
END_TEST

static void no_hook(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    (void)ctx, (void)cfg, (void)what, (void)grain;
}

START_TEST(R14_fast_refuses_hooks_and_computes_only_what_is_recorded)
{
    ft_params sc;
    ft_params_init(&sc);
    sc.width = sc.height = 10;
    sc.engine = FT_ENGINE_FAST;
    ft_sim *sim = NULL;
    /* steps and draws are the reference path's to show */
    ft_sim_options opt = {no_hook, NULL, NULL, NULL, NULL};
    ck_assert_int_eq(ft_sim_new(&sc, NULL, &opt, &sim), FT_ERR_UNSUPPORTED);
    ck_assert_ptr_null(sim);
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
    ck_assert_int_eq(ft_sim_set_hook(sim, no_hook, NULL), FT_ERR_UNSUPPORTED);
    ck_assert_int_eq(ft_sim_set_hook(sim, NULL, NULL), FT_OK);
    ck_assert_int_eq(ft_sim_params(sim)->engine, FT_ENGINE_FAST);
    /* the same draws as the reference engine: the stream is at the same
     * raw output after the rain and after every tap */
    ft_params rs = sc;
    rs.engine = FT_ENGINE_REF;
    ft_sim *ref = NULL;
    ck_assert_int_eq(ft_sim_new(&rs, NULL, NULL, &ref), FT_OK);
    for (int t = 0; t < 5; t++) {
        ck_assert_uint_eq(ft_rng_count(ft_sim_rng(sim)), ft_rng_count(ft_sim_rng(ref)));
        ft_sim_tap(sim);
        ft_sim_tap(ref);
    }
    ck_assert_uint_eq(ft_rng_count(ft_sim_rng(sim)), ft_rng_count(ft_sim_rng(ref)));
    ft_sim_free(ref);
    ft_sim_free(sim);
    sim = NULL;
    /* R13: w_c = inf with neither R nor phi recorded: no load pass, in
     * both schedules */
    for (int s = 0; s < 2; s++) {
        sc.w_c = INFINITY;
        sc.record = FT_REC_RHO | FT_REC_MU | FT_REC_N;
        sc.schedule = s ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
        ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
        for (int t = 0; t < 20; t++)
            ft_sim_tap(sim);
        ck_assert_uint_eq(ft_sim_load_passes(sim), 0);
        ft_sim_free(sim);
    }
    /* finite w_c, schedule = tap: one pass per tap, as the reference */
    sc.w_c = 6;
    sc.schedule = FT_SCHEDULE_TAP;
    sc.record = FT_REC_RHO;
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
    for (int t = 0; t < 20; t++)
        ft_sim_tap(sim);
    ck_assert_uint_le(ft_sim_load_passes(sim), 20);
    ck_assert_uint_ge(ft_sim_load_passes(sim), 1);
    ft_sim_free(sim);
}
END_TEST

/* A run's state after tap t, through the checkpoint format (FORMATS.md
 * section 11): written, read back, the parsed state returned. */
static void through_checkpoint(ft_sim *sim, ft_checkpoint *c)
{
    ft_checkpoint w;
    ft_checkpoint_init(&w);
    ft_checkpoint_of_sim(&w, sim);
    w.cfg = (ft_config *)ft_sim_config(sim);
    /* the run's scene, as a checkpoint holds it (a map's path is not read) */
    ft_scene sc;
    ft_scene_init(&sc);
    sc.params = *ft_sim_params(sim);
    if (sc.params.init == FT_INIT_MAP)
        ck_assert_int_eq(ft_scene_set_map(&sc, "start.map"), FT_OK);
    FILE *f = tmpfile();
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(ft_scene_write(&sc, f), FT_OK);
    long sn = ftell(f);
    w.scene_text = calloc((size_t)sn + 1, 1);
    rewind(f);
    ck_assert_uint_eq(fread(w.scene_text, 1, (size_t)sn, f), (size_t)sn);
    fclose(f);
    ft_scene_clear(&sc);
    f = tmpfile();
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(ft_checkpoint_write(&w, f), FT_OK);
    long n = ftell(f);
    char *text = malloc((size_t)n + 1);
    rewind(f);
    ck_assert_uint_eq(fread(text, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    ft_diag d;
    ft_checkpoint_init(c);
    ck_assert_msg(ft_checkpoint_parse(text, (size_t)n, "t.ckpt", c, &d) == FT_OK, "%s:%zu:%zu: %s",
                  d.file, d.line, d.column, d.text);
    free(text);
    free(w.scene_text);
}

START_TEST(R14_resume_in_either_engine)
{
    /* 400 random scenes: a run stopped after a random tap, its state saved
     * (half the time through the checkpoint format), and continued by a
     * random engine gives the uninterrupted run's observations at every
     * tap and its final map, bit for bit. */
    ts_rand r = {1222};
    size_t resumed = 0, crossed = 0, through_text = 0, piles = 0;
    for (int i = 0; i < 400; i++) {
        ft_params p;
        ft_config *initial;
        random_scene(&r, &p, &initial);
        p.engine = ts_below(&r, 2) ? FT_ENGINE_FAST : FT_ENGINE_REF;
        ft_sim *whole = NULL, *first = NULL, *rest = NULL;
        ck_assert_int_eq(ft_sim_new(&p, initial, NULL, &whole), FT_OK);
        ck_assert_int_eq(ft_sim_new(&p, initial, NULL, &first), FT_OK);
        uint64_t stop = ts_below(&r, p.taps + 1);
        for (uint64_t t = 0; t < stop; t++)
            ft_sim_tap(first);
        ft_params q = p;
        q.engine = ts_below(&r, 2) ? FT_ENGINE_FAST : FT_ENGINE_REF;
        if (q.init == FT_INIT_MAP) /* the map defines the box */
            q.width = q.height = 2;
        if (ts_below(&r, 2)) {
            ft_checkpoint c;
            through_checkpoint(first, &c);
            ck_assert_int_eq(ft_sim_resume(&q, c.cfg, &c.rng, &c.last, NULL, &rest), FT_OK);
            piles += (p.record & FT_REC_MU_PILE) != 0 && c.last.mu_pile > 0.0; /* its 6th field */
            ft_checkpoint_clear(&c);
            through_text++;
        } else {
            ft_rng_state st;
            ft_rng_get_state(ft_sim_rng(first), &st);
            ft_obs last = *ft_sim_observe(first);
            ck_assert_int_eq(ft_sim_resume(&q, ft_sim_config(first), &st, &last, NULL, &rest),
                             FT_OK);
        }
        ft_sim_free(first); /* nothing of it is left but the saved state */
        for (uint64_t t = 0; t <= p.taps; t++) {
            if (t > stop)
                ft_sim_tap(rest);
            if (t >= stop)
                ck_assert_msg(same_obs(ft_sim_observe(whole), ft_sim_observe(rest)),
                              "case %d: stopped after tap %llu, differs at tap %llu", i,
                              (unsigned long long)stop, (unsigned long long)t);
            if (t < p.taps)
                ft_sim_tap(whole);
        }
        char *ma = ts_map_text(ft_sim_config(whole)), *mb = ts_map_text(ft_sim_config(rest));
        ck_assert_msg(strcmp(ma, mb) == 0, "case %d: final maps differ", i);
        free(ma);
        free(mb);
        resumed++;
        crossed += p.engine != q.engine;
        ft_sim_free(whole);
        ft_sim_free(rest);
        ft_config_free(initial);
    }
    ck_assert_uint_gt(crossed, 150);
    ck_assert_uint_gt(through_text, 150);
    ck_assert_uint_gt(piles, 20); /* R12: mu_pile kept by the checkpoint's last line */
    ck_assert_uint_eq(resumed, 400);
}
END_TEST

/* What ft_sim_resume refuses: a state that does not describe itself. */
START_TEST(R14_resume_refuses_inconsistent_states)
{
    ft_params p;
    ft_params_init(&p);
    p.width = p.height = 8;
    p.taps = 5;
    ft_sim *sim = NULL, *out = NULL;
    ck_assert_int_eq(ft_sim_new(&p, NULL, NULL, &sim), FT_OK);
    ft_sim_tap(sim);
    ft_rng_state st;
    ft_rng_get_state(ft_sim_rng(sim), &st);
    ft_obs last = *ft_sim_observe(sim);
    const ft_config *cfg = ft_sim_config(sim);
    ck_assert_int_eq(ft_sim_resume(&p, cfg, &st, &last, NULL, &out), FT_OK);
    ft_sim_free(out);
    ft_obs bad = last;
    bad.rho = nextafter(bad.rho, 2.0); /* one ulp: not the map's rho */
    ck_assert_int_eq(ft_sim_resume(&p, cfg, &st, &bad, NULL, &out), FT_ERR_STATE);
    bad = last;
    bad.N++;
    ck_assert_int_eq(ft_sim_resume(&p, cfg, &st, &bad, NULL, &out), FT_ERR_STATE);
    bad = last;
    bad.t = p.taps + 1;
    ck_assert_int_eq(ft_sim_resume(&p, cfg, &st, &bad, NULL, &out), FT_ERR_STATE);
    ft_rng_state bst = st;
    bst.index = FT_RNG_WORDS + 1;
    ck_assert_int_eq(ft_sim_resume(&p, cfg, &bst, &last, NULL, &out), FT_ERR_RANGE);
    ft_params other = p;
    other.width = 9;
    ck_assert_int_eq(ft_sim_resume(&other, cfg, &st, &last, NULL, &out), FT_ERR_STATE);
    /* a grain in the air (not stable, R9) */
    ft_config *lifted = NULL;
    ck_assert_int_eq(ft_config_new(4, 3, &lifted), FT_OK);
    ck_assert_int_eq(ft_config_place(lifted, 2, 2, FT_A), FT_OK);
    ft_params small = p;
    small.width = 4;
    small.height = 3;
    ft_obs zero = {0, 0.0, 0.0, 0.0, 0.0, 1, 0.0};
    ck_assert_int_eq(ft_sim_resume(&small, lifted, &st, &zero, NULL, &out), FT_ERR_STATE);
    ck_assert_ptr_null(out);
    ft_config_free(lifted);
    ft_sim_free(sim);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("fast engine (R14)");
    TCase *tc = tcase_create("fast");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, R14_fast_equals_ref_on_random_scenes);
    tcase_add_test(tc, R14_resume_in_either_engine);
    tcase_add_test(tc, R14_resume_refuses_inconsistent_states);
    tcase_add_test(tc, R14_fast_equals_ref_on_larger_boxes);
    tcase_add_test(tc, R14_incremental_loads_equal_the_full_pass);
    tcase_add_test(tc, R14_compare_loads_can_fail);
    tcase_add_test(tc, R14_fast_rain_equals_ref_rain);
    tcase_add_test(tc, R14_move_without_links_equals_move_with_links);
    tcase_add_test(tc, R14_fast_refuses_hooks_and_computes_only_what_is_recorded);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
